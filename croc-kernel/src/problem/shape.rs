//! A problem's shape: what decides the rows it assembles, without its
//! numbers (each phase's sampling, its cone's and kinematics' row counts,
//! which bounds it has), and the points of each family a phase so sampled
//! has. Each row family counts its rows from it (`super::family`);
//! [`rows_for`](super::rows_for) adds them up.

use crate::variant::VariantInfo;

/// How one phase is sampled, for [`rows_for`](super::rows_for).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// The continuous formulation: every control point of the phase's pieces.
    Continuous,
    /// The continuous formulation on this many sub-pieces per phase.
    Subdivided(usize),
    /// The continuous formulation, its wrench piece elevated by this many
    /// degrees.
    Elevated(usize),
    /// This many samples in the phase (`PointsPerPhase(k)`: `k`;
    /// `TimeStep(dt)` over a duration `d`: `ceil(d / dt) + 1`).
    Samples(usize),
}

/// What decides the rows of one phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PhaseShape {
    /// Rows of its wrench cone, or `None` for flight.
    pub cone_rows: Option<usize>,
    /// Rows of its kinematic constraints (0 without).
    pub kinematic_rows: usize,
    /// How it is sampled.
    pub sampling: Sampling,
}

/// What decides the rows a problem assembles, without its numbers: enough
/// to size a [`Workspace`](super::Workspace) at compile time with [`rows_for`](super::rows_for).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape<'a> {
    /// The curve variant (`V::INFO` for a generated type).
    pub variant: VariantInfo,
    /// The phases.
    pub phases: &'a [PhaseShape],
    /// Whether the problem has a [`Region`](super::Region).
    pub region: bool,
    /// Whether it bounds the velocity.
    pub max_velocity: bool,
    /// Whether it bounds the acceleration.
    pub max_acceleration: bool,
    /// Whether it bounds the angular momentum.
    pub max_angular_momentum: bool,
    /// Whether it bounds the rate of the angular momentum.
    pub max_angular_rate: bool,
}

/// The control points (or samples) of each curve a phase's rows are taken
/// at: the wrench `w`, the position `c`, the velocity `dc` and the
/// acceleration `ddc`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct PhasePoints {
    pub(super) w: usize,
    pub(super) c: usize,
    pub(super) dc: usize,
    pub(super) ddc: usize,
}

impl PhasePoints {
    /// The points of a phase sampled as `phase` says, on a curve of
    /// `variant`. Continuous: `w` has `wrench_degree + 1` points, `c`
    /// `degree + 1`, `dc` `degree`, `ddc` `degree - 1` (one point, zero,
    /// for a line), times the sub-pieces, the wrench's elevated by `r`.
    pub(super) const fn of(variant: &VariantInfo, phase: &PhaseShape) -> Self {
        let n = variant.degree;
        match phase.sampling {
            Sampling::Continuous | Sampling::Subdivided(_) | Sampling::Elevated(_) => {
                // Per sub-piece, times the sub-pieces.
                let (k, r) = match phase.sampling {
                    Sampling::Subdivided(k) => (k, 0),
                    Sampling::Elevated(r) => (1, r),
                    _ => (1, 0),
                };
                let ddc = if n > 1 { n - 1 } else { 1 };
                PhasePoints {
                    w: (variant.wrench_degree + 1)
                        .saturating_add(r)
                        .saturating_mul(k),
                    c: (n + 1).saturating_mul(k),
                    dc: n.saturating_mul(k),
                    ddc: ddc.saturating_mul(k),
                }
            }
            Sampling::Samples(k) => PhasePoints {
                w: k,
                c: k,
                dc: k,
                ddc: k,
            },
        }
    }
}
