//! The kernel's contact wrench cones against cdd in exact arithmetic.
//!
//! `fixtures/cones/cones.json` is written by `fixtures/cones/exact_cones.py`
//! (pycddlib, rational numbers, generators built exactly from docs/MATH.md
//! section 3). For every stance in it the kernel's cone must have the same
//! dimension, the same number of facets and the same facet rows (1e-9), in
//! f64 through `wrench_cone` and through the general algorithm
//! (`cone_facets`, also for the single foot that `wrench_cone` gives the
//! closed form), and the same facet counts and rows (1e-4) in f32. The default tests need no
//! Python; `committed_fixture_is_fresh` (ignored: it builds pycddlib) reruns
//! the script with `--check`:
//!
//! `cargo test -p croc-tests --test cones -- cdd --ignored`

use std::path::PathBuf;

use croc_kernel::cone::{
    cone_facets, contact_points, generators, wrench_cone, ConeWorkspace, Contact, HalfSpaces,
    Orientation,
};
use croc_kernel::Real;
use serde::Deserialize;

/// Matching tolerance on every entry of a unit row, f64.
const TOL: f64 = 1e-9;
/// The same in f32 (the f32 kernel agrees with f64 to 1e-4 elsewhere too).
const TOL_F32: f64 = 1e-4;

#[derive(Deserialize)]
struct Fixture {
    stances: Vec<Stance>,
}

#[derive(Deserialize)]
struct Stance {
    name: String,
    contacts: Vec<FixtureContact>,
    dimension: usize,
    facets: usize,
    equalities: usize,
    facet_rows: Vec<[f64; 6]>,
    equality_rows: Vec<[f64; 6]>,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
enum FixtureContact {
    Rectangle {
        center: [f64; 3],
        normal: [f64; 3],
        length: f64,
        width: f64,
        mu: f64,
    },
    Point {
        position: [f64; 3],
        normal: [f64; 3],
        mu: f64,
    },
}

fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/cones")
}

fn fixture() -> Vec<Stance> {
    let path = fixture_dir().join("cones.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let fixture: Fixture = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{} is not a cone fixture: {e}", path.display()));
    for s in &fixture.stances {
        // The file is consistent with itself.
        assert_eq!(s.facet_rows.len(), s.facets, "{}", s.name);
        assert_eq!(s.equality_rows.len(), s.equalities, "{}", s.name);
        assert_eq!(s.dimension + s.equalities, 6, "{}", s.name);
    }
    fixture.stances
}

/// The stance's contacts in the kernel's types, in precision `F`.
fn contacts<F: Real>(stance: &Stance) -> Vec<Contact<'static, F>> {
    let v = |a: [f64; 3]| a.map(F::from_f64);
    stance
        .contacts
        .iter()
        .map(|c| match *c {
            FixtureContact::Rectangle {
                center,
                normal,
                length,
                width,
                mu,
            } => Contact::Rectangle {
                center: v(center),
                orientation: Orientation::Normal(v(normal)),
                length: F::from_f64(length),
                width: F::from_f64(width),
                mu: F::from_f64(mu),
            },
            FixtureContact::Point {
                position,
                normal,
                mu,
            } => Contact::Point {
                position: v(position),
                normal: v(normal),
                mu: F::from_f64(mu),
            },
        })
        .collect()
}

fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Index and distance of the row of `rows` nearest to `row`.
fn nearest(row: &[f64; 6], rows: &[[f64; 6]]) -> (usize, f64) {
    rows.iter()
        .enumerate()
        .map(|(i, r)| (i, distance(row, r)))
        .fold(
            (usize::MAX, f64::INFINITY),
            |a, b| if b.1 < a.1 { b } else { a },
        )
}

/// Orthonormal basis of the span of `rows` (Gram-Schmidt).
fn orthonormal(rows: &[[f64; 6]]) -> Vec<[f64; 6]> {
    let mut basis: Vec<[f64; 6]> = Vec::new();
    for row in rows {
        let r = residual(row, &basis);
        let n = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > 1e-6 {
            basis.push(r.map(|x| x / n));
        }
    }
    basis
}

/// `row` minus its projection on the orthonormal `basis`.
fn residual(row: &[f64; 6], basis: &[[f64; 6]]) -> [f64; 6] {
    let mut r = *row;
    for q in basis {
        let k: f64 = r.iter().zip(q).map(|(a, b)| a * b).sum();
        for (a, b) in r.iter_mut().zip(q) {
            *a -= k * b;
        }
    }
    r
}

/// The kernel's cone equals the fixture's: dimension, facet count, facet
/// rows matched one to one within `TOL`, equality rows spanning the same
/// space.
fn assert_same_cone(label: &str, h: &HalfSpaces<f64, 1024>, stance: &Stance) {
    assert_eq!(
        h.dimension, stance.dimension,
        "{label}: kernel dimension {} vs cdd {}",
        h.dimension, stance.dimension
    );
    assert_eq!(
        h.facets, stance.facets,
        "{label}: kernel has {} facets, exact cdd {}",
        h.facets, stance.facets
    );
    let (facets, equalities) = h.rows().split_at(h.facets);
    let mut matched = vec![false; stance.facets];
    for (i, row) in facets.iter().enumerate() {
        let (j, d) = nearest(row, &stance.facet_rows);
        assert!(
            d <= TOL,
            "{label}: kernel row {i} {row:?} is no cdd facet (nearest {d:e} away)"
        );
        assert!(
            !matched[j],
            "{label}: two kernel rows match cdd facet {j} {:?}",
            stance.facet_rows[j]
        );
        matched[j] = true;
    }
    for (j, row) in stance.facet_rows.iter().enumerate() {
        let (_, d) = nearest(row, facets);
        assert!(
            d <= TOL,
            "{label}: cdd facet {j} {row:?} missing from the kernel's (nearest {d:e} away)"
        );
    }
    // Equalities: the kernel writes each as a pair c, -c.
    assert_eq!(
        equalities.len(),
        2 * stance.equalities,
        "{label}: kernel has {} equality rows, cdd {} equalities",
        equalities.len(),
        stance.equalities
    );
    let cdd_basis = orthonormal(&stance.equality_rows);
    assert_eq!(
        cdd_basis.len(),
        stance.equalities,
        "{label}: cdd equalities"
    );
    assert_eq!(
        orthonormal(equalities).len(),
        stance.equalities,
        "{label}: the kernel's equality rows span too little"
    );
    for (i, row) in equalities.iter().enumerate() {
        let r = residual(row, &cdd_basis);
        let off = r.iter().map(|x| x.abs()).fold(0.0, f64::max);
        assert!(
            off <= TOL,
            "{label}: kernel equality row {i} {row:?} leaves cdd's equality space by {off:e}"
        );
    }
}

#[test]
fn the_fixture_covers_the_stances_it_should() {
    let stances = fixture();
    let names: Vec<&str> = stances.iter().map(|s| s.name.as_str()).collect();
    for name in [
        "one_foot",
        "two_feet_side_by_side",
        "two_feet_offset",
        "inclined_and_flat_feet",
        "three_contacts",
        "four_contacts",
        "one_point",
        "two_points",
    ] {
        assert!(names.contains(&name), "no stance {name} in {names:?}");
    }
    assert!(stances.iter().any(|s| s.equalities > 0));
}

#[test]
fn f64_cones_equal_exact_cdd() {
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    for stance in fixture() {
        let contacts = contacts::<f64>(&stance);
        wrench_cone(&contacts, &mut ws, &mut h)
            .unwrap_or_else(|e| panic!("{}: wrench_cone: {e}", stance.name));
        assert_same_cone(&format!("{} (wrench_cone)", stance.name), &h, &stance);
        // The general algorithm on the same generators (for a single foot
        // wrench_cone took the closed form instead).
        let g = generators(&contact_points(&contacts).unwrap());
        cone_facets(g.as_slice(), &mut ws, &mut h)
            .unwrap_or_else(|e| panic!("{}: cone_facets: {e}", stance.name));
        assert_same_cone(&format!("{} (cone_facets)", stance.name), &h, &stance);
    }
}

/// The f32 cone of `contacts` against the fixture: `None` when it agrees
/// (dimension, facet and equality counts, facet rows within `TOL_F32`),
/// else what differs.
fn f32_disagreement(label: &str, h: &HalfSpaces<f32, 1024>, stance: &Stance) -> Option<String> {
    let counts = (h.dimension, h.facets, h.rows().len() - h.facets);
    let exact = (stance.dimension, stance.facets, 2 * stance.equalities);
    if counts != exact {
        let rows: Vec<[f64; 6]> = h.rows()[..h.facets]
            .iter()
            .map(|r| r.map(f64::from))
            .collect();
        let missing: Vec<usize> = (0..stance.facets)
            .filter(|&j| nearest(&stance.facet_rows[j], &rows).1 > TOL_F32)
            .collect();
        return Some(format!(
            "{label}: f32 (dimension, facets, equality rows) {counts:?}, exact cdd {exact:?}; \
             cdd facets with no f32 row within {TOL_F32:e}: {missing:?}"
        ));
    }
    for (i, row) in h.rows()[..h.facets].iter().enumerate() {
        let (_, d) = nearest(&row.map(f64::from), &stance.facet_rows);
        if d > TOL_F32 {
            return Some(format!(
                "{label}: f32 row {i} {row:?} is {d:e} from every cdd facet"
            ));
        }
    }
    None
}

#[test]
fn f32_cones_have_the_exact_facets() {
    let mut ws: Box<ConeWorkspace<f32, 4096>> = Box::default();
    let mut h: Box<HalfSpaces<f32, 1024>> = Box::default();
    let mut failures = Vec::new();
    for stance in fixture() {
        let contacts = contacts::<f32>(&stance);
        wrench_cone(&contacts, &mut ws, &mut h)
            .unwrap_or_else(|e| panic!("{}: f32 wrench_cone: {e}", stance.name));
        failures.extend(f32_disagreement(
            &format!("{} (wrench_cone)", stance.name),
            &h,
            &stance,
        ));
        let g = generators(&contact_points(&contacts).unwrap());
        cone_facets(g.as_slice(), &mut ws, &mut h)
            .unwrap_or_else(|e| panic!("{}: f32 cone_facets: {e}", stance.name));
        failures.extend(f32_disagreement(
            &format!("{} (cone_facets)", stance.name),
            &h,
            &stance,
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
#[ignore = "builds pycddlib (C compiler, libgmp-dev) into target/ the first time"]
fn committed_fixture_is_fresh() {
    let dir = fixture_dir();
    let python = croc_codegen::python::venv_for(&dir.join("requirements.txt"), "cone-fixture-venv")
        .unwrap_or_else(|e| {
            panic!(
                "cannot provision pycddlib: {e}\n(pycddlib 2.1.x builds from source: it needs a C \
                 compiler and the GMP headers, e.g. `apt-get install build-essential libgmp-dev`)"
            )
        });
    let out = std::process::Command::new(python)
        .arg(dir.join("exact_cones.py"))
        .arg("--check")
        .stdin(std::process::Stdio::null())
        .output()
        .expect("exact_cones.py could not be started");
    assert!(
        out.status.success(),
        "tests/fixtures/cones/cones.json is stale; rerun tests/fixtures/cones/exact_cones.py \
         with the pinned pycddlib\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The exact double description of the tests (`croc_tests::exact`, which
/// measures the cones near degeneracy) finds each of cdd's facets (1e-9)
/// on every full-dimensional fixture stance. It runs on the kernel's f64
/// generators, exactly, where cdd ran on rational ones built from
/// docs/MATH.md: their rounding leaves points of one foot a rounding off
/// coplanar, and the exact cone of the f64 generators has slivers besides
/// (223 facets for the inclined pair, where cdd has 129; every one of
/// cdd's is among them).
#[test]
fn the_exact_double_description_agrees_with_cdd() {
    let mut checked = 0;
    for stance in fixture().iter().filter(|s| s.dimension == 6) {
        let contacts = contacts::<f64>(stance);
        let g = generators(&contact_points(&contacts).unwrap());
        let exact: Vec<_> = g.as_slice().iter().map(croc_tests::exact::exact).collect();
        let facets = croc_tests::exact::polar_rays(&exact).expect("full-dimensional");
        let units: Vec<[f64; 6]> = facets.iter().map(croc_tests::exact::unit).collect();
        assert!(facets.len() >= stance.facets, "{}", stance.name);
        for f in &stance.facet_rows {
            let (_, d) = nearest(f, &units);
            assert!(
                d <= TOL,
                "{}: cdd facet {d:e} from the exact ones",
                stance.name
            );
        }
        checked += 1;
    }
    assert!(checked >= 5, "{checked} stances");
}
