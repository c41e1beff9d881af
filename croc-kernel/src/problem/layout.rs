//! Layout: where a formulation takes its rows. Each phase's span, the
//! cuts of it a [`Layout`] makes (the control points of its pieces, their
//! elevation, or samples), and the samples of a discretized formulation:
//! what the assembly lays out and what sizing counts, from the problem's
//! shape alone.

use super::plan::Plan;
use super::{Formulation, Problem, MAX_PHASES};
use crate::real::Real;
use crate::solver::dense::greater;
use crate::variant::Variant;

/// Each phase's span `[from, to]` as fractions `s = t / T` of the curve
/// (the last ends at exactly 1).
pub(super) fn phase_spans<F: Real>(durations: &[F], total: F) -> [(F, F); MAX_PHASES] {
    let mut spans = [(F::ZERO, F::ZERO); MAX_PHASES];
    let mut acc = F::ZERO;
    for (i, (span, d)) in spans.iter_mut().zip(durations).enumerate() {
        let from = acc / total;
        acc += *d;
        let to = if i + 1 == durations.len() {
            F::ONE
        } else {
            acc / total
        };
        *span = (from, to);
    }
    spans
}

/// Where the rows are taken: as the problem's formulation says, or on the
/// pieces of a refinement [`Plan`] (their control points, or samples at
/// their Greville abscissae).
#[derive(Clone, Copy)]
pub(super) enum Layout<'p> {
    /// [`Problem::formulation`]'s pieces or samples.
    Formulation,
    /// Every control point of every piece of the plan (sufficient).
    Pieces(&'p Plan),
    /// Every family sampled at each piece's `d + 1` Greville abscissae,
    /// `d` the wrench degree (necessary).
    Samples(&'p Plan),
}

/// Where a phase's rows are taken: a cut of its span, as [`Layout`] says.
#[derive(Clone, Copy)]
pub(super) enum Cut<F> {
    /// The control points of the piece on `span` (fractions of the whole
    /// curve), the phase's `ordinal`-th piece.
    Piece { span: (F, F), ordinal: usize },
    /// The control points of the piece on `span` elevated by `r` degrees.
    Elevated { span: (F, F), r: usize },
    /// The curve's value at `at` (a fraction of the whole curve), the
    /// phase's `index`-th sample.
    Sample { at: F, index: usize },
}

/// Every cut of every phase of a layout, in the order their rows are laid
/// out: `(phase, cut)`. An iterator, not a visitor taking a closure, so
/// that what each cut assembles is compiled into its caller's frame (a
/// closure of that size is not inlined, and its frame adds to the solve's);
/// inlined throughout, so that a formulation known at compile time (a
/// firmware's) keeps only its own cuts' code.
pub(super) struct Cuts<'a, 'p, F, V> {
    p: &'a Problem<'p, F, V>,
    durations: &'a [F],
    layout: Layout<'a>,
    spans: &'a [(F, F); MAX_PHASES],
    /// The phase, and the next cut in it of `count`.
    phase: usize,
    next: usize,
    count: usize,
}

impl<'a, 'p, F: Real, V: Variant> Cuts<'a, 'p, F, V> {
    #[inline(always)]
    pub(super) fn new(
        p: &'a Problem<'p, F, V>,
        durations: &'a [F],
        layout: Layout<'a>,
        spans: &'a [(F, F); MAX_PHASES],
    ) -> Self {
        let mut cuts = Cuts {
            p,
            durations,
            layout,
            spans,
            phase: 0,
            next: 0,
            count: 0,
        };
        cuts.count = cuts.count_in(0);
        cuts
    }

    /// The wrench's degree (at least 1).
    #[inline(always)]
    fn wrench_degree(&self) -> usize {
        self.p.variant.info().wrench_degree.max(1)
    }

    /// Whether phase `i` is cut into samples (else pieces, or one
    /// elevated piece).
    #[inline(always)]
    fn sampled(&self) -> bool {
        matches!(
            (self.layout, self.p.formulation),
            (Layout::Samples(_), _)
                | (
                    Layout::Formulation,
                    Formulation::PointsPerPhase(_) | Formulation::TimeStep(_)
                )
        )
    }

    /// The cuts of phase `i`.
    #[inline(always)]
    fn count_in(&self, i: usize) -> usize {
        let d = self.wrench_degree();
        match (self.layout, self.p.formulation) {
            (Layout::Formulation, Formulation::Elevated(_)) => 1,
            (Layout::Samples(plan), _) => plan.count_in_phase(i).saturating_mul(d + 1),
            _ if self.sampled() => samples_in_phase(self.p, self.durations, i),
            (Layout::Pieces(plan), _) => plan.count_in_phase(i),
            _ => subdivisions(self.p.formulation),
        }
    }

    /// Cut `j` of phase `i`, spanning `[from, to]`.
    #[inline(always)]
    fn cut(&self, i: usize, j: usize, (from, to): (F, F)) -> Cut<F> {
        let count = self.count;
        match (self.layout, self.p.formulation) {
            (Layout::Formulation, Formulation::Elevated(r)) => Cut::Elevated {
                span: (from, to),
                r,
            },
            _ if self.sampled() => {
                let fraction = match self.layout {
                    // Sample `j % (d + 1)` of the plan's piece `j / (d + 1)`:
                    // its Greville abscissae `a + (b - a) k / d`.
                    Layout::Samples(plan) => {
                        let d = self.wrench_degree();
                        // (Checked: no division-by-zero path for the
                        // optimiser to keep, though `d + 1 >= 2`.)
                        let per_piece = d.saturating_add(1);
                        let (a, b) = plan
                            .in_phase(i)
                            .nth(j.checked_div(per_piece).unwrap_or(0))
                            .map_or((F::ZERO, F::ONE), |piece| piece.span(F::ZERO, F::ONE));
                        let k = j.checked_rem(per_piece).unwrap_or(0);
                        a + (b - a) * (F::from_usize(k) / F::from_usize(d))
                    }
                    _ => sample_fraction(self.p, self.durations, i, j, count),
                };
                Cut::Sample {
                    at: from + (to - from) * fraction,
                    index: j,
                }
            }
            (Layout::Pieces(plan), _) => Cut::Piece {
                span: plan
                    .in_phase(i)
                    .nth(j)
                    .map_or((from, to), |piece| piece.span(from, to)),
                ordinal: j,
            },
            _ => Cut::Piece {
                span: sub_span(from, to, j, count),
                ordinal: j,
            },
        }
    }
}

impl<F: Real, V: Variant> Iterator for Cuts<'_, '_, F, V> {
    type Item = (usize, Cut<F>);

    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        while self.phase < self.p.phases.len() {
            let (i, j) = (self.phase, self.next);
            if j < self.count {
                self.next += 1;
                let span = self.spans.get(i).copied().unwrap_or((F::ZERO, F::ONE));
                return Some((i, self.cut(i, j, span)));
            }
            self.phase += 1;
            self.next = 0;
            self.count = self.count_in(self.phase);
        }
        None
    }
}

/// Sub-pieces per phase of a continuous formulation (1 otherwise).
fn subdivisions<F>(f: Formulation<F>) -> usize {
    match f {
        Formulation::Subdivided(k) => k.max(1),
        _ => 1,
    }
}

/// Sub-piece `piece` of `pieces` of the span `[from, to]` (the last ends
/// at exactly `to`).
fn sub_span<F: Real>(from: F, to: F, piece: usize, pieces: usize) -> (F, F) {
    if pieces <= 1 {
        return (from, to);
    }
    let at = |q: usize| from + (to - from) * (F::from_usize(q) / F::from_usize(pieces));
    let end = if piece + 1 >= pieces {
        to
    } else {
        at(piece + 1)
    };
    (at(piece), end)
}

/// Evaluation points in phase `i`: the samples, both ends included.
/// `PointsPerPhase(k)` takes `k` evenly spaced ones; `TimeStep(dt)` the
/// phase's start, every `dt` after it and the phase's end.
pub(super) fn samples_in_phase<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    durations: &[F],
    i: usize,
) -> usize {
    match p.formulation {
        Formulation::Continuous
        | Formulation::Subdivided(_)
        | Formulation::Elevated(_)
        | Formulation::Adaptive { .. } => p.variant.info().wrench_degree + 1,
        Formulation::PointsPerPhase(k) => k,
        Formulation::TimeStep(dt) => time_steps(durations.get(i).copied(), dt).saturating_add(1),
    }
}

/// Intervals of at most `dt` that cover `span`: `ceil(span / dt)`, where
/// a ratio within rounding of an integer counts as that integer.
fn time_steps<F: Real>(span: Option<F>, dt: F) -> usize {
    let ratio = span.unwrap_or(F::ZERO) / dt;
    // Within rounding of an integer: 1e-9 relative in f64, a few ulps in f32.
    let slack = F::from_f64(1e-9).max(F::from_f64(4.0) * F::EPSILON);
    let exact = ratio - slack * ratio.max(F::ONE);
    // Saturates: a tiny step is a capacity error, not a long loop.
    if !greater(F::from_f64(1.0e9), exact) {
        return 1_000_000_000;
    }
    let mut steps = exact.to_usize();
    if F::from_usize(steps) < exact {
        steps += 1;
    }
    steps.max(1)
}

/// Where sample `j` of `count` lies in its phase, as a fraction of it.
fn sample_fraction<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    durations: &[F],
    i: usize,
    j: usize,
    count: usize,
) -> F {
    let last = count.saturating_sub(1).max(1);
    match p.formulation {
        Formulation::TimeStep(dt) if j < last => {
            let span = durations.get(i).copied().unwrap_or(F::ONE);
            (F::from_usize(j) * dt / span).min(F::ONE)
        }
        Formulation::TimeStep(_) => F::ONE,
        _ => F::from_usize(j) / F::from_usize(last),
    }
}
