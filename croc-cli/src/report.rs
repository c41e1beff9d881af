//! What `croc solve` prints: a human summary, or one JSON object whose
//! curves are in the shape ndcurves rebuilds (`t_min`, `t_max`,
//! `control_points`).

use croc_kernel::problem::workspace_bytes;
use croc_kernel::problem::{CurvePiece, Formulation, RowKind, Status};
use serde_json::{json, Value};

use crate::run::Outcome;
use crate::scenario::{Scenario, Search, SupportSpec};

/// How far below the lowest contact the CoM may go before the answer says
/// so: a metre, more than any leg of a robot standing on those contacts.
const BELOW_CONTACTS: f64 = 1.0;

/// What a feasible answer should not say silently: nothing in a scenario
/// without kinematics or a region keeps the CoM above the ground, and a
/// free end or a margin maximum can go anywhere the cones allow (the
/// cones bound the CoM's acceleration, not its height).
pub fn warnings(s: &Scenario, o: &Outcome) -> Vec<String> {
    let sol = &o.solution;
    if sol.status != Status::Feasible {
        return Vec::new();
    }
    let lowest_contact = s
        .phases
        .iter()
        .filter_map(|ph| match &ph.support {
            SupportSpec::Contacts(c) => Some(crate::run::kernel_contacts(c)),
            _ => None,
        })
        .filter_map(|c| croc_kernel::cone::contact_points(&c).ok())
        .flat_map(|points| {
            points
                .as_slice()
                .iter()
                .map(|(p, _, _)| p[2])
                .collect::<Vec<_>>()
        })
        .reduce(f64::min);
    let Some(ground) = lowest_contact else {
        return Vec::new();
    };
    // A Bezier curve stays within its control points' hull: when none of
    // them is that low, neither is the curve (the common case, without
    // sampling: the samples cost a zero-step solve's time).
    let hull_low = sol
        .curve
        .control_points()
        .iter()
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    if hull_low >= ground - BELOW_CONTACTS {
        return Vec::new();
    }
    // The curve's lowest point, sampled finely (and at both ends).
    const SAMPLES: usize = 256;
    let (t0, t1) = (sol.curve.t_min, sol.curve.t_max);
    let (t, z) = (0..=SAMPLES)
        .map(|k| t0 + (t1 - t0) * k as f64 / SAMPLES as f64)
        .map(|t| (t, sol.curve.position(t)[2]))
        .fold(
            (t0, f64::INFINITY),
            |low, at| if at.1 < low.1 { at } else { low },
        );
    if z < ground - BELOW_CONTACTS {
        vec![format!(
            "the CoM goes {:.2} m below the lowest contact (z = {z:.3} m at t = {t:.3} s): \
             nothing in the scenario bounds its height; add kinematics or problem.region",
            ground - z
        )]
    } else {
        Vec::new()
    }
}

fn row_kind(kind: RowKind) -> &'static str {
    match kind {
        RowKind::Dynamic => "dynamic",
        RowKind::Kinematic => "kinematic",
        RowKind::Velocity => "velocity",
        RowKind::Acceleration => "acceleration",
        RowKind::Flight => "flight",
        RowKind::Region => "region",
        RowKind::AngularMomentum => "angular_momentum",
        RowKind::AngularRate => "angular_rate",
    }
}

fn formulation_json(f: Formulation<f64>) -> Value {
    match f {
        Formulation::Continuous => json!("continuous"),
        Formulation::Subdivided(k) => json!({ "continuous": { "subdivisions": k } }),
        Formulation::Elevated(r) => json!({ "continuous": { "elevation": r } }),
        Formulation::Adaptive {
            max_rows,
            max_rounds,
        } => json!({
            "continuous": { "refine": "adaptive", "max_rows": max_rows, "max_rounds": max_rounds }
        }),
        Formulation::PointsPerPhase(k) => json!({ "discretized": { "points_per_phase": k } }),
        Formulation::TimeStep(dt) => json!({ "discretized": { "time_step": dt } }),
        // `Formulation` is `#[non_exhaustive]`: one the kernel gains before
        // the scenario schema spells it is written by its Rust name.
        f => json!(format!("{f:?}")),
    }
}

fn piece_json(p: &CurvePiece<f64>) -> Value {
    json!({ "t_min": p.t_min, "t_max": p.t_max, "control_points": p.control_points() })
}

/// A Bezier curve as the JSON writes it (degree, span, control points).
fn curve_json(curve: &CurvePiece<f64>) -> Value {
    json!({
        "degree": curve.len - 1,
        "t_min": curve.t_min,
        "t_max": curve.t_max,
        "control_points": curve.control_points(),
    })
}

/// The `--json` object.
pub fn json(s: &Scenario, o: &Outcome) -> Value {
    let sol = &o.solution;
    let feasible = sol.status == Status::Feasible;
    let certificate = sol.certificate.map(|c| {
        let terms: Vec<Value> = (0..c.len)
            .map(|k| {
                json!({
                    "row": c.rows[k],
                    "weight": c.weights[k],
                    "phase": c.origins[k].phase,
                    "kind": row_kind(c.origins[k].kind),
                    "point": c.origins[k].point,
                    "index": c.origins[k].row,
                })
            })
            .collect();
        // `reach` is null where it is infinite (rows inconsistent exactly).
        let reach = c.reach.is_finite().then_some(c.reach);
        json!({ "terms": terms, "residual": c.residual, "gap": c.gap, "reach": reach })
    });
    json!({
        "status": sol.status.name(),
        "problem": s.problem.kind.name(),
        "variant": s.problem.variant.name(),
        "formulation": formulation_json(s.problem.formulation),
        "durations": o.durations,
        "winner": o.winner,
        "free_point": if feasible { json!(sol.y) } else { Value::Null },
        "cost": if feasible { json!(sol.cost) } else { Value::Null },
        "margin": if feasible { json!(sol.margin.map(|m| display_margin(m, sol.tolerance))) } else { Value::Null },
        "curve": if feasible { curve_json(&sol.curve) } else { Value::Null },
        "phases": if feasible {
            sol.pieces().map(|p| piece_json(&p)).collect::<Vec<_>>()
        } else {
            Vec::new()
        },
        "unbounded_margin": if feasible { json!(sol.unbounded_margin) } else { Value::Null },
        // With angular momentum: L(t) about the CoM, a Bezier curve on
        // [0, T] (kg m^2/s), its middle point the second free point.
        "angular_momentum": match sol.angular {
            Some(points) if feasible => json!({
                "degree": 2,
                "t_min": sol.curve.t_min,
                "t_max": sol.curve.t_max,
                "control_points": points,
            }),
            _ => Value::Null,
        },
        "rows": sol.rows,
        "deferred_rows": sol.deferred_rows,
        "workspace_rows": o.workspace_rows,
        "iterations": sol.iterations,
        "max_violation": sol.max_violation,
        "warnings": warnings(s, o),
        "certificate": certificate,
        "refinement": sol.refinement.map(|r| json!({
            "rounds": r.rounds,
            "pieces": r.pieces,
            "sufficient_rows": r.sufficient_rows,
            "necessary_rows": r.necessary_rows,
            // Undecided: the answer feasible at the samples, not proved
            // between them.
            "candidate": if sol.status == Status::Undecided { json!(sol.y) } else { Value::Null },
            // Its curve (and L), for `croc verify` to check between the
            // samples: a candidate, not a proof.
            "candidate_curve": if sol.status == Status::Undecided {
                curve_json(&sol.curve)
            } else {
                Value::Null
            },
            "candidate_angular_momentum": match sol.angular {
                Some(points) if sol.status == Status::Undecided => json!(points),
                _ => Value::Null,
            },
        })),
    })
}

/// A margin within the solver's tolerance of zero is zero: the answer is
/// on the boundary (never printed as `-0.000000`).
pub fn display_margin(m: f64, tolerance: f64) -> f64 {
    if m.abs() <= tolerance {
        0.0
    } else {
        m
    }
}

fn vec3(v: &[f64; 3]) -> String {
    // Four decimals; what rounds to zero is printed as 0, never -0.
    let f = |x: f64| if x.abs() < 5e-5 { 0.0 } else { x };
    format!("[{:.4}, {:.4}, {:.4}]", f(v[0]), f(v[1]), f(v[2]))
}

/// The human summary.
pub fn summary(s: &Scenario, o: &Outcome) -> String {
    let sol = &o.solution;
    let info = s.problem.variant.info();
    let mut out = String::new();
    let formulation = match s.problem.formulation {
        Formulation::Continuous => "continuous".to_string(),
        Formulation::Subdivided(k) => format!("continuous, {k} sub-pieces per phase"),
        Formulation::Elevated(r) => format!("continuous, wrench elevated by {r} degree(s)"),
        Formulation::Adaptive {
            max_rows,
            max_rounds,
        } => {
            format!("continuous, refined adaptively (at most {max_rows} rows, {max_rounds} rounds)")
        }
        Formulation::PointsPerPhase(k) => format!("discretized, {k} points per phase"),
        Formulation::TimeStep(dt) => format!("discretized, time step {dt} s"),
        // `#[non_exhaustive]`: a formulation not yet described here.
        f => format!("{f:?}"),
    };
    out += &format!(
        "{} with {} phase(s), curve {} (degree {}), {formulation}\n",
        s.problem.kind.name(),
        s.phases.len(),
        info.name,
        info.degree
    );
    out += &format!("status      {}\n", sol.status);
    // The same index as the JSON's `winner`: into problem.durations.
    let n = s.durations.len();
    let which = match o.winner {
        Some(_) | None if n == 1 => "problem.durations[0]".to_string(),
        Some(i) if s.search == Search::Best => format!("problem.durations[{i}], the best of {n}"),
        Some(i) => format!("problem.durations[{i}], the first feasible of {n}"),
        // (An earlier one may have ended without a verdict: "none is
        // feasible" would claim more than the search knows.)
        None => format!(
            "none of {n} proved feasible; the last tried, problem.durations[{}]",
            n - 1
        ),
    };
    out += &format!("durations   {:?} s ({which})\n", o.durations);
    for w in warnings(s, o) {
        out += &format!("warning     {w}\n");
    }
    if sol.status == Status::Feasible {
        out += &format!("free point  {}\n", vec3(&sol.y));
        if let Some([l0, z, l1]) = sol.angular {
            out += &format!(
                "angular     L: {} -> {} -> {} kg m^2/s (middle point free)\n",
                vec3(&l0),
                vec3(&z),
                vec3(&l1)
            );
        }
        if let Some(c) = sol.cost {
            out += &format!("cost        {c:.6e} {}\n", s.problem.cost.unit());
        }
        if let Some(m) = sol.margin {
            let m = display_margin(m, sol.tolerance);
            let value = if m == 0.0 {
                "0".to_string()
            } else {
                format!("{m:.6}")
            };
            out += &format!(
                "margin      {value} m (how far the free point can move before a contact constraint breaks{})\n",
                if m == 0.0 { "; 0: on the boundary" } else { "" }
            );
        }
        if let Some(d) = sol.unbounded_margin {
            out += &format!(
                "            unbounded: every contact slack grows along {}; bound it with kinematics or problem.region\n",
                vec3(&d)
            );
        }
        let end = sol
            .curve
            .control_points()
            .last()
            .copied()
            .unwrap_or_default();
        out += &format!(
            "end point   {} at t = {:.3} s\n",
            vec3(&end),
            sol.curve.t_max
        );
    }
    if let Some(c) = sol.certificate {
        let terms: Vec<String> = (0..c.len)
            .map(|k| {
                let o = c.origins[k];
                format!(
                    "row {} ({} {} at point {} of phase {})",
                    c.rows[k],
                    row_kind(o.kind),
                    o.row,
                    o.point,
                    o.phase
                )
            })
            .collect();
        let reach = if c.reach.is_finite() {
            format!(
                "no free point within {:.1e} m of the unconstrained optimum",
                c.reach
            )
        } else {
            "no free point at all".to_string()
        };
        out += &format!(
            "certificate {} (combination gap {:.3e}, residual {:.1e}: {reach})\n",
            terms.join(" + "),
            c.gap,
            c.residual
        );
    }
    if let Some(r) = sol.refinement {
        let verdict = match sol.status {
            Status::Feasible => "proved feasible on control points",
            Status::Infeasible => "proved infeasible on samples",
            Status::Undecided => "feasible on samples, not proved on control points: budget spent",
            _ => "no verdict from the solver",
        };
        out += &format!(
            "refinement  {} round(s), {} piece(s): {verdict} ({} control-point rows, {} sample rows)\n",
            r.rounds, r.pieces, r.sufficient_rows, r.necessary_rows
        );
        if sol.status == Status::Undecided {
            out += &format!("candidate   {} (feasible at the samples)\n", vec3(&sol.y));
        }
    }
    // Rows on demand: the wrench rows checked at the answer, never formed.
    let deferred = match sol.deferred_rows {
        0 => String::new(),
        d => format!(" formed ({d} more checked on demand)"),
    };
    out += &format!(
        "rows        {}{deferred}, iterations {}, {:.1} us\n",
        sol.rows,
        sol.iterations,
        o.elapsed.as_secs_f64() * 1e6
    );
    // Six columns with angular momentum (an AngularWorkspace), else three.
    let (f64_bytes, f32_bytes, columns) = if s.problem.variant.info().angular_momentum() {
        let r = o.workspace_rows;
        (
            workspace_bytes::<f64, 6>(r),
            workspace_bytes::<f32, 6>(r),
            6,
        )
    } else {
        let r = o.workspace_rows;
        (
            workspace_bytes::<f64, 3>(r),
            workspace_bytes::<f32, 3>(r),
            3,
        )
    };
    out += &format!(
        "workspace   {} rows of {columns} columns: {f64_bytes} bytes in f64, {f32_bytes} in f32\n",
        o.workspace_rows,
    );
    out
}
