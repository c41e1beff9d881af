//! f32 as a first-class path: the same random problems (walking-like
//! stances, every kind, variant and formulation, a third with the robust
//! margin), contacts rounded to f32 and cones computed in f32, give the
//! f64 verdict wherever the f64 answer is farther than
//! `croc_tests::precision::BAND` from the boundary. The long run (10^4
//! cases, its counts in `tests/results/f32_verdicts.md`):
//! `cargo run --release -p croc-tests --bin measure -- f32-verdicts`.

use croc_tests::precision::check;

#[test]
fn f32_gives_the_f64_verdict_outside_the_band() {
    check(3232, 600);
}

/// The robust margin in f32 (once 52 of these 1,000 ended in a numerical
/// error in f32): 0-step captures on double support, `v` in [0, 1] m/s,
/// `T` in [0.5, 1.5] s; wherever f64 is feasible with room to spare, f32 is
/// feasible with a margin close to f64's.
#[test]
fn the_robust_margin_works_in_f32() {
    use croc_kernel::problem::{
        solve, Cost, Phase, Problem, ProblemKind, State, Status, Workspace,
    };
    use croc_kernel::VariantId;
    use rand::Rng;
    let feet = vec![
        croc_tests::foot([0.0, 0.1, 0.0]),
        croc_tests::foot([0.0, -0.1, 0.0]),
    ];
    let phases64 = [croc_tests::TestPhase::contacts(feet.clone())];
    let kernel64 = croc_tests::kernel_phases(&phases64);
    let rows32 = croc_tests::precision::cone_f32(&feet).unwrap();
    let zeros = vec![0f32; rows32.len()];
    let kernel32 = [Phase::contact(&rows32, &zeros)];
    let mut ws64: Box<Workspace<f64, 4096>> = Box::default();
    let mut ws32: Box<Workspace<f32, 4096>> = Box::default();
    let mut rng = croc_tests::rng(52);
    let (mut feasible, mut near) = (0, 0);
    for case in 0..1000 {
        let v: f64 = rng.gen_range(0.0..1.0);
        let heading: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
        let t: f64 = rng.gen_range(0.5..1.5);
        let dc = [v * heading.cos(), v * heading.sin(), 0.0];
        let mut p = croc_tests::problem(&kernel64, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
        p.start.dc = dc;
        p.cost = Cost::RobustMargin;
        let s64 = *solve(&p, &[t], &mut ws64).unwrap();
        let p32 = Problem {
            start: State {
                c: p.start.c.map(|x| x as f32),
                dc: dc.map(|x| x as f32),
                ..State::default()
            },
            formulation: croc_kernel::problem::Formulation::Continuous,
            cost: Cost::RobustMargin,
            ..Problem::new(
                50.0f32,
                ProblemKind::ZeroStep,
                VariantId::from_name("c0_dc0_dc1_ddc1").unwrap(),
                &kernel32,
            )
        };
        let s32 = solve(&p32, &[t as f32], &mut ws32).unwrap();
        match s64.status {
            Status::Feasible if s64.margin.unwrap() > croc_tests::precision::BAND => {
                assert_eq!(s32.status, Status::Feasible, "case {case}: v {v}, T {t}");
                let (m64, m32) = (s64.margin.unwrap(), f64::from(s32.margin.unwrap()));
                assert!(
                    (m64 - m32).abs() <= 1e-4,
                    "case {case}: margin {m64} vs {m32}"
                );
                feasible += 1;
            }
            Status::Feasible => near += 1,
            _ => {}
        }
    }
    println!("{feasible} feasible with a margin above the band, {near} feasible within it");
    assert!(feasible > 300);
}
