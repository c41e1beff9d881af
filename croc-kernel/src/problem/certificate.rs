//! Certificates of infeasibility as the kernel returns them: the QP's
//! Farkas combination (or one row no free point can satisfy) with the
//! rows' origins, and its residual, gap and reach recomputed on the
//! assembled rows.

use super::workspace::RowStore;
use super::{Infeasibility, Present, RowOrigin, MAX_CERTIFICATE_ROWS};
use crate::real::{largest_abs, Real};
use crate::solver::{reach, Combination};

/// Where a certificate's [`Infeasibility::reach`] is measured from, and
/// how: the QP's start (the cost's unconstrained optimum), a box as wide
/// in each unknown as [`reach_widths`] says, at the solve's tolerance.
pub(super) struct Proof<F, const N: usize> {
    pub(super) centre: [F; N],
    pub(super) widths: [F; N],
    pub(super) tolerance: F,
}

impl<F: Real, const N: usize> Proof<F, N> {
    fn reach(&self, combination: &Combination<F, N>) -> F {
        reach(combination, &self.centre, &self.widths, self.tolerance)
    }

    fn centre_padded(&self) -> [F; MAX_CERTIFICATE_ROWS - 1] {
        core::array::from_fn(|k| self.centre.get(k).copied().unwrap_or(F::ZERO))
    }
}

/// The box of [`CERTIFICATE_REACH`]: `R` metres on the free point, and on
/// an angular-momentum point `R` times the mass at 1 m/s (the angular
/// momentum of the whole robot moving at walking speed `R` metres from
/// its centre of mass: far beyond any a robot reaches).
pub(super) fn reach_widths<F: Real, const N: usize>(mass: F) -> [F; N] {
    core::array::from_fn(|k| if k < 3 { F::ONE } else { mass })
}

/// One row independent of `y` that can never hold: `E_j ~ 0`, `e_j < 0`
/// (minus its relative violation). (Out of line, as [`infeasibility`].)
#[inline(never)]
pub(super) fn single_row_certificate<F: Real, const ROWS: usize, const N: usize>(
    ws: &RowStore<F, ROWS, N>,
    row: usize,
    proof: &Proof<F, N>,
) -> Infeasibility<F> {
    let combo = ws.row(row).unwrap_or([F::ZERO; N]);
    let gap = ws.rhs().get(row).copied().unwrap_or(-F::ONE);
    let combination = Combination::of_row(combo, gap);
    Infeasibility {
        len: 1,
        rows: [row; MAX_CERTIFICATE_ROWS],
        weights: core::array::from_fn(|k| if k == 0 { F::ONE } else { F::ZERO }),
        origins: [ws.origins().get(row).copied().unwrap_or_default(); MAX_CERTIFICATE_ROWS],
        residual: largest_abs(combo),
        gap,
        reach: proof.reach(&combination),
        centre: proof.centre_padded(),
        present: Present::Yes,
    }
}

/// The QP's Farkas combination, with the rows' origins and its residual,
/// gap and reach recomputed on the assembled rows. (Out of line: called
/// only for an infeasible answer, it would only add to the solve's frame.)
#[inline(never)]
pub(super) fn infeasibility<F: Real, const ROWS: usize, const N: usize, const K: usize>(
    ws: &RowStore<F, ROWS, N>,
    cert: &crate::solver::Certificate<F, K>,
    proof: &Proof<F, N>,
) -> Infeasibility<F> {
    let mut out = Infeasibility {
        len: 0,
        rows: [0; MAX_CERTIFICATE_ROWS],
        weights: [F::ZERO; MAX_CERTIFICATE_ROWS],
        origins: [RowOrigin::default(); MAX_CERTIFICATE_ROWS],
        // Until recomputed: a certificate that cannot be evaluated proves nothing.
        residual: F::ONE,
        gap: F::ZERO,
        reach: F::ZERO,
        centre: proof.centre_padded(),
        present: Present::Yes,
    };
    for (slot, (j, u)) in cert.terms().enumerate() {
        if let (Some(r), Some(w), Some(o)) = (
            out.rows.get_mut(slot),
            out.weights.get_mut(slot),
            out.origins.get_mut(slot),
        ) {
            *r = j;
            *w = u;
            *o = ws.origins().get(j).copied().unwrap_or_default();
            out.len += 1;
        }
    }
    if let Some(combination) = cert.combination_bounded(ws) {
        out.residual = largest_abs(combination.combo);
        out.gap = combination.gap;
        out.reach = proof.reach(&combination);
    }
    out
}
