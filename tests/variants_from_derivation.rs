//! The kernel's variants are exactly those of the derivation output: no
//! hand-written list exists, so a variant added to `derivation/variants.toml`
//! and regenerated is usable from croc-kernel with no other change.

use croc_kernel::{Constraint, ConstraintSet, VariantId, MAX_DEGREE, MAX_WRENCH_DEGREE};

fn derivation() -> croc_codegen::Derivation {
    let text = std::fs::read_to_string(croc_codegen::python::curves_path()).unwrap();
    croc_codegen::load(&text).unwrap()
}

#[test]
fn kernel_variants_are_the_derivation_variants() {
    let d = derivation();
    assert_eq!(VariantId::ALL.len(), d.variants.len());
    for (id, v) in VariantId::ALL.iter().zip(&d.variants) {
        let info = id.info();
        assert_eq!(info.name, v.name);
        assert_eq!(info.degree, v.degree, "{}", v.name);
        assert_eq!(info.free_index, v.free_index, "{}", v.name);
        assert_eq!(info.wrench_degree, v.wrench_degree, "{}", v.name);
        let names: Vec<&str> = info.constraints.iter().map(Constraint::name).collect();
        let expected: Vec<&str> = v.constraints.iter().map(|c| c.name()).collect();
        assert_eq!(names, expected, "{}", v.name);
    }
    assert_eq!(MAX_DEGREE, d.max_degree());
    assert_eq!(MAX_WRENCH_DEGREE, d.max_wrench_degree());
}

#[test]
fn the_shipped_variants_are_there_with_their_degrees() {
    // (name, degree, free point index) as MATH.md section 4 states them.
    let expected = [
        ("c0_dc0_c1", 3, 2),
        ("c0_dc0_dc1", 3, 3),
        ("c0_dc0_dc1_c1", 4, 2),
        ("c0_dc0_ddc0", 3, 3),
        ("c0_dc0_ddc0_c1", 4, 3),
        ("c0_dc0_ddc0_dc1_c1", 5, 3),
        ("c0_dc0_ddc0_ddc1_dc1_c1", 6, 3),
        ("c0_dc0_dc1_ddc1", 4, 4),
        ("c0_dc0_ddc0_dc1_ddc1", 5, 5),
    ];
    for (name, degree, free) in expected {
        let v = VariantId::from_name(name).unwrap_or_else(|| panic!("{name} missing"));
        assert_eq!(v.name(), name);
        assert_eq!(v.info().degree, degree, "{name}");
        assert_eq!(v.info().free_index, free, "{name}");
    }
    // Every init {pos, pos+vel, pos+vel+acc} x end subset of {pos, vel, acc}.
    assert_eq!(VariantId::ALL.len(), 3 * 8);
}

#[test]
fn lookup_ignores_part_order_and_rejects_unknown_names() {
    assert_eq!(
        VariantId::from_name("c1_dc1_ddc1_ddc0_dc0_c0"),
        VariantId::from_name("c0_dc0_ddc0_ddc1_dc1_c1")
    );
    for bad in ["", "c0_c0", "c0_jerk", "dc0", "c0__c1"] {
        assert_eq!(VariantId::from_name(bad), None, "{bad}");
    }
    let set = ConstraintSet::EMPTY
        .with(Constraint::InitPos)
        .with(Constraint::InitVel)
        .with(Constraint::EndVel)
        .with(Constraint::EndAcc);
    assert_eq!(
        VariantId::from_constraints(set).map(VariantId::name),
        Some("c0_dc0_dc1_ddc1")
    );
}

#[test]
fn at_rest_capturability_curve_stops_at_its_free_point() {
    // c0_dc0_dc1_ddc1 with dc1 = ddc1 = 0: P2 = P3 = P4 = y (MATH.md section 4).
    let v = VariantId::from_name("c0_dc0_dc1_ddc1").unwrap();
    let bc = croc_kernel::BoundaryConditions {
        c0: [0.0, 0.0, 0.8],
        dc0: [0.5, 0.0, 0.0],
        duration: 1.0,
        ..Default::default()
    };
    let p = v.control_points(&bc);
    for i in 2..=4 {
        assert_eq!((p[i].alpha, p[i].b), (1.0, [0.0; 3]), "P{i}");
    }
}
