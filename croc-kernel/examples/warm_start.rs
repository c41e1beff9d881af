//! Warm starts: the walking step's five-candidate search over durations
//! (the paper's habit) and a planner's sweep of 100 near-identical
//! problems (the goal moved 1 cm each), each solved cold and warm
//! (`Settings::warm_start`: each solve starts from the rows active at the
//! workspace's last answer). The verdicts and free points agree; the warm
//! runs skip most of the passes over every row.
//!
//!     cargo run --release -p croc-kernel --example warm_start [search|sweep] [cold|warm]
//!
//! With no argument it runs both, both ways, and compares them; with two,
//! one of the four alone (what `valgrind --tool=callgrind
//! --toggle-collect=*warm_start*run*` counts, its figures in
//! tests/results/BENCHMARKS.md).

mod common;

use croc_kernel::cone::{ConeCache, ConeWorkspace};
use croc_kernel::problem::{solve, solve_best, Problem, Settings, Solution, Workspace};

type Ws = Workspace<f64, 2048>;

/// The five candidates, the best (lowest cost) of them kept.
#[inline(never)]
fn run_search(problem: &Problem<'_, f64>, workspace: &mut Ws) -> (Solution<f64>, Option<usize>) {
    let candidates: [&[f64]; 5] = [&[0.4; 3], &[0.5; 3], &[0.6; 3], &[0.7; 3], &[0.8; 3]];
    match solve_best(problem, &candidates, workspace) {
        Ok((answer, winner)) => (*answer, winner),
        Err(_) => (Solution::EMPTY, None),
    }
}

/// 100 problems, the goal 1 cm further forward each: their free points.
#[inline(never)]
fn run_sweep(problem: &Problem<'_, f64>, workspace: &mut Ws) -> Vec<Solution<f64>> {
    (0..100)
        .map(|k| {
            let mut p = *problem;
            p.goal.c[0] = 0.05 + 0.01 * k as f64;
            solve(&p, &[0.6; 3], workspace).map_or(Solution::EMPTY, |s| *s)
        })
        .collect()
}

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let mut cones = ConeCache::<f64, 4, 512>::new();
    let mut cone_workspace = ConeWorkspace::<f64, 1024>::new();
    let phases = common::walking::phases(&mut cones, &mut cone_workspace)?;
    let cold = common::walking::problem(phases.as_slice())?;
    let warm = Problem {
        settings: Settings {
            warm_start: true,
            ..cold.settings
        },
        ..cold
    };
    let mut workspace = Box::new(Ws::new());
    let args: Vec<String> = std::env::args().skip(1).collect();
    let start = |w: &str| if w == "warm" { &warm } else { &cold };
    match args.as_slice() {
        [what, how] if what == "search" => {
            let (answer, winner) = run_search(start(how), &mut workspace);
            println!("{how} search: {winner:?}, {}", answer.status);
        }
        [what, how] if what == "sweep" => {
            let answers = run_sweep(start(how), &mut workspace);
            let feasible = answers.iter().filter(|s| s.status.name() == "feasible");
            println!("{how} sweep: {} feasible of 100", feasible.count());
        }
        [] => {
            let (c, cw) = run_search(&cold, &mut workspace);
            let (w, ww) = run_search(&warm, &mut workspace);
            println!(
                "search: cold {cw:?} y {:.6?}, warm {ww:?} y {:.6?}",
                c.y, w.y
            );
            let (c, w) = (
                run_sweep(&cold, &mut workspace),
                run_sweep(&warm, &mut workspace),
            );
            let apart = c
                .iter()
                .zip(&w)
                .map(|(a, b)| (0..3).map(|k| (a.y[k] - b.y[k]).abs()).fold(0.0, f64::max))
                .fold(0.0, f64::max);
            let same = c.iter().zip(&w).all(|(a, b)| a.status == b.status);
            println!("sweep: the same verdicts {same}, free points apart by {apart:.1e} m at most");
        }
        _ => return Err("usage: warm_start [search|sweep] [cold|warm]".into()),
    }
    Ok(())
}
