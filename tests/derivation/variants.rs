//! The kernel's variants against docs/MATH.md section 4, recomputed here without
//! the derivation: every initial prefix (pos, pos+vel, pos+vel+acc) with every
//! subset of the end position, velocity and acceleration is a variant (24),
//! and every other variant (those with jerk constraints) is a combination
//! docs/MATH.md allows; each has the smallest degree whose boundary
//! constraints are independent and leave one control point free, the end
//! point is free without `end_pos`, every other point follows from the free
//! one, the wrench degree is `max(2n - 3, n)`, and the buffer capacities are
//! the largest of these; lookup by name ignores the order of the parts and
//! rejects anything that is not a variant.
//!
//! It guards against a variant dropped from `derivation/variants.toml`, a
//! wrong degree or free point in `derivate.py`, names that disagree with the
//! constraints, and a broken lookup. It does not compare the kernel with
//! `curves.json`: the macro expands that file verbatim, so such a comparison
//! could not fail.

use std::collections::HashSet;

use croc_kernel::Constraint::{self, *};
use croc_kernel::{ConstraintSet, VariantId, MAX_DEGREE, MAX_WRENCH_DEGREE};
use nalgebra::DMatrix;

/// Every initial prefix with every subset of the end constraints, jerks
/// included when `jerk`: `end_jerk` only with `end_acc`, and only sets a
/// curve can meet.
fn combinations(jerk: bool) -> Vec<ConstraintSet> {
    let init = [InitPos, InitVel, InitAcc, InitJerk];
    let end = [EndPos, EndVel, EndAcc, EndJerk];
    let (prefixes, masks) = if jerk { (4, 16) } else { (3, 8) };
    let mut out = Vec::new();
    for len in 1..=prefixes {
        for mask in 0..masks {
            if mask & 8 != 0 && mask & 4 == 0 {
                continue;
            }
            let mut set = init[..len]
                .iter()
                .fold(ConstraintSet::EMPTY, |s, c| s.with(*c));
            for (bit, c) in end.into_iter().enumerate() {
                if mask & (1 << bit) != 0 {
                    set = set.with(c);
                }
            }
            if (1..=12).any(|n| constraint_matrix(set, n).is_some()) {
                out.push(set);
            }
        }
    }
    out
}

/// The constraints on `P_0..P_n` (homogeneous parts, one row each, the same on
/// every axis): the k-th forward difference of `P_0..P_k` for a derivative
/// of order k at the start, mirrored at the end. `None` when a degree-`n`
/// curve cannot meet one (an acceleration on a line).
///
/// The angular momentum's constraints (`init_am`, `end_am`) are on `L`,
/// not on the CoM points: they add no row.
fn constraint_matrix(set: ConstraintSet, n: usize) -> Option<DMatrix<f64>> {
    let rows: Vec<Constraint> = set.iter().filter(|c| !is_angular(*c)).collect();
    let mut a = DMatrix::zeros(rows.len(), n + 1);
    for (i, c) in rows.iter().enumerate() {
        let (order, at_end) = match c {
            InitPos => (0, false),
            InitVel => (1, false),
            InitAcc => (2, false),
            InitJerk => (3, false),
            EndPos => (0, true),
            EndVel => (1, true),
            EndAcc => (2, true),
            EndJerk => (3, true),
            InitAm | EndAm => unreachable!("filtered out"),
        };
        if order > n {
            return None;
        }
        let difference = [
            [1.0, 0.0, 0.0, 0.0],
            [-1.0, 1.0, 0.0, 0.0],
            [1.0, -2.0, 1.0, 0.0],
            [-1.0, 3.0, -3.0, 1.0],
        ][order];
        let start = if at_end { n - order } else { 0 };
        for (k, d) in difference.into_iter().take(order + 1).enumerate() {
            a[(i, start + k)] = d;
        }
    }
    Some(a)
}

/// The smallest degree whose constraints are independent and leave one free point.
fn degree(set: ConstraintSet) -> usize {
    (1..=12)
        .find(|&n| {
            constraint_matrix(set, n).is_some_and(|a| a.rank(1e-9) == a.nrows() && a.nrows() == n)
        })
        .unwrap()
}

fn is_angular(c: Constraint) -> bool {
    matches!(c, InitAm | EndAm)
}

/// The set without the angular momentum's constraints.
fn com_part(set: ConstraintSet) -> ConstraintSet {
    set.iter()
        .filter(|c| !is_angular(*c))
        .fold(ConstraintSet::EMPTY, |s, c| s.with(c))
}

fn names(set: ConstraintSet) -> Vec<&'static str> {
    set.iter().map(Constraint::name).collect()
}

#[test]
fn every_initial_prefix_with_every_end_subset_is_a_variant() {
    let kernel: HashSet<ConstraintSet> = VariantId::ALL
        .iter()
        .map(|v| v.info().constraints)
        .collect();
    assert_eq!(
        kernel.len(),
        VariantId::ALL.len(),
        "two variants share constraints"
    );
    let expected: HashSet<ConstraintSet> = combinations(false).into_iter().collect();
    let allowed: HashSet<ConstraintSet> = combinations(true).into_iter().collect();
    let missing: Vec<_> = expected.difference(&kernel).map(|s| names(*s)).collect();
    // A variant with angular momentum has both of its constraints and a
    // CoM part docs/MATH.md allows.
    let extra: Vec<_> = kernel
        .iter()
        .filter(|s| !allowed.contains(&com_part(**s)) || s.contains(InitAm) != s.contains(EndAm))
        .map(|s| names(*s))
        .collect();
    assert!(missing.is_empty(), "missing from the kernel: {missing:?}");
    assert!(
        extra.is_empty(),
        "not a docs/MATH.md combination: {extra:?}"
    );
    let jerk = kernel
        .iter()
        .filter(|s| s.contains(InitJerk) || s.contains(EndJerk))
        .count();
    assert!(jerk > 0, "no variant with a jerk constraint is shipped");
    let angular = kernel.iter().filter(|s| s.contains(InitAm)).count();
    assert!(angular > 0, "no variant with angular momentum is shipped");
}

#[test]
fn degrees_free_points_and_capacities_follow_math_md() {
    let (mut max_degree, mut max_wrench) = (0, 0);
    for set in VariantId::ALL.map(|v| v.info().constraints) {
        let Some(v) = VariantId::from_constraints(set) else {
            panic!("{:?}: no variant", names(set));
        };
        let info = v.info();
        let n = degree(set);
        let wrench = (2 * n).saturating_sub(3).max(n);
        assert_eq!(
            (info.degree, info.wrench_degree),
            (n, wrench),
            "{}",
            info.name
        );
        if !set.contains(EndPos) {
            assert_eq!(info.free_index, n, "{}: the end point is free", info.name);
        }
        // The others follow from the free point: without its column the system is invertible.
        let a = constraint_matrix(set, n).unwrap();
        let rest = a.remove_column(info.free_index);
        assert!(
            rest.determinant().abs() > 1e-9,
            "{}: P{} is not free",
            info.name,
            info.free_index
        );
        max_degree = max_degree.max(n);
        max_wrench = max_wrench.max(wrench);
    }
    assert_eq!((MAX_DEGREE, MAX_WRENCH_DEGREE), (max_degree, max_wrench));
    // docs/MATH.md's worked examples: (name, degree, free point where it says).
    for (name, n, free) in [
        ("c0_dc0_c1", 3, None),
        ("c0_dc0_dc1_c1", 4, None),
        ("c0_dc0_ddc0_dc1_c1", 5, None),
        ("c0_dc0_ddc0_ddc1_dc1_c1", 6, Some(3)),
        ("c0_dc0_dc1_ddc1", 4, Some(4)),
        ("c0_dc0_dc1", 3, Some(3)),
        ("c0_dc0_ddc0_dddc0_c1", 5, Some(4)),
        ("c0_dc0_ddc0_dddc0_dc1_ddc1", 6, Some(6)),
        ("c0_dc0_dddc1_ddc1_dc1_c1", 6, Some(2)),
    ] {
        let info = VariantId::from_name(name).unwrap().info();
        assert_eq!(info.degree, n, "{name}");
        if let Some(free) = free {
            assert_eq!(info.free_index, free, "{name}");
        }
    }
}

#[test]
fn lookup_ignores_part_order_and_rejects_non_variants() {
    for v in VariantId::ALL {
        let name = v.name();
        assert_eq!(
            ConstraintSet::from_variant_name(name),
            Some(v.info().constraints),
            "{name}"
        );
        let mut parts: Vec<&str> = name.split('_').collect();
        parts.reverse();
        for _ in 0..parts.len() {
            assert_eq!(VariantId::from_name(&parts.join("_")), Some(v), "{parts:?}");
            parts.rotate_left(1);
        }
        let repeated = format!("{name}_{}", parts[0]);
        assert_eq!(VariantId::from_name(&repeated), None, "{repeated}");
    }
    for bad in [
        "",
        "c0__c1",
        "c0_jerk",
        "c0_C1",
        "dc0",
        "dc0_c1",
        "c0_dddc0",
        "c0_dc0_dddc0",
        "c0_dddc1_c1",
    ] {
        assert_eq!(VariantId::from_name(bad), None, "{bad}");
    }
}

#[test]
fn at_rest_capturability_curve_stops_at_its_free_point() {
    // c0_dc0_dc1_ddc1 with dc1 = ddc1 = 0: P2 = P3 = P4 = y (docs/MATH.md section 4).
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
