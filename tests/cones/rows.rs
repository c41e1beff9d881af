//! Contact wrench cones computed by the kernel from contacts.

use croc_kernel::cone::{
    check_contact_fields, wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation,
};

const FOOT: (f64, f64) = (0.2172, 0.138);

fn foot(center: [f64; 3]) -> Contact<'static, f64> {
    Contact::Rectangle {
        center,
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: FOOT.0,
        width: FOOT.1,
        mu: 0.5,
    }
}

fn facets(contacts: &[Contact<'_, f64>]) -> Box<HalfSpaces<f64, 1024>> {
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut out: Box<HalfSpaces<f64, 1024>> = Box::default();
    wrench_cone(contacts, &mut ws, &mut out).unwrap();
    out
}

use croc_kernel::cone::{contact_points, generators, ConeError};
use croc_tests::stance::converted;
use croc_tests::{clarabel_in_cone, rank, rng};
use rand::Rng;

/// Every generator satisfies every row, to the kernel's degeneracy
/// tolerance (a generator that close to a facet is on it: the rows may
/// exclude it by that much, the conservative side), and every facet row is
/// tight on `dimension - 1` linearly independent generators (a facet).
fn check_facets(h: &HalfSpaces<f64, 1024>, g: &[[f64; 6]]) {
    let dot = |a: &[f64; 6], b: &[f64; 6]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let unit = |v: &[f64; 6]| v.map(|x| x / dot(v, v).sqrt());
    for (i, row) in h.rows().iter().enumerate() {
        let tight: Vec<[f64; 6]> = g
            .iter()
            .map(unit)
            .filter(|u| dot(row, u).abs() <= 2.0 * <f64 as croc_kernel::Real>::DEGENERACY)
            .collect();
        for u in g.iter().map(unit) {
            assert!(
                dot(row, &u) <= <f64 as croc_kernel::Real>::DEGENERACY,
                "row {i} cuts a generator: {}",
                dot(row, &u)
            );
        }
        if i < h.facets {
            let near: Vec<f64> = {
                let mut v: Vec<f64> = g.iter().map(unit).map(|u| dot(row, &u)).collect();
                v.sort_by(|a, b| b.partial_cmp(a).unwrap());
                v.truncate(8);
                v
            };
            assert!(
                rank(&tight, 1e-10) >= h.dimension - 1,
                "row {i} is not a facet: {} tight, rank {}, nearest values {near:?}",
                tight.len(),
                rank(&tight, 1e-10)
            );
        }
    }
}

#[test]
fn every_row_is_a_facet_of_the_generated_cone() {
    for contacts in [
        vec![foot([0.0, 0.0, 0.0])],
        vec![foot([0.0, 0.1, 0.0]), foot([0.0, -0.1, 0.0])],
        vec![foot([0.3, 0.1, 0.0]), foot([0.0, -0.1, 0.0])],
    ] {
        let h = facets(&contacts);
        let g = generators(&contact_points(&contacts).unwrap());
        check_facets(&h, g.as_slice());
        assert_eq!(h.dimension, 6);
    }
}

#[test]
fn one_point_contact_is_a_three_dimensional_cone() {
    let point = [Contact::Point {
        position: [0.1, 0.2, 0.0],
        normal: [0.0, 0.0, 1.0],
        mu: 0.5,
    }];
    let h = facets(&point);
    assert_eq!(h.dimension, 3);
    assert_eq!(h.facets, 4);
    assert_eq!(h.rows().len(), 4 + 2 * 3); // the pyramid, and tau = p x f as equalities
    let g = generators(&contact_points(&point).unwrap());
    check_facets(&h, g.as_slice());
    // Collinear points: a 5-dimensional cone (no torque about their line... only 5 independent directions).
    let line = [Contact::Points {
        points: &[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0]],
        normal: [0.0, 0.0, 1.0],
        mu: 0.5,
    }];
    let h = facets(&line);
    assert_eq!(h.dimension, 5);
    check_facets(&h, generators(&contact_points(&line).unwrap()).as_slice());
    // Two points on a line skew to the axes: the 5-dimensional cone's
    // normal spreads over all six coordinates (none above 0.5), and the
    // pair confining the span is still there (found by the cone fuzz target).
    let skew = [Contact::Points {
        points: &[[1.024, 0.5, 1.0], [15.9375, 15.9375, 0.4375]],
        normal: [0.0, 0.0, 1.0],
        mu: 0.5,
    }];
    let h = facets(&skew);
    assert_eq!(h.dimension, 5);
    assert_eq!(h.rows().len() - h.facets, 2);
    check_facets(&h, generators(&contact_points(&skew).unwrap()).as_slice());
}

/// A random contact: a rectangle or a point, tilted up to 45 degrees.
fn random_contact(rng: &mut rand_chacha::ChaCha8Rng) -> Contact<'static, f64> {
    let tilt = rng.gen_range(0.0..std::f64::consts::FRAC_PI_4);
    let heading = rng.gen_range(0.0..std::f64::consts::TAU);
    let normal = [
        tilt.sin() * heading.cos(),
        tilt.sin() * heading.sin(),
        tilt.cos(),
    ];
    let center = [
        rng.gen_range(-0.5..0.5),
        rng.gen_range(-0.5..0.5),
        rng.gen_range(0.0..0.3),
    ];
    let mu = rng.gen_range(0.2..1.0);
    if rng.gen_bool(0.7) {
        Contact::Rectangle {
            center,
            orientation: Orientation::Normal(normal),
            length: rng.gen_range(0.05..0.3),
            width: rng.gen_range(0.05..0.2),
            mu,
        }
    } else {
        Contact::Point {
            position: center,
            normal,
            mu,
        }
    }
}

#[test]
fn membership_agrees_with_an_lp_on_the_generators() {
    let mut rng = rng(7);
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let (mut inside, mut outside, mut skipped, mut peak) = (0, 0, 0, 0);
    for stance in 0..1000 {
        let contacts: Vec<Contact<'_, f64>> = (0..rng.gen_range(1..=4))
            .map(|_| random_contact(&mut rng))
            .collect();
        wrench_cone(&contacts, &mut ws, &mut h).unwrap_or_else(|e| panic!("stance {stance}: {e}"));
        peak = peak.max(h.peak_rays);
        let g = generators(&contact_points(&contacts).unwrap());
        let g = g.as_slice();
        check_facets(&h, g);
        for k in 0..8 {
            // Half inside by construction, half random directions.
            let w: [f64; 6] = if k % 2 == 0 {
                let mut w = [0.0; 6];
                for col in g {
                    let l = rng.gen_range(0.0..1.0);
                    for (a, b) in w.iter_mut().zip(col) {
                        *a += l * b;
                    }
                }
                w
            } else {
                std::array::from_fn(|_| rng.gen_range(-1.0..1.0))
            };
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            let depth = h
                .rows()
                .iter()
                .map(|r| r.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>())
                .fold(f64::MIN, f64::max)
                / norm;
            if depth.abs() < 1e-6 {
                skipped += 1;
                continue;
            }
            match clarabel_in_cone(g, w) {
                Some(lp) => {
                    assert_eq!(
                        lp,
                        depth < 0.0,
                        "stance {stance}: H says depth {depth}, LP says {lp}"
                    );
                    if lp {
                        inside += 1
                    } else {
                        outside += 1
                    }
                }
                None => skipped += 1,
            }
        }
    }
    eprintln!("inside {inside}, outside {outside}, skipped {skipped}, peak rays {peak}");
    assert!(inside > 1000 && outside > 1000 && skipped < 500);
}

/// The largest relative distance to `cone(g)` (NNLS, independent of the
/// kernel) of random wrenches the rows admit.
fn worst_admitted(rows: &[[f64; 6]], g: &[[f64; 6]], rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
    let a = nalgebra::DMatrix::from_fn(6, g.len(), |i, j| g[j][i]);
    let mut worst: f64 = 0.0;
    for _ in 0..3000 {
        let w: [f64; 6] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
        let admitted = rows
            .iter()
            .all(|r| r.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>() <= 0.0);
        if admitted {
            let b = nalgebra::DVector::from_iterator(6, w);
            worst = worst.max(croc_cli::verify::nnls(&a, &b) / b.norm());
        }
    }
    worst
}

/// Data given to single precision leaves near-degeneracies of 1e-7 in a
/// stance: a foot's corners measured as four points on an inclined plane
/// (no longer exactly coplanar), generators handed over in f32. The cone
/// must still admit nothing the contacts cannot push (it once admitted
/// wrenches 96% outside, on such generators), in f64 and in f32.
#[test]
fn rows_never_admit_wrenches_the_contacts_cannot_make() {
    let mut rng = rng(17);
    let mut ws: Box<ConeWorkspace<f64, 8192>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let mut ws32: Box<ConeWorkspace<f32, 8192>> = Box::default();
    let mut h32: Box<HalfSpaces<f32, 1024>> = Box::default();
    let single = |v: [f64; 3]| v.map(|x| x as f32 as f64);
    let (mut exact, mut measured, mut handed, mut narrow) = (0f64, 0f64, 0f64, 0f64);
    for stance in 0..150 {
        let contacts: Vec<Contact<'_, f64>> = (0..rng.gen_range(1..=4))
            .map(|_| random_contact(&mut rng))
            .collect();
        let points = contact_points(&contacts).unwrap();
        let g = generators(&points);
        wrench_cone(&contacts, &mut ws, &mut h).unwrap_or_else(|e| panic!("stance {stance}: {e}"));
        exact = exact.max(worst_admitted(h.rows(), g.as_slice(), &mut rng));
        // Every contact point measured to single precision, one by one.
        let corners: Vec<[[f64; 3]; 1]> = points.as_slice().iter().map(|p| [single(p.0)]).collect();
        let as_points: Vec<Contact<'_, f64>> = corners
            .iter()
            .zip(points.as_slice())
            .map(|(c, p)| Contact::Points {
                points: c,
                normal: p.1,
                mu: p.2,
            })
            .collect();
        let g_measured = generators(&contact_points(&as_points).unwrap());
        wrench_cone(&as_points, &mut ws, &mut h).unwrap_or_else(|e| panic!("stance {stance}: {e}"));
        measured = measured.max(worst_admitted(h.rows(), g_measured.as_slice(), &mut rng));
        // The generators themselves handed over in f32.
        let g_handed: Vec<[f64; 6]> = g
            .as_slice()
            .iter()
            .map(|c| c.map(|x| x as f32 as f64))
            .collect();
        croc_kernel::cone::cone_facets(&g_handed, &mut ws, &mut h).unwrap();
        handed = handed.max(worst_admitted(h.rows(), &g_handed, &mut rng));
        // And computed in f32 from them.
        let g32: Vec<[f32; 6]> = g.as_slice().iter().map(|c| c.map(|x| x as f32)).collect();
        croc_kernel::cone::cone_facets(&g32, &mut ws32, &mut h32).unwrap();
        let rows: Vec<[f64; 6]> = h32.rows().iter().map(|r| r.map(f64::from)).collect();
        narrow = narrow.max(worst_admitted(&rows, &g_handed, &mut rng));
    }
    eprintln!(
        "worst admitted distance: exact {exact:e}, measured points {measured:e}, \
         f32 generators {handed:e}, f32 kernel {narrow:e}"
    );
    assert!(
        exact < 1e-12 && measured < 1e-12 && handed < 1e-12,
        "{exact:e} {measured:e} {handed:e}"
    );
    assert!(narrow < 1e-5, "{narrow:e}");
}

#[test]
fn bad_contacts_are_typed_errors() {
    let mut ws: Box<ConeWorkspace<f64, 256>> = Box::default();
    let mut out: Box<HalfSpaces<f64, 32>> = Box::default();
    // Each error is the cone's; a bad field is also what the check of the
    // fields alone finds (a front end's refusal before any work), which
    // sees nothing wrong where only the points' relations or the
    // capacities are.
    let mut run = |c: &[Contact<'_, f64>]| {
        let error = wrench_cone(c, &mut ws, &mut out).unwrap_err();
        let fields = check_contact_fields(c);
        match error {
            ConeError::DuplicatePoint { .. }
            | ConeError::TooManyPoints { .. }
            | ConeError::TooManyFacets { .. }
            | ConeError::TooManyRays { .. } => assert_eq!(fields, Ok(()), "{c:?}"),
            _ => assert_eq!(fields, Err(error), "{c:?}"),
        }
        error
    };
    let n = [0.0, 0.0, 1.0];
    assert_eq!(run(&[]), ConeError::NoContact);
    // Beyond the accepted ranges: said so, not mistaken for a duplicate.
    let far = [[1e200, 0.0, 0.0], [1e200, 0.1, 0.0]];
    assert_eq!(
        run(&[Contact::Points {
            points: &far,
            normal: n,
            mu: 0.5
        }]),
        ConeError::OutOfRange {
            contact: 0,
            what: "position"
        }
    );
    assert_eq!(
        run(&[Contact::Point {
            position: [0.0; 3],
            normal: n,
            mu: 1e5
        }]),
        ConeError::OutOfRange {
            contact: 0,
            what: "mu"
        }
    );
    assert_eq!(
        run(&[Contact::Point {
            position: [0.0; 3],
            normal: [0.0; 3],
            mu: 0.5
        }]),
        ConeError::ZeroNormal { contact: 0 }
    );
    assert_eq!(
        run(&[
            foot([0.0; 3]),
            Contact::Point {
                position: [1.0; 3],
                normal: [0.0, 0.0, 2e9],
                mu: 0.5
            }
        ]),
        ConeError::OutOfRange {
            contact: 1,
            what: "normal"
        }
    );
    assert_eq!(
        run(&[Contact::Point {
            position: [0.0; 3],
            normal: n,
            mu: 0.0
        }]),
        ConeError::NonPositiveFriction { contact: 0 }
    );
    assert_eq!(
        run(&[Contact::Point {
            position: [f64::NAN, 0.0, 0.0],
            normal: n,
            mu: 0.5
        }]),
        ConeError::NonFinite { contact: 0 }
    );
    assert_eq!(
        run(&[Contact::Points {
            points: &[[0.0; 3], [0.0; 3]],
            normal: n,
            mu: 0.5
        }]),
        ConeError::DuplicatePoint { contact: 0 }
    );
    let rect = |length: f64| Contact::Rectangle {
        center: [0.0; 3],
        orientation: Orientation::Normal(n),
        length,
        width: 0.1,
        mu: 0.5,
    };
    assert_eq!(
        run(&[rect(0.0)]),
        ConeError::NonPositiveSize {
            contact: 0,
            what: "length"
        }
    );
    let skew = Contact::Rectangle {
        center: [0.0; 3],
        orientation: Orientation::Rotation([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        length: 0.1,
        width: 0.1,
        mu: 0.5,
    };
    assert_eq!(run(&[skew]), ConeError::NotARotation { contact: 0 });
    // Beyond crate::limits: typed errors, not zero or wrong generators.
    let out_of_range = |what| ConeError::OutOfRange { contact: 0, what };
    assert_eq!(
        run(&[Contact::Point {
            position: [0.0; 3],
            normal: n,
            mu: 5e169
        }]),
        out_of_range("mu")
    );
    assert_eq!(
        run(&[Contact::Points {
            points: &[[0.0; 3], [-1.0, 1e38, 1e3]],
            normal: n,
            mu: 0.5
        }]),
        out_of_range("position")
    );
    let placed = |center: [f64; 3], length: f64| Contact::Rectangle {
        center,
        orientation: Orientation::Normal(n),
        length,
        width: 0.1,
        mu: 0.5,
    };
    assert_eq!(run(&[placed([0.0, 2e4, 0.0], 0.1)]), out_of_range("center"));
    assert_eq!(run(&[rect(1e5)]), out_of_range("length"));
    // The closed form accepts what the corners do: a rectangle too small
    // for its distance from the origin has coinciding corners (found by
    // the cone fuzz target).
    assert_eq!(
        run(&[placed([1e4, 0.0, 0.0], 1e-9)]),
        ConeError::DuplicatePoint { contact: 0 }
    );
    let many: Vec<[f64; 3]> = (0..33).map(|i| [i as f64, 0.0, 0.0]).collect();
    assert_eq!(
        run(&[Contact::Points {
            points: &many,
            normal: n,
            mu: 0.5
        }]),
        ConeError::TooManyPoints { capacity: 32 }
    );
    // Capacity of the output and of the workspace are errors too.
    let two = [foot([0.3, 0.1, 0.0]), foot([0.0, -0.1, 0.0])];
    assert_eq!(
        run(&two),
        ConeError::TooManyFacets {
            capacity: 32,
            needed: 38
        }
    );
    let mut tiny_ws: Box<ConeWorkspace<f64, 8>> = Box::default();
    let mut big_out: Box<HalfSpaces<f64, 1024>> = Box::default();
    assert_eq!(
        wrench_cone(&two, &mut tiny_ws, &mut big_out).unwrap_err(),
        ConeError::TooManyRays { capacity: 8 }
    );
}

#[test]
fn the_closed_form_rectangle_equals_the_general_algorithm() {
    use croc_kernel::cone::rectangle_cone;
    let mut rng = rng(8);
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut general: Box<HalfSpaces<f64, 1024>> = Box::default();
    for case in 0..300 {
        let tilt = if case == 0 {
            0.0
        } else {
            rng.gen_range(0.0..std::f64::consts::FRAC_PI_4)
        };
        let heading = rng.gen_range(0.0..std::f64::consts::TAU);
        let normal = [
            tilt.sin() * heading.cos(),
            tilt.sin() * heading.sin(),
            tilt.cos(),
        ];
        let rect = Contact::Rectangle {
            center: [
                rng.gen_range(-0.5..0.5),
                rng.gen_range(-0.5..0.5),
                rng.gen_range(0.0..0.3),
            ],
            orientation: Orientation::Normal(normal),
            length: rng.gen_range(0.05..0.3),
            width: rng.gen_range(0.05..0.2),
            mu: rng.gen_range(0.2..1.0),
        };
        let closed = rectangle_cone(&rect)
            .unwrap()
            .expect("a Normal rectangle is lined up with its pyramids");
        // The general algorithm on the same generators (wrench_cone would take the fast path).
        let g = generators(&contact_points(&[rect]).unwrap());
        croc_kernel::cone::cone_facets(g.as_slice(), &mut ws, &mut general).unwrap();
        assert_eq!(general.facets, 16, "case {case}");
        for row in &closed {
            let nearest = nearest_row(general.rows(), row);
            assert!(
                nearest < 1e-9,
                "case {case}: closed-form row {row:?} not in the general cone ({nearest})"
            );
        }
    }
    // A foot yawed away from its pyramids has no closed form here.
    let yaw = 0.3f64;
    let (c, s) = (yaw.cos(), yaw.sin());
    let yawed = Contact::Rectangle {
        center: [0.0; 3],
        orientation: Orientation::Rotation([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]),
        length: 0.2,
        width: 0.1,
        mu: 0.5,
    };
    assert_eq!(rectangle_cone(&yawed).unwrap(), None);
}

#[test]
fn the_cache_serves_repeated_stances_and_a_step_is_specified_from_contacts() {
    use croc_kernel::cone::ConeCache;
    use croc_kernel::problem::Stance;
    use croc_kernel::problem::{
        solve_first_feasible, Cost, ProblemKind, Status, Support, Workspace,
    };
    use croc_tests::{assert_verified, TestPhase};
    let both = [foot([0.0, 0.1, 0.0]), foot([0.0, -0.1, 0.0])];
    let left = [foot([0.0, 0.1, 0.0])];
    let after = [foot([0.0, 0.1, 0.0]), foot([0.3, -0.1, 0.0])];
    let stances = [
        Stance {
            contacts: &both,
            kinematics: None,
        },
        Stance {
            contacts: &left,
            kinematics: None,
        },
        Stance {
            contacts: &after,
            kinematics: None,
        },
    ];
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut cache: Box<ConeCache<f64, 4, 512>> = Box::default();
    let mut qp_ws: Box<Workspace<f64, 8192>> = Box::default();
    for round in 0..2 {
        let phases = cache.phases(&stances, &mut ws).unwrap();
        let phases = phases.as_slice();
        let rows = |p: &croc_kernel::problem::Phase<'_, f64>| match p.support {
            Support::Contact(cone) => cone.h_rows.len(),
            Support::Flight => 0,
        };
        assert_eq!(phases.iter().map(rows).collect::<Vec<_>>(), [16, 16, 38]);
        let mut problem =
            croc_tests::problem(phases, ProblemKind::Transition, "c0_dc0_ddc0_ddc1_dc1_c1");
        problem.goal.c = [0.15, 0.0, 0.8];
        problem.cost = Cost::Acceleration;
        let candidates: [&[f64]; 3] = [&[0.3, 0.3, 0.3], &[0.6, 0.6, 0.6], &[0.8, 0.8, 0.8]];
        let (s, winner) = solve_first_feasible(&problem, &candidates, &mut qp_ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "round {round}");
        assert!(winner.is_some());
        // The same stances as the verifier sees them: contacts, not rows.
        let spec = |c: [f64; 3]| croc_tests::foot(c);
        let check = [
            TestPhase::contacts(vec![spec([0.0, 0.1, 0.0]), spec([0.0, -0.1, 0.0])]),
            TestPhase::contacts(vec![spec([0.0, 0.1, 0.0])]),
            TestPhase::contacts(vec![spec([0.0, 0.1, 0.0]), spec([0.3, -0.1, 0.0])]),
        ];
        assert_verified(&problem, &check, candidates[winner.unwrap()], s, 1000);
        assert_eq!(cache.stats(), (3 * round as u64, 3), "round {round}");
    }
    // A fourth and fifth stance evict the least recently used entry.
    let right = [foot([0.3, -0.1, 0.0])];
    let other = [foot([0.5, 0.1, 0.0])];
    cache.cone(&right, &mut ws).unwrap();
    cache.cone(&other, &mut ws).unwrap();
    assert_eq!(cache.stats(), (3, 5));
    // More distinct stances in one call than entries: an error, not a wrong cone.
    let many = [
        Stance {
            contacts: &both,
            kinematics: None,
        },
        Stance {
            contacts: &left,
            kinematics: None,
        },
        Stance {
            contacts: &after,
            kinematics: None,
        },
        Stance {
            contacts: &right,
            kinematics: None,
        },
        Stance {
            contacts: &other,
            kinematics: None,
        },
    ];
    assert_eq!(
        cache.phases(&many, &mut ws).unwrap_err(),
        ConeError::CacheFull { capacity: 4 }
    );
}

#[test]
fn squeezing_two_opposite_walls_allows_every_wrench() {
    // Friction on two facing walls can hold any force and torque: the cone
    // is the whole space and has no rows at all.
    let walls = [
        Contact::Rectangle {
            center: [0.0, 0.4, 1.0],
            orientation: Orientation::Normal([0.0, -1.0, 0.0]),
            length: 0.1,
            width: 0.1,
            mu: 0.5,
        },
        Contact::Rectangle {
            center: [0.0, -0.4, 1.0],
            orientation: Orientation::Normal([0.0, 1.0, 0.0]),
            length: 0.1,
            width: 0.1,
            mu: 0.5,
        },
    ];
    let h = facets(&walls);
    assert_eq!((h.rows().len(), h.dimension), (0, 6));
    let g = generators(&contact_points(&walls).unwrap());
    let mut rng = rng(9);
    for _ in 0..50 {
        let w: [f64; 6] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
        assert_eq!(clarabel_in_cone(g.as_slice(), w), Some(true));
    }
}

#[test]
fn a_yawed_foot_goes_through_the_general_algorithm() {
    let yaw = 0.3f64;
    let (c, s) = (yaw.cos(), yaw.sin());
    let yawed = [Contact::Rectangle {
        center: [0.1, 0.0, 0.0],
        orientation: Orientation::Rotation([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    }];
    let h = facets(&yawed);
    assert_eq!(h.dimension, 6);
    assert!(h.peak_rays > 0, "not the closed form");
    check_facets(&h, generators(&contact_points(&yawed).unwrap()).as_slice());
}

#[test]
fn more_stances_than_phases_is_an_error() {
    use croc_kernel::cone::ConeCache;
    use croc_kernel::problem::Stance;
    let one = [foot([0.0; 3])];
    let stances = [Stance {
        contacts: &one,
        kinematics: None,
    }; 9];
    let mut ws: Box<ConeWorkspace<f64, 256>> = Box::default();
    let mut cache: Box<ConeCache<f64, 2, 64>> = Box::default();
    assert_eq!(
        cache.phases(&stances, &mut ws).unwrap_err(),
        ConeError::TooManyStances { capacity: 8 }
    );
}

/// Two feet tilted about 15 degrees in different directions, with their own
/// friction (found by the 10^5-problem cross-check, case 69463 of seed
/// 2026): the double description once polished a ray into one that cut an
/// inserted generator by 1.3%, because its safeguard compared maxima over
/// every generator, inserted or not; the cone then failed its final check
/// (`ConeError::Numerical`) for a stance a robot can stand on. Now a cone of
/// facets only, admitting nothing the contacts cannot push.
#[test]
fn two_feet_tilted_apart_have_their_cone() {
    let feet = [
        Contact::Rectangle {
            center: [
                -0.0036403581197735693,
                0.10722989941569755,
                -0.02018165495190576,
            ],
            orientation: Orientation::Rotation([
                [
                    0.987821068261676,
                    -0.04359689033363344,
                    -0.14936146843010836,
                ],
                [
                    -5.6960102339751436e-5,
                    0.959841358070482,
                    -0.2805433372813536,
                ],
                [0.15559413181064335, 0.27713512677148977, 0.9481490324075864],
            ]),
            length: 0.21155696797383639,
            width: 0.09902340514751642,
            mu: 0.7202115183975927,
        },
        Contact::Rectangle {
            center: [
                -0.046087396048785804,
                -0.1071256429155711,
                -0.0005090189220605668,
            ],
            orientation: Orientation::Rotation([
                [0.9651619129858983, 0.05925806982098736, -0.2548547878351366],
                [
                    -0.056363720109409404,
                    0.998236070375955,
                    0.01865151081816055,
                ],
                [
                    0.25551049445537394,
                    -0.0036371639312504575,
                    0.9667994405571962,
                ],
            ]),
            length: 0.19240250734188985,
            width: 0.12652347227769162,
            mu: 0.6109847745593392,
        },
    ];
    let h = facets(&feet);
    let points = contact_points(&feet).unwrap();
    let g: Vec<[f64; 6]> = generators(&points).as_slice().to_vec();
    assert_eq!(g.len(), 32);
    check_facets(&h, &g);
    let worst = worst_admitted(h.rows(), &g, &mut rng(69463));
    assert!(
        worst <= 1e-9,
        "admits a wrench {worst} outside the contacts' cone"
    );
}

/// Stances whose contact points are one rectangle lined up with their
/// pyramids (two feet side by side, a foot given as its corners, with
/// points inside) take the closed form (no ray of the double description)
/// and give the general algorithm's cone on the same generators; so do
/// staggered feet through the double description on their hull, on
/// slopes to 45 degrees.
#[test]
fn a_stance_whose_hull_is_a_lined_up_rectangle_has_the_closed_form() {
    let mut rng = rng(21);
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut general: Box<HalfSpaces<f64, 1024>> = Box::default();
    for case in 0..200 {
        let tilt = if case < 3 {
            0.0
        } else {
            rng.gen_range(0.0..std::f64::consts::FRAC_PI_4)
        };
        let heading = rng.gen_range(0.0..std::f64::consts::TAU);
        let n = [
            tilt.sin() * heading.cos(),
            tilt.sin() * heading.sin(),
            tilt.cos(),
        ];
        // The pyramids' tangents (docs/MATH.md section 3): t1 = n x e_y.
        let t1 = {
            let v = [-n[2], 0.0, n[0]];
            let l = (v[0] * v[0] + v[2] * v[2]).sqrt();
            v.map(|x| x / l)
        };
        let t2 = [
            n[1] * t1[2] - n[2] * t1[1],
            n[2] * t1[0] - n[0] * t1[2],
            n[0] * t1[1] - n[1] * t1[0],
        ];
        let at = |o: [f64; 3], a: f64, b: f64| [0, 1, 2].map(|k| o[k] + a * t1[k] + b * t2[k]);
        let origin = [
            rng.gen_range(-0.5..0.5),
            rng.gen_range(-0.5..0.5),
            rng.gen_range(0.0..0.3),
        ];
        let (length, width) = (rng.gen_range(0.05..0.3), rng.gen_range(0.05..0.2));
        let gap = rng.gen_range(0.0..0.3);
        let mu = rng.gen_range(0.2..1.0);
        let feet = [-1.0, 1.0].map(|side| Contact::Rectangle {
            center: at(origin, 0.0, side * (width + gap) / 2.0),
            orientation: Orientation::Normal(n),
            length,
            width,
            mu,
        });
        let (hl, hw) = (length / 2.0, width / 2.0);
        let corners = [
            at(origin, -hl, -hw),
            at(origin, hl, -hw),
            at(origin, hl, hw),
            at(origin, -hl, hw),
            at(origin, 0.3 * hl, -0.2 * hw),
        ];
        let points = [Contact::Points {
            points: &corners,
            normal: n,
            mu,
        }];
        // One foot half a length ahead: a hexagonal hull, the double
        // description (whose hull once dropped a corner on such slopes:
        // corners' x a rounding apart sorted the wrong way).
        let staggered = [-1.0, 1.0].map(|side| Contact::Rectangle {
            center: at(origin, side * length / 4.0, side * (width + gap) / 2.0),
            orientation: Orientation::Normal(n),
            length,
            width,
            mu,
        });
        for (stance, closed_form) in [
            (&feet[..], true),
            (&points[..], true),
            (&staggered[..], false),
        ] {
            let fast = facets(stance);
            if closed_form {
                assert_eq!(fast.peak_rays, 0, "case {case}: not the closed form");
            }
            let g = generators(&contact_points(stance).unwrap());
            croc_kernel::cone::cone_facets(g.as_slice(), &mut ws, &mut general).unwrap();
            assert_eq!(fast.rows().len(), general.rows().len(), "case {case}");
            for row in fast.rows() {
                let nearest = nearest_row(general.rows(), row);
                assert!(nearest < 1e-9, "case {case}: row {row:?} off by {nearest}");
            }
        }
    }
}

/// The largest-entry distance from `row` to the nearest of `rows`.
fn nearest_row(rows: &[[f64; 6]], row: &[f64; 6]) -> f64 {
    rows.iter()
        .map(|g| {
            g.iter()
                .zip(row)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .fold(f64::MAX, f64::min)
}

/// The incidence rows' width (`ConeWorkspace`'s `WORDS`) changes where the
/// double description finds its pairs, not which: on random stances of one
/// to four contacts, whose rays pass the narrow rows' 128 slots, every
/// width gives the same rows bit for bit, in f64 and f32.
#[test]
fn narrow_incidence_rows_give_the_same_cones() {
    fn same<F: croc_kernel::Real>(stance: &[Contact<'_, F>]) -> usize {
        let mut wide: Box<ConeWorkspace<F, 2048>> = Box::default();
        let mut narrow: Box<ConeWorkspace<F, 2048, 2>> = Box::default();
        let mut three: Box<ConeWorkspace<F, 2048, 3>> = Box::default();
        let mut a: Box<HalfSpaces<F, 1024>> = Box::default();
        let mut b: Box<HalfSpaces<F, 1024>> = Box::default();
        let mut c: Box<HalfSpaces<F, 1024>> = Box::default();
        let ra = wrench_cone(stance, &mut wide, &mut a);
        let rb = wrench_cone(stance, &mut narrow, &mut b);
        let rc = wrench_cone(stance, &mut three, &mut c);
        assert_eq!(ra, rb);
        assert_eq!(ra, rc);
        let bits = |h: &HalfSpaces<F, 1024>| -> Vec<u64> {
            h.rows().iter().flatten().map(|v| v.to_bits_u64()).collect()
        };
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(bits(&a), bits(&c));
        a.peak_rays
    }
    let mut rng = rng(33);
    let mut past_narrow = 0;
    for _ in 0..60 {
        let n = rng.gen_range(1..=4);
        let stance: Vec<_> = (0..n).map(|_| random_contact(&mut rng)).collect();
        if same(&stance) > 128 {
            past_narrow += 1;
        }
        let stance32: Vec<Contact<'_, f32>> = stance.iter().map(in_f32).collect();
        same(&stance32);
    }
    assert!(
        past_narrow >= 5,
        "only {past_narrow} stances used more than 128 slots"
    );
}

/// A contact of [`random_contact`] rounded to f32.
fn in_f32(c: &Contact<'_, f64>) -> Contact<'static, f32> {
    converted(c, |x| x as f32)
}
