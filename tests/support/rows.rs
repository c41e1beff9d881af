//! The rows `E y <= e` of a problem rebuilt here, independently of the
//! kernel's assembly: from the numeric curve (evaluated at `y = 0` and at
//! the unit vectors, exact since everything is affine in `y`), the phase's
//! cone and constraints, with de Casteljau subdivision, derivatives and
//! Bernstein interpolation written again from their definitions. Used to
//! re-check certificates and to give clarabel rows the kernel never saw.

use croc_kernel::problem::{
    Formulation, Infeasibility, Problem, ProblemKind, RowKind, RowOrigin, Support,
    CERTIFICATE_REACH,
};
use croc_kernel::BoundaryConditions;
use nalgebra::{DMatrix, DVector};

use crate::{bernstein, bezier, derivative, wrench};

/// One rebuilt row `e . y <= rhs` (not normalised) and its origin.
#[derive(Debug, Clone, Copy)]
pub struct Rebuilt {
    /// Where it comes from.
    pub origin: RowOrigin,
    /// Coefficients.
    pub e: [f64; 3],
    /// Right-hand side.
    pub rhs: f64,
}

/// The boundary conditions the kernel uses (capturability ends at rest).
pub fn boundary(p: &Problem<'_, f64>, durations: &[f64]) -> BoundaryConditions<f64> {
    let rest = p.kind != ProblemKind::Transition;
    BoundaryConditions {
        c0: p.start.c,
        dc0: p.start.dc,
        ddc0: p.start.ddc,
        c1: p.goal.c,
        dc1: if rest { [0.0; 3] } else { p.goal.dc },
        ddc1: if rest { [0.0; 3] } else { p.goal.ddc },
        dddc0: p.start.dddc,
        dddc1: if rest { [0.0; 3] } else { p.goal.dddc },
        l0: p.start.l,
        l1: if rest { [0.0; 3] } else { p.goal.l },
        duration: durations.iter().sum(),
    }
}

/// Control points of the part `[a, b]` (fractions of `[0, 1]`) of a
/// Bezier curve, by two de Casteljau subdivisions.
fn sub_curve(points: &[[f64; 3]], a: f64, b: f64) -> Vec<[f64; 3]> {
    let split = |points: &[[f64; 3]], s: f64| -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
        let mut left = Vec::new();
        let mut right = Vec::new();
        let mut work = points.to_vec();
        while !work.is_empty() {
            left.push(work[0]);
            right.push(*work.last().unwrap());
            work = work
                .windows(2)
                .map(|w| std::array::from_fn(|k| (1.0 - s) * w[0][k] + s * w[1][k]))
                .collect();
        }
        right.reverse();
        (left, right)
    };
    let (left, _) = split(points, b);
    if b <= 0.0 {
        return left;
    }
    split(&left, a / b).1
}

/// Bezier control points of degree `degree` on `[0, 1]` of a vector
/// polynomial given by `f(u)`, by interpolation at `degree + 1` nodes.
fn bezier_fit<const D: usize>(degree: usize, f: impl Fn(f64) -> [f64; D]) -> Vec<[f64; D]> {
    let n = degree + 1;
    let nodes: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::PI * (i as f64 + 0.5) / n as f64).cos())
        .collect();
    let a = DMatrix::from_fn(n, n, |i, j| bernstein(j, degree, nodes[i]));
    let lu = a.lu();
    let values: Vec<[f64; D]> = nodes.iter().map(|u| f(*u)).collect();
    let mut out = vec![[0.0; D]; n];
    for k in 0..D {
        let b = DVector::from_fn(n, |i, _| values[i][k]);
        let x = lu.solve(&b).expect("Bernstein collocation is regular");
        for (o, v) in out.iter_mut().zip(x.iter()) {
            o[k] = *v;
        }
    }
    out
}

/// The times (fractions of the whole curve) of a phase's samples.
fn sample_fractions(p: &Problem<'_, f64>, durations: &[f64], phase: usize) -> Vec<f64> {
    let total: f64 = durations.iter().sum();
    let start: f64 = durations[..phase].iter().sum();
    let times = croc_cli::verify::formulation_times(p.formulation, durations[phase])
        .expect("a discretized formulation");
    times.iter().map(|t| (start + t) / total).collect()
}

/// The curve at one `y`, at the points each phase's rows are about: the
/// control points of each phase's piece of `c`, `dc`, `ddc` and `w`
/// (continuous), or the samples (discretized).
struct PhaseData {
    c: Vec<[f64; 3]>,
    dc: Vec<[f64; 3]>,
    ddc: Vec<[f64; 3]>,
    w: Vec<[f64; 6]>,
}

/// Sample times (fractions of the whole curve) per phase that override
/// the problem's formulation: the rows of an adaptive solve's samples.
type Samples<'s> = Option<&'s [Vec<f64>]>;

fn curve_data(
    p: &Problem<'_, f64>,
    durations: &[f64],
    y: [f64; 3],
    samples: Samples<'_>,
) -> Vec<PhaseData> {
    let bc = boundary(p, durations);
    let total = bc.duration;
    let points: Vec<[f64; 3]> = p
        .variant
        .control_points(&bc)
        .iter()
        .map(|a| a.at(&y))
        .collect();
    let dp = derivative(&points, total);
    let ddp = derivative(&dp, total);
    let mut out = Vec::new();
    for phase in 0..durations.len() {
        let from: f64 = durations[..phase].iter().sum::<f64>() / total;
        let to = if phase + 1 == durations.len() {
            1.0
        } else {
            durations[..=phase].iter().sum::<f64>() / total
        };
        let span = (to - from) * total;
        out.push(match p.formulation {
            Formulation::Continuous | Formulation::Subdivided(_) | Formulation::Elevated(_)
                if samples.is_none() =>
            {
                // The control points of each sub-piece, one after another
                // (the kernel numbers them so); an elevated wrench is the
                // same polynomial fitted at a higher degree.
                let (pieces, elevation) = match p.formulation {
                    Formulation::Subdivided(k) => (k, 0),
                    Formulation::Elevated(r) => (1, r),
                    _ => (1, 0),
                };
                let mut data = PhaseData {
                    c: vec![],
                    dc: vec![],
                    ddc: vec![],
                    w: vec![],
                };
                for q in 0..pieces {
                    let a = from + (to - from) * q as f64 / pieces as f64;
                    let b = from + (to - from) * (q + 1) as f64 / pieces as f64;
                    let c = sub_curve(&points, a, b);
                    let dc = derivative(&c, span / pieces as f64);
                    let ddc = derivative(&dc, span / pieces as f64);
                    let w = bezier_fit(p.variant.info().wrench_degree + elevation, |u| {
                        let s = a + (b - a) * u;
                        wrench(bezier(&points, s), bezier(&ddp, s), p.gravity)
                    });
                    data.c.extend(c);
                    data.dc.extend(dc);
                    data.ddc.extend(ddc);
                    data.w.extend(w);
                }
                data
            }
            _ => {
                let s = match samples {
                    Some(s) => s[phase].clone(),
                    None => sample_fractions(p, durations, phase),
                };
                let c: Vec<[f64; 3]> = s.iter().map(|s| bezier(&points, *s)).collect();
                let ddc: Vec<[f64; 3]> = s.iter().map(|s| bezier(&ddp, *s)).collect();
                PhaseData {
                    dc: s.iter().map(|s| bezier(&dp, *s)).collect(),
                    w: c.iter()
                        .zip(&ddc)
                        .map(|(c, a)| wrench(*c, *a, p.gravity))
                        .collect(),
                    c,
                    ddc,
                }
            }
        });
    }
    out
}

/// The value `g(y)` whose sign the row `origin` constrains (`g(y) <= 0`),
/// from the curve data at that `y`.
fn row_value(p: &Problem<'_, f64>, data: &[PhaseData], origin: RowOrigin) -> Option<f64> {
    let phase = origin.phase as usize;
    let (j, r) = (origin.point as usize, origin.row as usize);
    let d = data.get(phase)?;
    let ph = p.phases.get(phase)?;
    let (axis, upper) = (r / 2, r % 2 == 0);
    let interval = |v: f64, lo: f64, hi: f64| if upper { v - hi } else { lo - v };
    Some(match origin.kind {
        RowKind::Dynamic => {
            let Support::Contact(cone) = ph.support else {
                return None;
            };
            let w = d.w.get(j)?;
            let h = cone.h_rows.get(r)?;
            let full: [f64; 6] =
                std::array::from_fn(|i| p.mass * (w[i] - if i < 3 { p.gravity[i] } else { 0.0 }));
            h.iter().zip(full).map(|(a, b)| a * b).sum::<f64>() - cone.h_rhs.get(r)?
        }
        RowKind::Kinematic => {
            let k = ph.kinematics?;
            let (a, c) = (k.rows.get(r)?, d.c.get(j)?);
            a[0] * c[0] + a[1] * c[1] + a[2] * c[2] - k.rhs.get(r)?
        }
        RowKind::Region => {
            let region = p.region?;
            interval(*d.c.get(j)?.get(axis)?, region.min[axis], region.max[axis])
        }
        RowKind::Velocity => {
            let v = p.max_velocity?;
            interval(*d.dc.get(j)?.get(axis)?, -v, v)
        }
        RowKind::Acceleration => {
            let a = p.max_acceleration?;
            interval(*d.ddc.get(j)?.get(axis)?, -a, a)
        }
        RowKind::Flight => {
            let g = *p.gravity.get(axis)?;
            interval(*d.ddc.get(j)?.get(axis)?, g, g)
        }
        // Rows on `z`: these rebuilt rows have the three columns of `y`.
        RowKind::AngularMomentum | RowKind::AngularRate => return None,
    })
}

/// The curve data at `y = 0` and at the three unit vectors.
fn affine_data(
    p: &Problem<'_, f64>,
    durations: &[f64],
    samples: Samples<'_>,
) -> [Vec<PhaseData>; 4] {
    let unit = |k: usize| {
        let mut e = [0.0; 3];
        e[k] = 1.0;
        e
    };
    [
        curve_data(p, durations, [0.0; 3], samples),
        curve_data(p, durations, unit(0), samples),
        curve_data(p, durations, unit(1), samples),
        curve_data(p, durations, unit(2), samples),
    ]
}

fn row_from(
    p: &Problem<'_, f64>,
    data: &[Vec<PhaseData>; 4],
    origin: RowOrigin,
) -> Option<Rebuilt> {
    let g0 = row_value(p, &data[0], origin)?;
    let mut e = [0.0; 3];
    for (k, ek) in e.iter_mut().enumerate() {
        *ek = row_value(p, &data[k + 1], origin)? - g0;
    }
    Some(Rebuilt {
        origin,
        e,
        rhs: -g0,
    })
}

/// Rebuilds the row with this origin (`None` if the origin names no row).
pub fn rebuild(p: &Problem<'_, f64>, durations: &[f64], origin: RowOrigin) -> Option<Rebuilt> {
    row_from(p, &affine_data(p, durations, None), origin)
}

/// Re-checks a certificate on rows rebuilt here: each term's row,
/// normalised as the kernel normalises (dynamic rows less the margin),
/// combined with the certificate's weights, must cancel in `y` and give a
/// negative right-hand side. Returns `(sum u_j E_j, sum u_j e_j)` of the
/// rebuilt combination; panics if a term names no row.
pub fn recheck_certificate(
    p: &Problem<'_, f64>,
    durations: &[f64],
    cert: &Infeasibility<f64>,
) -> ([f64; 3], f64) {
    recheck_certificate_at(p, durations, cert, None)
}

/// [`recheck_certificate`] on rows at the given sample times of each phase
/// (fractions of the whole curve) whatever the formulation says.
pub fn recheck_certificate_at(
    p: &Problem<'_, f64>,
    durations: &[f64],
    cert: &Infeasibility<f64>,
    samples: Samples<'_>,
) -> ([f64; 3], f64) {
    let data = affine_data(p, durations, samples);
    let mut combo = [0.0; 3];
    let mut gap = 0.0;
    for k in 0..cert.len {
        let origin = cert.origins[k];
        let u = cert.weights[k];
        assert!(u >= 0.0, "negative weight {u}");
        let row = row_from(p, &data, origin)
            .unwrap_or_else(|| panic!("the certificate names no row: {origin:?}"));
        let norm = (row.e[0].powi(2) + row.e[1].powi(2) + row.e[2].powi(2)).sqrt();
        let (e, rhs) = if cert.len == 1 && cert.residual == 0.0 {
            // A row independent of y, violated: stored as `0 y <= -v`, `v`
            // its violation relative to its magnitudes (at most 1).
            assert!(
                row.rhs < 0.0,
                "{origin:?}: a one-row certificate on a satisfiable row ({row:?})"
            );
            assert!(
                (-1.0..0.0).contains(&cert.gap),
                "{origin:?}: a relative violation out of (0, 1]: {}",
                -cert.gap
            );
            ([0.0; 3], cert.gap)
        } else {
            let shift = if origin.kind == RowKind::Dynamic {
                p.margin
            } else {
                0.0
            };
            (row.e.map(|v| v / norm), row.rhs / norm - shift)
        };
        for (c, v) in combo.iter_mut().zip(e) {
            *c += u * v;
        }
        gap += u * rhs;
    }
    (combo, gap)
}

/// Whether an infeasible answer's certificate holds on rebuilt rows (why
/// not, otherwise).
pub fn certificate_holds(
    p: &Problem<'_, f64>,
    durations: &[f64],
    s: &croc_kernel::problem::Solution<f64>,
) -> Result<(), String> {
    certificate_holds_at(p, durations, s, None)
}

/// [`certificate_holds`] on rows at the given sample times of each phase.
pub fn certificate_holds_at(
    p: &Problem<'_, f64>,
    durations: &[f64],
    s: &croc_kernel::problem::Solution<f64>,
    samples: Samples<'_>,
) -> Result<(), String> {
    let cert = s
        .certificate
        .ok_or("an infeasible answer without a certificate")?;
    if cert.reach.is_nan() || cert.reach < CERTIFICATE_REACH {
        return Err(format!(
            "the certificate does not reach far enough: {cert:?}"
        ));
    }
    let (combo, gap) = recheck_certificate_at(p, durations, &cert, samples);
    let residual = combo.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    // What the rebuilt rows prove, around the kernel's centre: a box of
    // free points none of which satisfies them (the rows have three
    // columns here: no angular momentum).
    let centre = [cert.centre[0], cert.centre[1], cert.centre[2]];
    let reach = crate::excluded_box(&combo, gap, &centre, &[1.0; 3], s.tolerance);
    if reach >= 0.99 * CERTIFICATE_REACH && (gap - cert.gap).abs() <= 1e-6 * (1.0 + gap.abs()) {
        Ok(())
    } else {
        Err(format!(
            "the certificate does not hold on rebuilt rows: residual {residual:e}, gap {gap:e}, \
             reach {reach:e} m (kernel: {:e}, {:e}, {:e}) for {cert:?}",
            cert.residual, cert.gap, cert.reach
        ))
    }
}

/// [`certificate_holds`], panicking when it does not.
pub fn assert_certificate(
    p: &Problem<'_, f64>,
    durations: &[f64],
    s: &croc_kernel::problem::Solution<f64>,
) {
    certificate_holds(p, durations, s).unwrap_or_else(|e| panic!("{e}"));
}

/// Every row of the problem, rebuilt (origins enumerated from the problem's
/// own description), for a solver that never sees the kernel's rows.
pub fn rebuild_all(p: &Problem<'_, f64>, durations: &[f64]) -> Vec<Rebuilt> {
    let info = p.variant.info();
    let data = affine_data(p, durations, None);
    let mut out = Vec::new();
    for (i, ph) in p.phases.iter().enumerate() {
        let (w_points, c_points, dc_points, ddc_points) = match p.formulation {
            Formulation::Continuous | Formulation::Subdivided(_) | Formulation::Elevated(_) => {
                let (k, r) = match p.formulation {
                    Formulation::Subdivided(k) => (k, 0),
                    Formulation::Elevated(r) => (1, r),
                    _ => (1, 0),
                };
                (
                    k * (info.wrench_degree + 1 + r),
                    k * (info.degree + 1),
                    k * info.degree,
                    k * info.degree.saturating_sub(1).max(1),
                )
            }
            _ => {
                let n = sample_fractions(p, durations, i).len();
                (n, n, n, n)
            }
        };
        let mut push = |kind: RowKind, points: usize, rows: usize| {
            for j in 0..points {
                for r in 0..rows {
                    let origin = RowOrigin {
                        phase: i as u8,
                        kind,
                        point: j as u16,
                        row: r as u16,
                    };
                    out.extend(row_from(p, &data, origin));
                }
            }
        };
        match ph.support {
            Support::Contact(cone) => push(RowKind::Dynamic, w_points, cone.h_rows.len()),
            Support::Flight => push(RowKind::Flight, ddc_points, 6),
        }
        if let Some(k) = ph.kinematics {
            push(RowKind::Kinematic, c_points, k.rows.len());
        }
        if p.region.is_some() {
            push(RowKind::Region, c_points, 6);
        }
        if p.max_velocity.is_some() {
            push(RowKind::Velocity, dc_points, 6);
        }
        if p.max_acceleration.is_some() {
            push(RowKind::Acceleration, ddc_points, 6);
        }
    }
    out
}

/// `max t` subject to the rows rebuilt here, normalised as the kernel
/// normalises them, dynamic rows with `+ t` (the robust margin LP), by
/// clarabel. A box of 1 km around the start keeps clarabel's iterates
/// finite when the optimal face is unbounded (its point would drift to
/// 1e11 m and lose the digits the comparison needs); it does not change
/// the maximum when a maximiser lies within it. `Ok(None)` when clarabel
/// finds the LP unbounded, `Err` when it is inconclusive.
pub fn clarabel_margin(
    p: &Problem<'_, f64>,
    durations: &[f64],
) -> Result<Option<f64>, clarabel::solver::SolverStatus> {
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for r in rebuild_all(p, durations) {
        let norm = (r.e[0].powi(2) + r.e[1].powi(2) + r.e[2].powi(2)).sqrt();
        if norm < 1e-9 {
            continue;
        }
        let t = f64::from(u8::from(r.origin.kind == RowKind::Dynamic));
        rows.push(vec![r.e[0] / norm, r.e[1] / norm, r.e[2] / norm, t]);
        rhs.push(r.rhs / norm);
    }
    for k in 0..3 {
        for sign in [1.0, -1.0] {
            let mut row = vec![0.0; 4];
            row[k] = sign;
            rows.push(row);
            rhs.push(1e3 + sign * p.start.c[k]);
        }
    }
    let zero = vec![vec![0.0; 4]; 4];
    let (status, x) = crate::clarabel_qp(&zero, &[0.0, 0.0, 0.0, -1.0], &rows, &rhs);
    match status {
        clarabel::solver::SolverStatus::Solved => Ok(Some(x[3])),
        clarabel::solver::SolverStatus::DualInfeasible => Ok(None),
        other => Err(other),
    }
}
