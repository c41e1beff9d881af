//! Adaptive refinement ([`Formulation::Adaptive`]): a verdict, not a bound.
//!
//! The control points of a piece of the curve bound it (sufficient), its
//! values at samples are the curve itself (necessary). Each round solves
//! both on the current pieces: feasible on control points is a proof of
//! feasibility at every time, infeasible on samples a proof of
//! infeasibility. Between the two, only the pieces whose rows carry the
//! control-point certificate are halved (at most four a round: the
//! certificate has at most `N + 1` rows), so the rows go where the curve
//! binds, not everywhere as with uniform subdivision. The budgets (rows,
//! rounds, [`MAX_PIECES`], [`MAX_LEVEL`]) bound the work; running out of
//! them is [`Status::Undecided`].

use super::assembly::Layout;
use super::sizing::rows_with;
use super::solve::{assemble_and_solve, rows_assembled};
use super::workspace::{CurveScratch, RowStore};
use super::{
    Formulation, Problem, ProblemError, RowKind, RowOrigin, Sampling, Solution, Status, MAX_PHASES,
};
use crate::real::Real;
use crate::variant::Variant;

/// Most pieces, over all phases, a refinement plan holds.
pub const MAX_PIECES: usize = 64;

/// Deepest halving of a phase: pieces are at least `1 / 2^MAX_LEVEL` of
/// their phase (as [`super::MAX_SUBDIVISIONS`] sub-pieces are).
pub const MAX_LEVEL: u8 = 6;

/// A piece of a phase: the dyadic span `[index, index + 1] / 2^level` of
/// the phase's own time, exact in every float type.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Piece {
    /// The phase.
    pub phase: u8,
    /// How many halvings from the whole phase.
    pub level: u8,
    /// Which piece of that level, from the phase's start.
    pub index: u16,
}

impl Piece {
    /// The span of the piece inside the span `[from, to]` of its phase.
    pub fn span<F: Real>(self, from: F, to: F) -> (F, F) {
        let parts = F::from_usize(1usize << self.level);
        let at = |k: usize| from + (to - from) * (F::from_usize(k) / parts);
        let index = usize::from(self.index);
        let end = if index + 1 >= 1usize << self.level {
            to
        } else {
            at(index + 1)
        };
        (at(index), end)
    }

    /// The two halves.
    fn halves(self) -> [Piece; 2] {
        let level = self.level.saturating_add(1);
        let index = self.index.saturating_mul(2);
        [
            Piece {
                level,
                index,
                ..self
            },
            Piece {
                level,
                index: index.saturating_add(1),
                ..self
            },
        ]
    }
}

/// The pieces the adaptive formulation constrains, phase by phase in time
/// order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Plan {
    pieces: [Piece; MAX_PIECES],
    len: usize,
}

impl Plan {
    /// No piece.
    pub const EMPTY: Plan = Plan {
        pieces: [Piece {
            phase: 0,
            level: 0,
            index: 0,
        }; MAX_PIECES],
        len: 0,
    };

    /// One piece per phase: the paper's continuous formulation.
    pub fn whole(phases: usize) -> Plan {
        let mut plan = Plan::EMPTY;
        plan.reset(phases);
        plan
    }

    /// No piece, in place.
    pub(super) fn clear(&mut self) {
        self.len = 0;
    }

    /// [`Self::whole`] in place (no plan built on the stack).
    pub(super) fn reset(&mut self, phases: usize) {
        self.len = 0;
        for (phase, slot) in self
            .pieces
            .iter_mut()
            .take(phases.min(MAX_PHASES))
            .enumerate()
        {
            *slot = Piece {
                phase: u8::try_from(phase).unwrap_or(u8::MAX),
                level: 0,
                index: 0,
            };
            self.len += 1;
        }
    }

    /// The pieces, phase by phase in time order.
    pub fn pieces(&self) -> &[Piece] {
        self.pieces.get(..self.len).unwrap_or(&[])
    }

    /// The pieces of phase `phase`, in time order.
    pub fn in_phase(&self, phase: usize) -> impl Iterator<Item = Piece> + '_ {
        self.pieces()
            .iter()
            .copied()
            .filter(move |p| usize::from(p.phase) == phase)
    }

    /// How many pieces phase `phase` has.
    pub fn count_in_phase(&self, phase: usize) -> usize {
        self.in_phase(phase).count()
    }

    /// The plan index of the `ordinal`-th piece of phase `phase`.
    fn index_of(&self, phase: usize, ordinal: usize) -> Option<usize> {
        self.pieces()
            .iter()
            .enumerate()
            .filter(|(_, p)| usize::from(p.phase) == phase)
            .nth(ordinal)
            .map(|(k, _)| k)
    }

    /// Replaces piece `k` by its two halves; `false` (unchanged) when the
    /// plan is full or the piece is at [`MAX_LEVEL`].
    fn split(&mut self, k: usize) -> bool {
        let Some(piece) = self.pieces().get(k).copied() else {
            return false;
        };
        if piece.level >= MAX_LEVEL || self.len >= MAX_PIECES {
            return false;
        }
        let [first, second] = piece.halves();
        // Shift the tail one place right (indexing without a panic path),
        // then write the halves.
        for j in (k + 1..=self.len).rev() {
            let moved = self.pieces.get(j - 1).copied();
            if let (Some(moved), Some(slot)) = (moved, self.pieces.get_mut(j)) {
                *slot = moved;
            }
        }
        if let Some(a) = self.pieces.get_mut(k) {
            *a = first;
        }
        if let Some(b) = self.pieces.get_mut(k + 1) {
            *b = second;
        }
        self.len += 1;
        true
    }
}

/// How an adaptive solve went.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Refinement {
    /// Rounds solved (each: control points, then samples if needed).
    pub rounds: usize,
    /// Pieces of the last round, over all phases.
    pub pieces: usize,
    /// Rows of the last round's control-point (sufficient) formulation.
    pub sufficient_rows: usize,
    /// Rows of its sampled (necessary) formulation; 0 when the control
    /// points already proved feasibility.
    pub necessary_rows: usize,
}

/// The rows a plan's layout assembles, as [`super::rows_for`] bounds them.
fn plan_rows<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    counts: &[usize; MAX_PHASES],
    samples: bool,
) -> usize {
    let points = p.variant.info().wrench_degree + 1;
    rows_with(p, |i| {
        let k = counts.get(i).copied().unwrap_or(1);
        if samples {
            Sampling::Samples(k.saturating_mul(points))
        } else {
            Sampling::Subdivided(k)
        }
    })
}

/// Points per piece of each constraint family on the control-point layout.
fn family_points(degree: usize, wrench_degree: usize, kind: RowKind) -> usize {
    match kind {
        RowKind::Dynamic => wrench_degree + 1,
        RowKind::Kinematic | RowKind::Region => degree + 1,
        RowKind::Velocity => degree.max(1),
        RowKind::Acceleration | RowKind::Flight => degree.saturating_sub(1).max(1),
        // Rows of the whole motion: in no piece (see `locate`).
        RowKind::AngularMomentum | RowKind::AngularRate => 1,
    }
}

/// The adaptive solve: rounds of control points and samples on a plan
/// refined where the certificate points, within `budget` rows and
/// `max_rounds` rounds. The answer is left in `solution`, with the rows of
/// the round's last formulation in `rows` (the control points when
/// feasible, the samples otherwise) and the pieces in `plan`.
#[inline(never)]
pub(super) fn solve_adaptive<
    F: Real,
    V: Variant,
    const ROWS: usize,
    const N: usize,
    const K: usize,
>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
    plan: &mut Plan,
    solution: &mut Solution<F>,
) -> Result<(), ProblemError> {
    let (budget, max_rounds) = match problem.formulation {
        Formulation::Adaptive {
            max_rows,
            max_rounds,
        } => (max_rows.min(ROWS), max_rounds.max(1)),
        _ => (ROWS, 1),
    };
    let info = problem.variant.info();
    let phases = problem.phases.len().min(MAX_PHASES);
    plan.reset(phases);
    let mut report = Refinement::default();
    // The plan of the last round that ran in full, and how it went: the
    // answer stands on it when the next round's rows exceed the budget.
    let mut previous = (*plan, report);
    loop {
        report.rounds += 1;
        report.pieces = plan.len;
        report.necessary_rows = 0;
        let mut blamed = None;
        // The control points, then (if they fail) the samples, through one
        // call site: the solve's frame is inlined here once.
        for sampled in [false, true] {
            let layout = if sampled {
                Layout::Samples(plan)
            } else {
                Layout::Pieces(plan)
            };
            if report.rounds > 1 && !fits(problem, durations, plan, sampled, budget, rows, curve) {
                // Past the budget: the last full round's answer stands,
                // assembled and solved again (the same rows, the same
                // answer) since this round's first layout overwrote it.
                (*plan, report) = previous;
                assemble_and_solve::<F, V, ROWS, N, K>(
                    problem,
                    durations,
                    Layout::Samples(plan),
                    rows,
                    curve,
                    solution,
                )?;
                solution.refinement = Some(report);
                solution.status = Status::Undecided;
                return Ok(());
            }
            assemble_and_solve::<F, V, ROWS, N, K>(
                problem, durations, layout, rows, curve, solution,
            )?;
            // The first round is what it is: a budget it exceeds bounds
            // nothing.
            if report.rounds == 1 && solution.rows > budget {
                return Err(ProblemError::AdaptiveBudget {
                    needed: solution.rows,
                    max_rows: budget,
                });
            }
            if sampled {
                report.necessary_rows = solution.rows;
                solution.refinement = Some(report);
                if solution.status != Status::Feasible {
                    // Infeasible at the samples: proved (the certificate is
                    // on these rows); or no verdict from the solver.
                    return Ok(());
                }
            } else {
                report.sufficient_rows = solution.rows;
                if solution.status == Status::Feasible {
                    // Proved feasible at every time.
                    solution.refinement = Some(report);
                    return Ok(());
                }
                // Infeasible at the control points (blamed on the pieces
                // of its certificate), or no verdict there (no piece
                // blamed: each is split): the samples may still prove
                // infeasibility, since they are necessary conditions.
                blamed = match solution.status {
                    Status::Infeasible => solution.certificate.map(|c| (c.len, c.origins)),
                    _ => None,
                };
            }
        }
        // Feasible at the samples, not proved at every time: undecided
        // unless the plan can be refined within the budgets.
        solution.status = Status::Undecided;
        if report.rounds >= max_rounds {
            return Ok(());
        }
        // The pieces to split, one bit each: those of the control-point
        // certificate, or every piece when that round gave no verdict.
        let marked: u64 = match blamed {
            Some((len, origins)) => origins.iter().take(len).fold(0, |bits, o| {
                match locate(plan, o, info.degree, info.wrench_degree) {
                    Some(k) if k < MAX_PIECES => bits | 1 << k,
                    _ => bits,
                }
            }),
            None if plan.len >= MAX_PIECES => u64::MAX,
            None => (1 << plan.len) - 1,
        };
        previous = (*plan, report);
        let mut splits = 0;
        for k in pieces_of(marked) {
            splits += usize::from(plan.split(k));
        }
        if splits == 0 {
            return Ok(());
        }
    }
}

/// Whether a layout of `plan` stays within `budget` rows: by the rows it
/// can take ([`plan_rows`]) or, when that bound exceeds the budget, by the
/// rows it does take once those independent of `y` (at the curve's fixed
/// ends) are dropped, counted by assembling them into `rows`.
fn fits<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    plan: &Plan,
    sampled: bool,
    budget: usize,
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
) -> bool {
    let mut counts = [0usize; MAX_PHASES];
    for (i, c) in counts.iter_mut().enumerate() {
        *c = plan.count_in_phase(i);
    }
    if plan_rows(problem, &counts, sampled) <= budget {
        return true;
    }
    let layout = if sampled {
        Layout::Samples(plan)
    } else {
        Layout::Pieces(plan)
    };
    rows_assembled(problem, durations, layout, rows, curve) <= budget
}

/// The pieces whose bits are set, the last first (so that splitting one
/// keeps the earlier indices valid).
fn pieces_of(bits: u64) -> impl Iterator<Item = usize> {
    (0..MAX_PIECES).rev().filter(move |k| bits >> k & 1 == 1)
}

const _: () = assert!(
    MAX_PIECES <= 64,
    "the pieces to split are the bits of a u64"
);

/// The plan index of the piece a control-point row came from.
fn locate(plan: &Plan, o: &RowOrigin, degree: usize, wrench_degree: usize) -> Option<usize> {
    if o.kind.whole_motion() {
        // Exact at every `t`: no piece to halve.
        return None;
    }
    let per_piece = family_points(degree, wrench_degree, o.kind);
    let ordinal = usize::from(o.point) / per_piece.max(1);
    plan.index_of(usize::from(o.phase), ordinal)
}

#[cfg(test)]
mod tests {
    use super::{Piece, Plan, MAX_LEVEL, MAX_PIECES};

    #[test]
    fn halving_keeps_the_pieces_in_time_order_and_covering_each_phase() {
        let mut plan = Plan::whole(3);
        assert_eq!(plan.pieces().len(), 3);
        assert!(plan.split(1));
        assert!(plan.split(2));
        assert!(plan.split(0));
        let spans: heapless::Vec<(u8, f64, f64), 8> = plan
            .pieces()
            .iter()
            .map(|p| {
                let (a, b) = p.span(0.0, 1.0);
                (p.phase, a, b)
            })
            .collect();
        assert_eq!(
            spans.as_slice(),
            [
                (0, 0.0, 0.5),
                (0, 0.5, 1.0),
                (1, 0.0, 0.5),
                (1, 0.5, 0.75),
                (1, 0.75, 1.0),
                (2, 0.0, 1.0)
            ]
        );
        assert_eq!(plan.count_in_phase(1), 3);
        assert_eq!(plan.index_of(1, 2), Some(4));
        assert_eq!(plan.index_of(2, 1), None);
    }

    #[test]
    fn splitting_stops_at_the_deepest_level_and_a_full_plan() {
        let mut piece = Plan::whole(1);
        for _ in 0..MAX_LEVEL {
            assert!(piece.split(0));
        }
        assert_eq!(
            piece.pieces().first(),
            Some(&Piece {
                phase: 0,
                level: MAX_LEVEL,
                index: 0
            })
        );
        assert!(!piece.split(0), "below the deepest level");
        let mut full = Plan::whole(1);
        let mut k = 0;
        while full.pieces().len() < MAX_PIECES {
            if !full.split(k % full.pieces().len()) {
                k += 1;
            }
        }
        assert!((0..MAX_PIECES).all(|k| !full.split(k)), "full");
        assert!(!full.split(MAX_PIECES + 3), "out of range");
    }
}
