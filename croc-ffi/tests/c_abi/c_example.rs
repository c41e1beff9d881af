//! The C example (`c/example.c`) compiled against the committed header and
//! linked with `libcroc.a` (built here by cargo, in release, with its own
//! profile: LTO, panic = "abort", the panic handler that cannot link), run,
//! and its answers compared with the Rust kernel's on the same problems.

use crate::common;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};
use croc_kernel::problem::{
    solve, AngularWorkspace, Cost, Formulation, Phase, Problem, ProblemKind, State, Status,
    Workspace,
};
use croc_kernel::{Real, VariantId};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Builds the static library and the example; the example's path.
fn build_example() -> PathBuf {
    let root = root();
    let target = common::in_target_dir("staticlib");
    let status = Command::new(env!("CARGO"))
        // No input: cargo's probe of the compiler reads its standard input.
        .stdin(Stdio::null())
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(root.join("croc-ffi/staticlib/Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .status()
        .expect("cargo runs");
    assert!(status.success(), "building libcroc.a failed");
    let exe = target.join("c-example");
    common::compile_c(
        &root.join("croc-ffi/c/example.c"),
        &target.join("release/libcroc.a"),
        &exe,
    );
    exe
}

fn foot<F: Real>(x: f64, y: f64) -> Contact<'static, F> {
    Contact::Rectangle {
        center: [F::from_f64(x), F::from_f64(y), F::ZERO],
        orientation: Orientation::Normal([F::ZERO, F::ZERO, F::ONE]),
        length: F::from_f64(0.2172),
        width: F::from_f64(0.138),
        mu: F::from_f64(0.5),
    }
}

/// `(name, status, y)` of the example's problems, solved by the kernel.
fn rust_answers<F: Real>(precision: &str) -> Vec<(String, Status, [f64; 3])> {
    let stances: [&[Contact<'static, F>]; 3] = [
        &[foot(0.0, 0.1), foot(0.0, -0.1)],
        &[foot(0.0, 0.1)],
        &[foot(0.0, 0.1), foot(0.3, -0.1)],
    ];
    let mut rays: Box<ConeWorkspace<F, 512>> = Box::default();
    let cones: Vec<HalfSpaces<F, 192>> = stances
        .iter()
        .map(|s| {
            let mut out = HalfSpaces::new();
            wrench_cone(s, &mut rays, &mut out).unwrap();
            out
        })
        .collect();
    let zeros = [F::ZERO; 192];
    let phases: Vec<Phase<'_, F>> = cones
        .iter()
        .map(|c| Phase::contact(c.rows(), &zeros[..c.rows().len()]))
        .collect();
    let at = |x: f64| State {
        c: [F::from_f64(x), F::ZERO, F::from_f64(0.8)],
        ..Default::default()
    };
    let mut p = Problem {
        gravity: [F::ZERO, F::ZERO, F::from_f64(-9.81)],
        start: at(0.0),
        goal: at(0.15),
        cost: Cost::Acceleration,
        margin: F::ZERO,
        ..Problem::new(
            F::from_f64(50.0),
            ProblemKind::Transition,
            VariantId::from_name("c0_dc0_dc1_c1").unwrap(),
            &phases,
        )
    };
    let mut ws: Box<Workspace<F, 2048>> = Box::default();
    let y = |s: &croc_kernel::problem::Solution<F>| s.y.map(F::to_f64);
    let mut out = Vec::new();
    if precision == "f64" {
        let step = [F::from_f64(0.6); 3];
        let s = solve(&p, &step, &mut ws).unwrap();
        out.push(("walking_step".to_string(), s.status, y(s)));
        for (name, formulation) in [
            ("walking_step_elevated", Formulation::Elevated(2)),
            (
                "walking_step_adaptive",
                Formulation::Adaptive {
                    max_rows: croc_ffi::CROC_MAX_ROWS,
                    max_rounds: 16,
                },
            ),
        ] {
            p.formulation = formulation;
            let s = solve(&p, &step, &mut ws).unwrap();
            out.push((name.to_string(), s.status, y(s)));
        }
        p.formulation = Formulation::Continuous;
    }
    p.kind = ProblemKind::ZeroStep;
    p.variant = VariantId::from_name("c0_dc0_dc1_ddc1").unwrap();
    p.phases = &phases[..1];
    p.goal = State::default();
    for (name, speed) in [("capture_slow", 0.1), ("capture_fast", 3.0)] {
        p.start.dc[0] = F::from_f64(speed);
        let s = solve(&p, &[F::ONE], &mut ws).unwrap();
        out.push((name.to_string(), s.status, y(s)));
    }
    if precision == "f64" {
        p.variant = VariantId::from_name("c0_dc0_dc1_ddc1_l0_l1").unwrap();
        p.phases = &phases[1..2];
        p.start.c[1] = F::from_f64(0.1);
        p.start.dc[0] = F::from_f64(0.35);
        p.cost = Cost::Effort {
            angular_weight: F::ONE,
        };
        let mut six: Box<AngularWorkspace<F, { croc_ffi::CROC_MAX_ANGULAR_ROWS }>> = Box::default();
        let s = solve(&p, &[F::ONE], &mut six).unwrap();
        out.push(("capture_angular".to_string(), s.status, y(s)));
    }
    out
}

#[test]
fn the_c_example_gives_the_rust_answers() {
    let exe = build_example();
    let out = Command::new(&exe).output().expect("the example runs");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<Vec<&str>> = stdout
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().collect())
        .collect();
    let expected: Vec<_> = ["f64", "f32"]
        .into_iter()
        .flat_map(|precision| {
            let answers = match precision {
                "f64" => rust_answers::<f64>(precision),
                _ => rust_answers::<f32>(precision),
            };
            answers.into_iter().map(move |a| (precision, a))
        })
        .collect();
    assert_eq!(lines.len(), expected.len(), "{stdout}");
    for (line, (precision, (name, status, y))) in lines.iter().zip(&expected) {
        let precision = *precision;
        assert_eq!(line[0], name, "{stdout}");
        assert_eq!(line[1], precision, "{stdout}");
        assert_eq!(line[2], status.name(), "{name} {precision}");
        // The same code on the same numbers: the same answer, to the last
        // digit printed (the C side prints every digit of its type).
        for (k, printed) in line[3..6].iter().enumerate() {
            let c: f64 = printed.parse().unwrap();
            let tol = if precision == "f64" { 0.0 } else { 1e-6 };
            assert!(
                (c - y[k]).abs() <= tol * y[k].abs().max(1.0),
                "{name} {precision}: C {c} vs Rust {}",
                y[k]
            );
        }
    }
    let statuses: Vec<&str> = lines.iter().map(|l| l[2]).collect();
    assert_eq!(
        statuses,
        [
            "feasible",
            "feasible",
            "feasible",
            "feasible",
            "infeasible",
            "feasible",
            "feasible",
            "infeasible"
        ]
    );
}
