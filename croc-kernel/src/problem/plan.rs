//! The pieces a continuous formulation constrains, phase by phase: one
//! per phase (the paper's), or the dyadic pieces adaptive refinement
//! ([`super::refine`]) halves where the certificate points.

use super::MAX_PHASES;
use crate::real::Real;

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
    pub(super) fn index_of(&self, phase: usize, ordinal: usize) -> Option<usize> {
        self.pieces()
            .iter()
            .enumerate()
            .filter(|(_, p)| usize::from(p.phase) == phase)
            .nth(ordinal)
            .map(|(k, _)| k)
    }

    /// Replaces piece `k` by its two halves; `false` (unchanged) when the
    /// plan is full or the piece is at [`MAX_LEVEL`].
    pub(super) fn split(&mut self, k: usize) -> bool {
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
