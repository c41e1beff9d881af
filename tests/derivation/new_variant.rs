//! A variant list goes through the whole toolchain with no hand-written
//! code: derive it with sympy into a temporary place, load and validate the
//! output with croc-codegen, and emit the kernel module (type, trait
//! implementation, `VariantId` entry) that croc-macros would expand.
//!
//! The list holds a variant the kernel ships and one it does not: the
//! jerk-continuous swing `c0_dc0_ddc0_dddc0_dddc1_ddc1_dc1_c1` (degree 8, a
//! degree-13 wrench), what a researcher adds with one table. Its derived
//! expressions are interpreted directly (`Expr::eval`, before any of it is
//! compiled) and checked against the curve they come from: every boundary
//! constraint, jerks included, and `w = [ddc; c x ddc + g x c]` sampled on
//! the curve.

use std::collections::HashMap;
use std::sync::OnceLock;

use croc_codegen::model::{AffinePoint, AffineWrench, Derivation, Function};
use croc_tests::*;

const LIST: &str = r#"
[[variant]]
constraints = ["init_pos", "init_vel", "end_vel", "end_pos"]

# Jerk-continuous at both ends.
[[variant]]
constraints = ["init_pos", "init_vel", "init_acc", "init_jerk",
               "end_pos", "end_vel", "end_acc", "end_jerk"]
"#;

const SWING: &str = "c0_dc0_ddc0_dddc0_dddc1_ddc1_dc1_c1";

/// The list derived once (sympy takes about 20 s) and loaded.
fn derived() -> &'static Derivation {
    static DERIVED: OnceLock<Derivation> = OnceLock::new();
    DERIVED.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let list = dir.path().join("variants.toml");
        std::fs::write(&list, LIST).unwrap();
        let out = croc_codegen::python::derivation_command(&[
            "--variants",
            list.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .unwrap_or_else(|e| panic!("{e}"))
        .output()
        .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(dir.path().join("curves.json")).unwrap();
        croc_codegen::load(&text).unwrap()
    })
}

#[test]
fn a_variant_list_becomes_kernel_code() {
    let derivation = derived();
    assert_eq!(derivation.variants.len(), 2);
    let v = &derivation.variants[0];
    assert_eq!(
        (v.name.as_str(), v.degree, v.free_index),
        ("c0_dc0_dc1_c1", 4, 2)
    );
    let swing = &derivation.variants[1];
    assert_eq!(
        (
            swing.name.as_str(),
            swing.degree,
            swing.free_index,
            swing.wrench_degree
        ),
        (SWING, 8, 4, 13)
    );

    let selected: Vec<_> = derivation.variants.iter().collect();
    let module = croc_codegen::emit::variants_module(derivation, &selected);
    let code = croc_codegen::emit::pretty(&module).unwrap();
    for needle in [
        "pub struct C0Dc0Dc1C1;",
        "impl ::croc_kernel::CurveVariant for C0Dc0Dc1C1",
        "pub struct C0Dc0Ddc0Dddc0Dddc1Ddc1Dc1C1;",
        ".with(::croc_kernel::Constraint::InitJerk)",
        ".with(::croc_kernel::Constraint::EndJerk)",
        "let dddc1z = bc.dddc1[2];",
        "pub const ALL: [VariantId; 2]",
        "VariantId::C0Dc0Ddc0Dddc0Dddc1Ddc1Dc1C1,",
        "fn wrench_points<F: ::croc_kernel::Real>",
        "pub const MAX_DEGREE: usize = 8",
        "pub const MAX_WRENCH_DEGREE: usize = 13",
    ] {
        assert!(code.contains(needle), "missing `{needle}`");
    }
    // The same variant in the committed output emits the same code.
    let committed =
        croc_codegen::load(&std::fs::read_to_string(croc_codegen::python::curves_path()).unwrap())
            .unwrap();
    let same = committed.variant("c0_dc0_dc1_c1").unwrap();
    assert_eq!(
        croc_codegen::emit::variant_type(v).to_string(),
        croc_codegen::emit::variant_type(same).to_string()
    );
}

/// The outputs of `f` at `inputs`, each mapped through `read`.
fn outputs<O, T>(
    f: &Function<Vec<O>>,
    inputs: &HashMap<String, f64>,
    read: impl Fn(&O, &dyn Fn(&croc_codegen::expr::Expr) -> f64) -> T,
) -> Vec<T> {
    let temporaries = f
        .eval_temporaries(&|s| inputs.get(s).copied())
        .expect("the derivation reads only its inputs");
    let value = |e: &croc_codegen::expr::Expr| {
        e.eval(&|s| temporaries.get(s).or_else(|| inputs.get(s)).copied())
            .expect("an output reads only inputs and temporaries")
    };
    f.outputs.iter().map(|o| read(o, &value)).collect()
}

#[test]
fn a_jerk_continuous_swing_meets_its_constraints_and_its_wrench_is_the_curves() {
    let swing = derived().variant(SWING).unwrap();
    let mut rng = rng(12);
    for case in 0..200 {
        let bc = random_boundary(&mut rng);
        let y = random_vec(&mut rng, -1.0, 1.0);
        let g = random_vec(&mut rng, -10.0, 10.0);
        let mut inputs = HashMap::new();
        for (name, v) in [
            ("c0", bc.c0),
            ("dc0", bc.dc0),
            ("ddc0", bc.ddc0),
            ("dddc0", bc.dddc0),
            ("c1", bc.c1),
            ("dc1", bc.dc1),
            ("ddc1", bc.ddc1),
            ("dddc1", bc.dddc1),
            ("g", g),
        ] {
            for (axis, x) in ["x", "y", "z"].iter().zip(v) {
                inputs.insert(format!("{name}{axis}"), x);
            }
        }
        inputs.insert("T".into(), bc.duration);

        let p = outputs(&swing.control_points, &inputs, |o: &AffinePoint, value| {
            let alpha = value(&o.alpha);
            std::array::from_fn(|k| alpha * y[k] + value(&o.b[k]))
        });
        assert_eq!(p.len(), 9);
        assert_close(&p[4], &y, 1e-15, 1.0, "free point");
        let dp = derivative(&p, bc.duration);
        let ddp = derivative(&dp, bc.duration);
        let dddp = derivative(&ddp, bc.duration);
        let last = |v: &Vec<[f64; 3]>| v[v.len() - 1];
        for (what, actual, expected) in [
            ("init_pos", p[0], bc.c0),
            ("init_vel", dp[0], bc.dc0),
            ("init_acc", ddp[0], bc.ddc0),
            ("init_jerk", dddp[0], bc.dddc0),
            ("end_pos", last(&p), bc.c1),
            ("end_vel", last(&dp), bc.dc1),
            ("end_acc", last(&ddp), bc.ddc1),
            ("end_jerk", last(&dddp), bc.dddc1),
        ] {
            let scale = 1.0 / bc.duration.powi(3);
            assert_close(
                &actual,
                &expected,
                1e-11,
                scale,
                &format!("case {case}: {what}"),
            );
        }

        let w = outputs(&swing.wrench_points, &inputs, |o: &AffineWrench, value| {
            let row = |r: usize| (0..3).map(|k| value(&o.wy[r][k]) * y[k]).sum::<f64>();
            std::array::from_fn::<f64, 6, _>(|r| row(r) + value(&o.ws[r]))
        });
        assert_eq!(w.len(), 14);
        for j in 0..=20 {
            let s = j as f64 / 20.0;
            let (c, ddc) = (bezier(&p, s), bezier(&ddp, s));
            let expected = wrench(c, ddc, g);
            let norm = |v: [f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let scale = max_abs(expected).max(norm(c) * norm(ddc) + norm(g) * norm(c));
            assert_close(
                &bezier(&w, s),
                &expected,
                1e-10,
                scale,
                &format!("case {case} s={s}: sum B_i w_i"),
            );
        }
    }
}

#[test]
fn the_guides_example_is_this_variant_and_not_shipped() {
    // docs/RUST.md's "Adding a variant" adds this one: a researcher who
    // follows it adds a variant, not a duplicate.
    let guide = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/RUST.md"),
    )
    .unwrap();
    let example = r#"constraints = ["init_pos", "init_vel", "init_acc", "init_jerk", "end_pos", "end_vel", "end_acc", "end_jerk"]"#;
    assert!(guide.contains(example), "docs/RUST.md's example changed");
    assert!(guide.contains(SWING));
    assert!(
        croc_kernel::VariantId::from_name(SWING).is_none(),
        "{SWING} is shipped now"
    );
}
