//! The kernel's cones near degeneracy against exact arithmetic (issue 35
//! item 3): on stances built to be nearly degenerate (contacts nearly
//! coplanar, normals nearly parallel, tiny contacts, and the tilted feet of
//! the cross-check's walking steps), the rows `H w <= 0` computed in f64
//! are within the documented bound of `cone(G)` both ways, measured on the
//! exact values of the rows and generators by an exact double description
//! written apart from the kernel (`croc_tests::exact`):
//!
//! - no row cuts a unit generator by more than `SOUND` (soundness);
//! - no unit wrench the rows admit is outside an exact facet of `cone(G)`
//!   by more than `COMPLETE` (completeness; the facets exact, the distance
//!   from each to the rows' cone by non-negative least squares), on the
//!   random classes and, by `scales`, at every scale of near-degeneracy.
//!
//! In f32, whose single tolerance drops facets near degeneracy, what is
//! held is the remedy the docs give: the f64 cone of the f32 data, its
//! rows rounded to f32, within f32's tolerance (`scales_f32` and
//! `sweep_f32` print f32's own cones beside it).
//!
//! The bounds are docs/MATH.md section 3's. The sweep behind the numbers
//! quoted there (more stances, printed):
//!
//! `cargo test -p croc-tests --test cones -- exact::sweep --ignored --nocapture`

use croc_kernel::cone::{
    contact_points, generators, wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation,
};
use croc_tests::exact::{certified, gap, Gap};
use croc_tests::rng;
use croc_tests::stance::converted;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Soundness's bound, relative to unit generators (docs/MATH.md section
/// 3): twice `Real::DEGENERACY`, the tolerance within which a generator
/// counts as on a ray's plane (the final check of every cone guarantees
/// four times it: a cone whose rows cut a generator by more is an error).
const SOUND: f64 = 2.0 * <f64 as croc_kernel::Real>::DEGENERACY;

/// Completeness's bound, relative to unit wrenches (docs/MATH.md section
/// 3): a near-degeneracy below the tolerance is resolved as exact
/// degeneracy, and the rows then admit wrenches outside by about the
/// size of what was resolved (measured at most 1.4e-6).
const COMPLETE: f64 = 1e-5;

/// The near-degenerate classes of stances.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    /// Two or three feet on one plane (tilted up to 20 degrees), each
    /// tilted off it by 1e-9 to 1e-3 rad and lifted off it by up to 1e-4 m.
    NearlyCoplanar,
    /// Two or three feet at different heights and places whose normals are
    /// within 1e-9 to 1e-3 rad of each other.
    NearlyParallel,
    /// A foot and one or two rectangles 0.3 to 10 mm across.
    Tiny,
    /// Two or three feet as the cross-check's walking steps have them
    /// (tilted up to 20 degrees, yawed, each with its own friction).
    Tilted,
}

const CLASSES: [Class; 4] = [
    Class::NearlyCoplanar,
    Class::NearlyParallel,
    Class::Tiny,
    Class::Tilted,
];

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalized(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / n)
}

/// `n` tilted by `angle` towards a random direction orthogonal to it.
fn tilted(rng: &mut ChaCha8Rng, n: [f64; 3], angle: f64) -> [f64; 3] {
    let a = normalized(cross(
        n,
        [
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        ],
    ));
    normalized(std::array::from_fn(|k| {
        angle.cos() * n[k] + angle.sin() * a[k]
    }))
}

/// A rotation whose third column is `n`, yawed by `yaw` about it.
fn rotation(n: [f64; 3], yaw: f64) -> [[f64; 3]; 3] {
    let a = normalized(cross([0.0, 1.0, 0.0], n));
    let b = cross(n, a);
    let x: [f64; 3] = std::array::from_fn(|k| yaw.cos() * a[k] + yaw.sin() * b[k]);
    let y = cross(n, x);
    [[x[0], y[0], n[0]], [x[1], y[1], n[1]], [x[2], y[2], n[2]]]
}

/// 10^u, u uniform in `range`.
fn log_uniform(rng: &mut ChaCha8Rng, range: std::ops::Range<f64>) -> f64 {
    10f64.powf(rng.gen_range(range))
}

fn rectangle(
    center: [f64; 3],
    n: [f64; 3],
    yaw: f64,
    size: (f64, f64),
    mu: f64,
) -> Contact<'static, f64> {
    Contact::Rectangle {
        center,
        orientation: Orientation::Rotation(rotation(n, yaw)),
        length: size.0,
        width: size.1,
        mu,
    }
}

/// A random stance of `class`.
fn stance(rng: &mut ChaCha8Rng, class: Class) -> Vec<Contact<'static, f64>> {
    stance_at(rng, class, None)
}

/// A random stance of `class`, its near-degeneracy at `scale` where given
/// (the normals' tilts and the feet's lifts off the common plane, in rad
/// and m, instead of log-uniform over 1e-9 to 1e-3).
fn stance_at(rng: &mut ChaCha8Rng, class: Class, scale: Option<f64>) -> Vec<Contact<'static, f64>> {
    let log_uniform = |rng: &mut ChaCha8Rng, range: std::ops::Range<f64>| match scale {
        Some(s) => s * rng.gen_range(0.5..1.0),
        None => log_uniform(rng, range),
    };
    let slope = rng.gen_range(0.0..0.35);
    let plane = tilted(rng, [0.0, 0.0, 1.0], slope);
    let feet = rng.gen_range(2..=3);
    let mu = rng.gen_range(0.3..1.0);
    let foot_size = |rng: &mut ChaCha8Rng| (rng.gen_range(0.15..0.25), rng.gen_range(0.08..0.15));
    // Places on the plane through the origin, 0.2 m apart or so.
    let (t1, t2) = {
        let a = normalized(cross([0.0, 1.0, 0.0], plane));
        (a, cross(plane, a))
    };
    let on_plane = |u: f64, v: f64| -> [f64; 3] { std::array::from_fn(|k| u * t1[k] + v * t2[k]) };
    let places = [(0.0, 0.1), (0.15, -0.1), (-0.2, -0.12)];
    (0..feet)
        .map(|i| {
            let (u, v) = places[i];
            let (u, v) = (
                u + rng.gen_range(-0.05..0.05),
                v + rng.gen_range(-0.03..0.03),
            );
            let yaw = rng.gen_range(-0.4..0.4);
            match class {
                Class::NearlyCoplanar => {
                    let lift = if rng.gen_bool(0.3) {
                        0.0
                    } else {
                        log_uniform(rng, -9.0..-4.0) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 }
                    };
                    let p = on_plane(u, v);
                    let center = std::array::from_fn(|k| p[k] + lift * plane[k]);
                    let n = if rng.gen_bool(0.3) {
                        plane
                    } else {
                        {
                            let angle = log_uniform(rng, -9.0..-3.0);
                            tilted(rng, plane, angle)
                        }
                    };
                    rectangle(center, n, yaw, foot_size(rng), mu)
                }
                Class::NearlyParallel => {
                    let height = rng.gen_range(-0.1..0.1);
                    let p = on_plane(u, v);
                    let center = std::array::from_fn(|k| p[k] + height * plane[k]);
                    let n = {
                        let angle = log_uniform(rng, -9.0..-3.0);
                        tilted(rng, plane, angle)
                    };
                    rectangle(center, n, yaw, foot_size(rng), mu)
                }
                Class::Tiny => {
                    let size = if i == 0 {
                        foot_size(rng)
                    } else {
                        (log_uniform(rng, -3.5..-2.0), log_uniform(rng, -3.5..-2.0))
                    };
                    let angle = rng.gen_range(0.0..0.3);
                    let n = tilted(rng, plane, angle);
                    rectangle(on_plane(u, v), n, yaw, size, rng.gen_range(0.3..1.0))
                }
                Class::Tilted => {
                    let p = on_plane(u, v);
                    let center = std::array::from_fn(|k| p[k] + rng.gen_range(-0.05..0.05));
                    let angle = rng.gen_range(0.0..0.35);
                    let n = tilted(rng, [0.0, 0.0, 1.0], angle);
                    rectangle(center, n, yaw, foot_size(rng), rng.gen_range(0.3..1.0))
                }
            }
        })
        .collect()
}

/// The kernel's cone of `contacts` (in f64 or f32) and its gap from the
/// exact cone of its generators, both taken at their exact values (`None`:
/// not full-dimensional, or the kernel refused the stance).
fn measure<F: croc_kernel::Real>(
    contacts: &[Contact<'_, F>],
    ws: &mut ConeWorkspace<F, 8192>,
    h: &mut HalfSpaces<F, 1024>,
) -> Option<(Gap, usize)> {
    if let Err(e) = wrench_cone(contacts, ws, h) {
        eprintln!("refused: {e}");
        return None;
    }
    if h.dimension != 6 {
        return None;
    }
    let wide = |v: &[F; 6]| v.map(F::to_f64);
    let g: Vec<[f64; 6]> = generators(&contact_points(contacts).ok()?)
        .as_slice()
        .iter()
        .map(wide)
        .collect();
    let rows: Vec<[f64; 6]> = h.rows().iter().map(wide).collect();
    gap(&rows, &g).map(|gap| (gap, rows.len()))
}

/// The worst gaps over `count` stances of each class, from `seed`.
fn worst(seed: u64, count: usize, print: bool) -> Vec<(Class, Gap, usize)> {
    let mut rng = rng(seed);
    let mut ws: Box<ConeWorkspace<f64, 8192>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let mut out = Vec::new();
    for class in CLASSES {
        let mut worst = Gap {
            soundness: f64::NEG_INFINITY,
            completeness: f64::NEG_INFINITY,
            ..Gap::default()
        };
        let mut measured = 0;
        for case in 0..count {
            let contacts = stance(&mut rng, class);
            let Some((gap, rows)) = measure(&contacts, &mut ws, &mut h) else {
                continue;
            };
            measured += 1;
            if print && (gap.soundness > 1e-9 || gap.completeness > 1e-9) {
                eprintln!(
                    "{class:?} case {case}: rows {rows}, exact facets {}, soundness {:.2e}, \
                     completeness {:.2e}",
                    gap.facets, gap.soundness, gap.completeness
                );
            }
            worst.soundness = worst.soundness.max(gap.soundness);
            worst.completeness = worst.completeness.max(gap.completeness);
            worst.facets = worst.facets.max(gap.facets);
        }
        if print {
            eprintln!(
                "{class:?}: {measured} of {count} stances measured; worst soundness {:.2e}, \
                 completeness {:.2e}; most exact facets {}",
                worst.soundness, worst.completeness, worst.facets
            );
        }
        out.push((class, worst, measured));
    }
    out
}

/// The reported stances: case 1649 of seed 35 (the rows-on-demand test's
/// stream, two tilted feet) and case 74 of seed 3501 (the boundary
/// bisections'), each phase measured.
fn reported(print: bool) -> Vec<(String, Gap)> {
    use croc_tests::crosscheck::random_case;
    use croc_tests::TestSupport;
    let mut ws: Box<ConeWorkspace<f64, 8192>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let mut out = Vec::new();
    // (seed, index of the call to `random_case`, the case's number in its
    // test's messages: the bisections count from one).
    for (seed, index, label) in [(35, 1649, 1649), (3501, 73, 74)] {
        let mut stream = rng(seed);
        let case = (0..=index)
            .map(|i| random_case(&mut stream, i))
            .last()
            .unwrap();
        for (k, phase) in case.phases.iter().enumerate() {
            let TestSupport::Contacts { contacts, .. } = &phase.support else {
                continue;
            };
            let contacts: Vec<_> = contacts.iter().map(croc_cli::run::kernel_contact).collect();
            let Some((gap, rows)) = measure(&contacts, &mut ws, &mut h) else {
                continue;
            };
            let what = format!("seed {seed} case {label} phase {k}");
            if print {
                eprintln!(
                    "{what}: {} contacts, rows {rows}, exact facets {}, soundness {:.2e}, \
                     completeness {:.2e}",
                    contacts.len(),
                    gap.facets,
                    gap.soundness,
                    gap.completeness
                );
            }
            out.push((what, gap));
        }
    }
    out
}

/// No row cuts a unit generator by more than `SOUND`, and no wrench the
/// rows admit is outside the contacts' cone by more than `COMPLETE`, on
/// every class and the reported stances (one computation for both). The
/// second holds since f64 cones are described at two tolerances where a
/// product falls between them (2026-12-25): before, admitted wrenches
/// reached 1e-2 outside on the reported stance (case 1649 of seed 35) and
/// 2.7e-1 on nearly parallel normals.
#[test]
fn near_degenerate_cones_are_within_both_bounds() {
    let mut failures = Vec::new();
    for (class, worst, measured) in worst(35, 6, true) {
        assert!(measured >= 4, "{class:?}: only {measured} stances measured");
        if worst.soundness > SOUND || worst.completeness > COMPLETE {
            failures.push(format!("{class:?}: {worst:?}"));
        }
    }
    for (what, gap) in reported(true) {
        if gap.soundness > SOUND || gap.completeness > COMPLETE {
            failures.push(format!("{what}: {gap:?}"));
        }
    }
    assert!(
        failures.is_empty(),
        "beyond {SOUND:e} (soundness) or {COMPLETE:e} (completeness): {failures:?}"
    );
}

/// The nearly coplanar and nearly parallel classes at one scale each (the
/// normals tilted by half to all of `scale` rad off the plane, the feet
/// lifted off it by as many metres), printed, each within `COMPLETE`.
///
/// `cargo test -p croc-tests --test cones --release -- exact::scales --ignored --nocapture`
#[test]
#[ignore = "a minute: the per-scale breakdown"]
fn scales() {
    let mut ws: Box<ConeWorkspace<f64, 8192>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let mut failures = Vec::new();
    for class in [Class::NearlyCoplanar, Class::NearlyParallel] {
        for scale in [0.0, 1e-11, 1e-9, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2] {
            let mut rng = rng(3536);
            let mut worst = Worst::new();
            for case in 0..12 {
                let contacts = stance_at(&mut rng, class, Some(scale));
                let Some((gap, rows)) = measure(&contacts, &mut ws, &mut h) else {
                    continue;
                };
                if gap.completeness > COMPLETE {
                    let rows_now: Vec<[f64; 6]> = h.rows().to_vec();
                    let (lower, violation) = certified(&rows_now, gap.worst_facet);
                    eprintln!(
                        "{class:?} at {scale:.0e} case {case}: {} feet, rows {rows}, exact facets {}, \
                         completeness {:.2e} (certified at least {lower:.2e}, violation {violation:.1e})",
                        contacts.len(),
                        gap.facets,
                        gap.completeness
                    );
                }
                worst.add(Some(gap));
            }
            let Worst {
                sound,
                complete,
                measured,
            } = worst;
            eprintln!(
                "{class:?} at {scale:.0e}: {measured} of 12 measured; worst soundness \
                 {sound:.2e}, completeness {complete:.2e}"
            );
            if measured < 10 || complete > COMPLETE {
                failures.push(format!(
                    "{class:?} at {scale:.0e}: {measured} measured, {complete:.2e}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "beyond {COMPLETE:e}: {failures:?}");
}

#[test]
#[ignore = "half a minute: the sweep behind docs/MATH.md's numbers"]
fn sweep() {
    worst(3535, 25, true);
    reported(true);
}

/// `contacts` rounded to f32.
fn narrowed_contacts(contacts: &[Contact<'static, f64>]) -> Vec<Contact<'static, f32>> {
    contacts
        .iter()
        .map(|c| converted(c, |x| x as f32))
        .collect()
}

/// The f64 cone of the f32 `contacts` (widened exactly), its rows rounded
/// to f32, and its gap from the exact cone of the contacts' generators:
/// what a host or a double-precision FPU gives an f32 problem that takes
/// its rows from `wrench_cone::<f64>` (docs/MATH.md section 3).
fn measure_narrowed(
    contacts: &[Contact<'_, f32>],
    ws: &mut ConeWorkspace<f64, 8192>,
    h: &mut HalfSpaces<f64, 1024>,
) -> Option<Gap> {
    let widened: Vec<Contact<'static, f64>> =
        contacts.iter().map(|c| converted(c, f64::from)).collect();
    wrench_cone(&widened, ws, h).ok()?;
    if h.dimension != 6 {
        return None;
    }
    let g = generators(&contact_points(&widened).ok()?);
    let rows: Vec<[f64; 6]> = h
        .rows()
        .iter()
        .map(|r| r.map(|x| f64::from(x as f32)))
        .collect();
    gap(&rows, g.as_slice())
}

/// The worst soundness and completeness over some stances, and how many
/// were measured.
struct Worst {
    sound: f64,
    complete: f64,
    measured: usize,
}

impl Worst {
    fn new() -> Self {
        Self {
            sound: f64::NEG_INFINITY,
            complete: f64::NEG_INFINITY,
            measured: 0,
        }
    }

    fn add(&mut self, gap: Option<Gap>) {
        if let Some(gap) = gap {
            self.measured += 1;
            self.sound = self.sound.max(gap.soundness);
            self.complete = self.complete.max(gap.completeness);
        }
    }
}

/// The f32 cones of `count` stances drawn by `draw` (rounded to f32),
/// and the f64 cones of the same f32 data narrowed to f32 rows, printed
/// under `label`.
fn f32_against_narrowed(
    label: &str,
    count: usize,
    mut draw: impl FnMut() -> Vec<Contact<'static, f64>>,
) -> (Worst, Worst) {
    let mut ws: Box<ConeWorkspace<f32, 8192>> = Box::default();
    let mut h: Box<HalfSpaces<f32, 1024>> = Box::default();
    let mut wide_ws: Box<ConeWorkspace<f64, 8192>> = Box::default();
    let mut wide_h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let (mut single, mut narrowed) = (Worst::new(), Worst::new());
    for _ in 0..count {
        let contacts = narrowed_contacts(&draw());
        single.add(measure(&contacts, &mut ws, &mut h).map(|(gap, _)| gap));
        narrowed.add(measure_narrowed(&contacts, &mut wide_ws, &mut wide_h));
    }
    eprintln!(
        "{label}: f32 cones {} of {count} measured, worst soundness {:.2e}, completeness \
         {:.2e}; f64 cones narrowed {} measured, {:.2e}, {:.2e}",
        single.measured,
        single.sound,
        single.complete,
        narrowed.measured,
        narrowed.sound,
        narrowed.complete
    );
    (single, narrowed)
}

/// The remedy docs/MATH.md section 3 gives f32 problems near degeneracy,
/// where f32's own cones admit wrenches up to 1.7e-1 outside: the f64
/// cone of the same f32 data, its rows rounded to f32, is within `SOUND`
/// and f32's own tolerance, on nearly coplanar and nearly parallel feet at
/// the scales where f32 cones are worst (1e-4 and 1e-3).
#[test]
fn f64_cones_of_f32_data_narrowed_are_within_f32s_tolerance() {
    let bound = f64::from(<f32 as croc_kernel::Real>::DEGENERACY);
    let mut ws: Box<ConeWorkspace<f64, 8192>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let mut failures = Vec::new();
    for class in [Class::NearlyCoplanar, Class::NearlyParallel] {
        for scale in [1e-4, 1e-3] {
            let mut rng = rng(3537);
            let mut worst = Worst::new();
            for _ in 0..4 {
                let contacts = narrowed_contacts(&stance_at(&mut rng, class, Some(scale)));
                worst.add(measure_narrowed(&contacts, &mut ws, &mut h));
            }
            eprintln!(
                "{class:?} at {scale:.0e}: {} measured, soundness {:.2e}, completeness {:.2e}",
                worst.measured, worst.sound, worst.complete
            );
            if worst.measured < 4 || worst.sound > SOUND || worst.complete > bound {
                failures.push(format!(
                    "{class:?} at {scale:.0e}: {} measured, {:.2e}, {:.2e}",
                    worst.measured, worst.sound, worst.complete
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "beyond {SOUND:e} (soundness) or {bound:e} (completeness): {failures:?}"
    );
}

/// The same stances computed in f32 (contacts rounded to f32, rows and
/// generators in f32, measured on their exact values), beside the f64
/// cones of the same f32 data with their rows rounded to f32, printed
/// (docs/MATH.md section 3's f32 figures).
#[test]
#[ignore = "half a minute: the f32 sweep"]
fn sweep_f32() {
    let mut rng = rng(3535);
    for class in CLASSES {
        f32_against_narrowed(&format!("{class:?}"), 25, || stance(&mut rng, class));
    }
}

/// [`scales`] in f32, beside the narrowed f64 cones, printed.
///
/// `cargo test -p croc-tests --test cones --release -- exact::scales_f32 --ignored --nocapture`
#[test]
#[ignore = "half a minute: the per-scale breakdown in f32"]
fn scales_f32() {
    for class in [Class::NearlyCoplanar, Class::NearlyParallel] {
        for scale in [0.0, 1e-9, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2] {
            let mut rng = rng(3536);
            f32_against_narrowed(&format!("{class:?} at {scale:.0e}"), 12, || {
                stance_at(&mut rng, class, Some(scale))
            });
        }
    }
}

/// How often the realistic class (`Tilted`: two or three feet each tilted
/// up to 20 degrees, as the cross-check's walking steps have them) is
/// beyond the bounds, over `CROC_STANCES` stances (1,000 by default),
/// printed, none beyond (with one tolerance, 2 of the first 300 were, at
/// 6.8e-2 and 5.6e-2: some product of a ray and a generator fell below it
/// by accident without being zero).
///
/// `CROC_STANCES=300 cargo test -p croc-tests --test cones --release -- exact::tilted_rate --ignored --nocapture`
#[test]
#[ignore = "minutes: realistic stances, many"]
fn tilted_rate() {
    let count = std::env::var("CROC_STANCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000usize);
    let mut rng = rng(3536);
    let mut ws: Box<ConeWorkspace<f64, 8192>> = Box::default();
    let mut h: Box<HalfSpaces<f64, 1024>> = Box::default();
    let (mut measured, mut beyond) = (0, 0);
    let (mut sound, mut complete) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for case in 0..count {
        let contacts = stance(&mut rng, Class::Tilted);
        let Some((gap, rows)) = measure(&contacts, &mut ws, &mut h) else {
            continue;
        };
        measured += 1;
        sound = sound.max(gap.soundness);
        complete = complete.max(gap.completeness);
        if gap.completeness > COMPLETE || gap.soundness > SOUND {
            eprintln!(
                "case {case}: {} feet, rows {rows}, exact facets {}, soundness {:.2e}, \
                 completeness {:.2e}",
                contacts.len(),
                gap.facets,
                gap.soundness,
                gap.completeness
            );
            beyond += 1;
        }
    }
    eprintln!(
        "Tilted: {beyond} of {measured} stances beyond the bounds; worst soundness \
         {sound:.2e}, completeness {complete:.2e}"
    );
    assert_eq!(beyond, 0, "stances beyond the bounds");
}
