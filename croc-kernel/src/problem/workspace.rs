//! Storage: the caller's [`Workspace`], with the rows of the last solve
//! (column by column), the curve being cut into rows, the answer and the
//! adaptive plan; sized at compile time, built by a `const fn`.

use super::plan::Plan;
use super::{ActiveRows, RowOrigin, Solution};
use crate::curve::{RatePoints, WrenchForms, WrenchPoints};
use crate::real::Real;

/// Everything a solve needs beyond a few hundred bytes of stack: the
/// assembled rows `E y <= e` (normalised, with their origins), the wrench
/// curve being cut into rows, and the answer. A `const fn` builds it, so it
/// can be a `static`; its size is fixed by the row capacity `ROWS`.
///
/// `N` is the number of unknowns, the rows' columns: 3 (`y`), or 6 (`y`
/// and the angular momentum's `z`) for a variant with angular momentum,
/// in an [`AngularWorkspace`]. `K = N + 1` sizes the solver's certificates
/// (stable Rust cannot write `N + 1` in a type); any other pair does not
/// compile.
pub struct Workspace<F, const ROWS: usize, const N: usize = 3, const K: usize = 4> {
    pub(super) rows: RowStore<F, ROWS, N>,
    pub(super) curve: CurveScratch<F>,
    pub(super) solution: Solution<F>,
    /// The rows active at the last answer: the next warm start's.
    pub(super) active: ActiveRows,
    /// The pieces of the last adaptive solve.
    pub(super) plan: Plan,
}

/// A workspace for the variants with angular momentum: six unknowns.
pub type AngularWorkspace<F, const ROWS: usize> = Workspace<F, ROWS, 6, 7>;

/// The rows of the last solve, column by column (`e[k][j]` is entry `k` of
/// row `j`): the passes over every row (normalising, the QP's scans) then
/// read contiguous arrays the compiler can vectorise.
pub(super) struct RowStore<F, const ROWS: usize, const N: usize> {
    pub(super) len: usize,
    /// The problem's margin, subtracted from every dynamic row.
    pub(super) margin: F,
    pub(super) e: [[F; ROWS]; N],
    pub(super) rhs: [F; ROWS],
    pub(super) origin: [RowOrigin; ROWS],
}

/// The wrench curve of the problem and the piece of it a phase constrains,
/// as general points and, when every point has it, in [`WrenchForm`]
/// (what the assembly then cuts and reads: 10 numbers a point, not 24).
pub(super) struct CurveScratch<F> {
    pub(super) w: WrenchPoints<F>,
    pub(super) piece: WrenchPoints<F>,
    pub(super) forms: WrenchForms<F>,
    pub(super) form_piece: WrenchForms<F>,
    /// `dL/dt` at the wrench degree, for a variant with angular momentum.
    pub(super) rates: RatePoints<F>,
}

impl<F: Real, const ROWS: usize, const N: usize, const K: usize> Workspace<F, ROWS, N, K> {
    /// Bytes this workspace occupies.
    pub const BYTES: usize = core::mem::size_of::<Self>();

    /// Three unknowns or six, and certificates of one row more.
    const SHAPE: () = assert!(
        (N == 3 || N == 6) && K == N + 1,
        "a workspace has 3 or 6 columns and K = N + 1"
    );

    /// An empty workspace (a `const fn`: it can be a `static`).
    pub const fn new() -> Self {
        let () = Self::SHAPE;
        Workspace {
            rows: RowStore {
                len: 0,
                margin: F::ZERO,
                e: [[F::ZERO; ROWS]; N],
                rhs: [F::ZERO; ROWS],
                origin: [RowOrigin::NONE; ROWS],
            },
            curve: CurveScratch {
                w: WrenchPoints::EMPTY,
                piece: WrenchPoints::EMPTY,
                forms: WrenchForms::EMPTY,
                form_piece: WrenchForms::EMPTY,
                rates: RatePoints::EMPTY,
            },
            solution: Solution::EMPTY,
            active: ActiveRows::EMPTY,
            plan: Plan::EMPTY,
        }
    }

    /// The rows assembled by the last solve, in order.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = [F; N]> + '_ {
        self.rows.rows()
    }

    /// Row `j` of the last solve.
    pub fn row(&self, j: usize) -> Option<[F; N]> {
        self.rows.row(j)
    }

    /// Their right-hand sides.
    pub fn rhs(&self) -> &[F] {
        self.rows.rhs()
    }

    /// Their origins.
    pub fn origins(&self) -> &[RowOrigin] {
        self.rows.origins()
    }

    /// The answer of the last solve (empty before the first).
    pub fn solution(&self) -> &Solution<F> {
        &self.solution
    }

    /// The rows active at the last answer: what the next solve with
    /// [`Settings::warm_start`](super::Settings::warm_start) starts from.
    pub fn active(&self) -> &ActiveRows {
        &self.active
    }

    /// Puts `active` in place of the last answer's active rows: another
    /// workspace's ([`Self::active`]), for a planner that moves work
    /// between them, or [`ActiveRows::EMPTY`] for a cold start.
    pub fn warm_start(&mut self, active: ActiveRows) {
        self.active = active;
    }

    /// The pieces of the last [`super::Formulation::Adaptive`] solve (empty
    /// after any other): the rows' origins number points through them,
    /// piece `q` of a phase holding points `q n .. q n + n - 1` of a family
    /// of `n` points per piece (`d + 1` samples per piece for sampled rows,
    /// `d` the wrench degree, at the piece's Greville abscissae
    /// `a + (b - a) j / d`).
    pub fn plan(&self) -> &Plan {
        &self.plan
    }
}

/// Bytes of a [`Workspace`] holding `rows` rows (to within alignment
/// padding): what `Workspace::<F, ROWS>::BYTES` gives, for a row count
/// known only at run time.
pub const fn workspace_bytes<F: Real, const N: usize>(rows: usize) -> usize {
    let per_row = core::mem::size_of::<[F; N]>()
        + core::mem::size_of::<F>()
        + core::mem::size_of::<RowOrigin>();
    core::mem::size_of::<Workspace<F, 0, N>>().saturating_add(rows.saturating_mul(per_row))
}

impl<F: Real, const ROWS: usize, const N: usize> RowStore<F, ROWS, N> {
    /// The columns of the rows in use.
    pub(super) fn columns(&self) -> [&[F]; N] {
        let n = self.len;
        let mut out: [&[F]; N] = [&[]; N];
        for (o, c) in out.iter_mut().zip(&self.e) {
            *o = c.get(..n).unwrap_or(&[]);
        }
        out
    }

    pub(super) fn rows(&self) -> impl ExactSizeIterator<Item = [F; N]> + '_ {
        (0..self.len).map(|j| self.row(j).unwrap_or([F::ZERO; N]))
    }

    pub(super) fn row(&self, j: usize) -> Option<[F; N]> {
        if j >= self.len {
            return None;
        }
        let mut out = [F::ZERO; N];
        for (o, c) in out.iter_mut().zip(&self.e) {
            *o = *c.get(j)?;
        }
        Some(out)
    }

    pub(super) fn rhs(&self) -> &[F] {
        self.rhs.get(..self.len).unwrap_or(&[])
    }

    pub(super) fn origins(&self) -> &[RowOrigin] {
        self.origin.get(..self.len).unwrap_or(&[])
    }
}

impl<F: Real, const ROWS: usize, const N: usize, const K: usize> Default
    for Workspace<F, ROWS, N, K>
{
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::{workspace_bytes, AngularWorkspace, Workspace};

    #[test]
    fn workspace_bytes_is_the_size_of_the_workspace() {
        fn check<F: crate::Real, const ROWS: usize>() {
            for (exact, computed) in [
                (Workspace::<F, ROWS>::BYTES, workspace_bytes::<F, 3>(ROWS)),
                (
                    AngularWorkspace::<F, ROWS>::BYTES,
                    workspace_bytes::<F, 6>(ROWS),
                ),
            ] {
                assert!(
                    exact.abs_diff(computed) < 16,
                    "{ROWS}: {exact} vs {computed}"
                );
            }
        }
        check::<f64, 0>();
        check::<f64, 1>();
        check::<f64, 777>();
        check::<f32, 3>();
        check::<f32, 2048>();
    }
}
