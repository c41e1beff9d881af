//! A problem over a generated variant type (fixed at compile time, the
//! firmware path) gives bit for bit the answer of the same problem over
//! `VariantId` (chosen at run time, the CLI path), for every variant, kind,
//! formulation and cost.

use croc_kernel::problem::{solve, solve_best, Problem, Workspace};
use croc_kernel::variants::*;
use croc_kernel::VariantId;
use croc_tests::crosscheck::random_case;

/// Solves `p` (whose variant is `id`) over the generated type of `id`.
fn solve_static(
    p: &Problem<'_, f64>,
    durations: &[f64],
    ws: &mut Workspace<f64, 16384>,
) -> croc_kernel::problem::Solution<f64> {
    macro_rules! by_type {
        ($($t:ident),* $(,)?) => {
            $(
                if p.variant.name() == <$t as croc_kernel::CurveVariant>::INFO.name {
                    return *solve(&p.with_variant($t), durations, ws).unwrap();
                }
            )*
        };
    }
    by_type!(
        C0,
        C0C1,
        C0Dc1,
        C0Ddc1,
        C0Dc1Ddc1,
        C0Dc1C1,
        C0Ddc1C1,
        C0Ddc1Dc1C1,
        C0Dc0,
        C0Dc0C1,
        C0Dc0Dc1,
        C0Dc0Ddc1,
        C0Dc0Dc1Ddc1,
        C0Dc0Dc1C1,
        C0Dc0Ddc1C1,
        C0Dc0Ddc1Dc1C1,
        C0Dc0Ddc0,
        C0Dc0Ddc0C1,
        C0Dc0Ddc0Dc1,
        C0Dc0Ddc0Ddc1,
        C0Dc0Ddc0Dc1Ddc1,
        C0Dc0Ddc0Dc1C1,
        C0Dc0Ddc0Ddc1C1,
        C0Dc0Ddc0Ddc1Dc1C1,
        C0Dc0Ddc0Dddc0C1,
        C0Dc0Ddc0Dddc0Dc1C1,
        C0Dc0Ddc0Dddc0Dc1,
        C0Dc0Ddc0Dddc0Dc1Ddc1,
        C0Dc0Dddc1Ddc1Dc1C1,
        C0Dc0Dc1Ddc1Dddc1,
    );
    panic!("{} has no type listed here", p.variant.name())
}

#[test]
fn every_variant_type_answers_as_its_variant_id() {
    let mut rng = croc_tests::rng(4242);
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let mut seen = std::collections::BTreeSet::new();
    for index in 0..600 {
        let case = random_case(&mut rng, index);
        let phases = croc_tests::kernel_phases(&case.phases);
        let p = case.problem(&phases);
        let d = &case.durations;
        let dynamic = *solve(&p, d, &mut ws).unwrap();
        let fixed = solve_static(&p, d, &mut ws);
        assert_eq!(fixed, dynamic, "case {index} ({})", p.variant.name());
        seen.insert(p.variant.name());
    }
    // The random cases reach every variant on three unknowns (those with
    // angular momentum: below).
    assert_eq!(
        seen.len(),
        croc_tests::variants_without_angular_momentum().count()
    );
}

/// The same for the variants with angular momentum, in a six-column
/// workspace: capturability pushes on one foot and a walking step.
#[test]
fn every_angular_variant_type_answers_as_its_variant_id() {
    use croc_kernel::problem::{AngularWorkspace, Cost, Formulation, ProblemKind};
    use croc_tests::{foot, kernel_phases, TestPhase};
    let one = [TestPhase::contacts(vec![foot([0.0, 0.0, 0.0])])];
    let step = [
        TestPhase::contacts(vec![foot([0.0, 0.1, 0.0]), foot([0.0, -0.1, 0.0])]),
        TestPhase::contacts(vec![foot([0.0, 0.1, 0.0])]),
        TestPhase::contacts(vec![foot([0.0, 0.1, 0.0]), foot([0.3, -0.1, 0.0])]),
    ];
    let (one_phases, step_phases) = (kernel_phases(&one), kernel_phases(&step));
    let mut ws: Box<AngularWorkspace<f64, 4096>> = Box::default();
    let mut seen = 0;
    for v in VariantId::ALL
        .into_iter()
        .filter(|v| v.info().angular_momentum())
    {
        let transition = !v.info().free_end();
        for (speed, formulation) in [
            (0.1, Formulation::Continuous),
            (0.35, Formulation::Subdivided(2)),
            (1.5, Formulation::PointsPerPhase(6)),
        ] {
            let (phases, kind, durations): (&[_], _, &[f64]) = if transition {
                (&step_phases, ProblemKind::Transition, &[0.5, 0.5, 0.5])
            } else {
                (&one_phases, ProblemKind::ZeroStep, &[0.8])
            };
            let mut p = croc_tests::problem(phases, kind, v.name());
            p.start.dc = [speed, 0.0, 0.0];
            p.start.l = [0.0, 1.0, 0.0];
            p.goal.c = [0.15, 0.0, 0.8];
            p.formulation = formulation;
            p.cost = Cost::Acceleration;
            let dynamic = *solve(&p, durations, &mut ws).unwrap();
            macro_rules! by_type {
                ($($t:ident),* $(,)?) => {
                    $(
                        if v.name() == <$t as croc_kernel::CurveVariant>::INFO.name {
                            Some(*solve(&p.with_variant($t), durations, &mut ws).unwrap())
                        } else
                    )* { None }
                };
            }
            let fixed = by_type!(
                C0Dc0Dc1Ddc1L0L1,
                C0Dc0Ddc0Dc1Ddc1L0L1,
                C0Dc0Dc1C1L0L1,
                C0Dc0Ddc0Ddc1Dc1C1L0L1,
            )
            .unwrap_or_else(|| panic!("{} has no type listed here", v.name()));
            assert_eq!(fixed, dynamic, "{} {speed} {formulation:?}", v.name());
        }
        seen += 1;
    }
    assert_eq!(seen, 4);
}

#[test]
fn duration_searches_take_a_variant_type() {
    let stance = [croc_tests::TestPhase::contacts(vec![
        croc_tests::foot([0.0, 0.1, 0.0]),
        croc_tests::foot([0.0, -0.1, 0.0]),
    ])];
    let phases = croc_tests::kernel_phases(&stance);
    let p = croc_tests::problem(
        &phases,
        croc_kernel::problem::ProblemKind::ZeroStep,
        "c0_dc0_dc1",
    );
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let candidates: [&[f64]; 3] = [&[0.4], &[0.8], &[1.2]];
    let (s, winner) = solve_best(&p, &candidates, &mut ws).unwrap();
    let by_id = (*s, winner);
    let (s, winner) = solve_best(&p.with_variant(C0Dc0Dc1), &candidates, &mut ws).unwrap();
    assert_eq!(by_id, (*s, winner));
    assert!(by_id.1.is_some());
}
