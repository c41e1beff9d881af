//! Rows on demand: the walking step solved with every row formed and
//! with the wrench rows formed only where the QP's point violates them
//! (`Settings::rows_on_demand`), alone and in the five-candidate search
//! over durations (with warm starts too). The verdicts and free points
//! agree; on demand forms a tenth of the rows.
//!
//!     cargo run --release -p croc-kernel --example rows_on_demand [solve|search] [full|demand|warm]
//!
//! With no argument it runs each both ways and compares them; with two,
//! one alone (what `valgrind --tool=callgrind
//! --toggle-collect=*rows_on_demand*run*` counts).

mod common;

use croc_kernel::cone::{ConeCache, ConeWorkspace};
use croc_kernel::problem::{solve, solve_best, Problem, Settings, Solution, Workspace};

type Ws = Workspace<f64, 2048>;

/// One solve, the durations 0.6 s a phase.
#[inline(never)]
fn run_solve(problem: &Problem<'_, f64>, workspace: &mut Ws) -> Solution<f64> {
    solve(problem, &[0.6; 3], workspace).map_or(Solution::EMPTY, |s| *s)
}

/// The five candidates, the best (lowest cost) of them kept.
#[inline(never)]
fn run_search(problem: &Problem<'_, f64>, workspace: &mut Ws) -> Solution<f64> {
    let candidates: [&[f64]; 5] = [&[0.4; 3], &[0.5; 3], &[0.6; 3], &[0.7; 3], &[0.8; 3]];
    solve_best(problem, &candidates, workspace).map_or(Solution::EMPTY, |(s, _)| *s)
}

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let mut cones = ConeCache::<f64, 4, 512>::new();
    let mut cone_workspace = ConeWorkspace::<f64, 1024>::new();
    let phases = common::walking::phases(&mut cones, &mut cone_workspace)?;
    let full = common::walking::problem(phases.as_slice())?;
    let with = |rows_on_demand, warm_start| Problem {
        settings: Settings {
            rows_on_demand,
            warm_start,
            ..full.settings
        },
        ..full
    };
    let (demand, warm) = (with(true, false), with(true, true));
    let mut workspace = Box::new(Ws::new());
    let args: Vec<String> = std::env::args().skip(1).collect();
    let pick = |how: &str| match how {
        "demand" => &demand,
        "warm" => &warm,
        _ => &full,
    };
    let show = |what: &str, s: &Solution<f64>| {
        println!(
            "{what}: {} y {:.9?}, {} rows formed, {} checked only, {} iterations",
            s.status, s.y, s.rows, s.deferred_rows, s.iterations
        );
    };
    match args.as_slice() {
        [what, how] if what == "solve" => show(how, &run_solve(pick(how), &mut workspace)),
        [what, how] if what == "firmware" => {
            // The firmware example's configuration: no cost, the curve
            // `c0_dc0_dc1_c1`.
            let variant = croc_kernel::VariantId::from_name("c0_dc0_dc1_c1").ok_or("no variant")?;
            let p = Problem {
                cost: croc_kernel::problem::Cost::None,
                variant,
                ..*pick(how)
            };
            show(how, &run_solve(&p, &mut workspace));
        }
        [what, how] if what == "search" => show(how, &run_search(pick(how), &mut workspace)),
        [] => {
            for how in ["full", "demand"] {
                show(
                    &format!("solve, {how}"),
                    &run_solve(pick(how), &mut workspace),
                );
            }
            for how in ["full", "demand", "warm"] {
                show(
                    &format!("search, {how}"),
                    &run_search(pick(how), &mut workspace),
                );
            }
        }
        _ => return Err("usage: rows_on_demand [solve|search] [full|demand|warm]".into()),
    }
    Ok(())
}
