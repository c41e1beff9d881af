//! The generators' span: unit generators, an orthonormal basis of their
//! span and their coordinates in it (the double description works in
//! `r` dimensions), and the pairs of rows confining a cone of lower
//! dimension to its span.
//!
//! Each runs once per cone, from `polar::facets`, and is inlined into it,
//! as the code was when it was one function: on a Cortex-M4F the calls
//! showed on a small cone (a point contact's: 17,600 instructions against
//! 17,300).

use super::contact::MAX_GENERATORS;
use super::halfspaces::{unit, HalfSpaces};
use super::ConeError;
use crate::real::Real;
use crate::solver::dense::{dot, greater};

/// The finite generators scaled to unit length into `unit` (zero ones
/// generate nothing); how many there are.
#[inline(always)]
pub(super) fn unit_generators<F: Real>(
    generators: &[[F; 6]],
    unit_out: &mut [[F; 6]; MAX_GENERATORS],
) -> Result<usize, ConeError> {
    let mut m = 0;
    for col in generators {
        if !col.iter().all(|v| v.is_finite()) {
            return Err(ConeError::NonFinite { contact: m / 4 });
        }
        if let (Some(u), Some(slot)) = (unit(*col), unit_out.get_mut(m)) {
            *slot = u;
            m += 1;
        }
    }
    if m == 0 {
        return Err(ConeError::NoContact);
    }
    Ok(m)
}

/// An orthonormal basis of the generators' span, and the generator each
/// basis vector came from.
pub(super) struct Span<F> {
    pub(super) basis: [[F; 6]; 6],
    pub(super) chosen: [usize; 6],
    /// The span's dimension: the basis vectors in use.
    pub(super) r: usize,
}

/// [`Span`] of the first `m` unit generators `g`: Gram-Schmidt, largest
/// residual first, the residuals in `residual`.
#[inline(always)]
pub(super) fn span_of<F: Real>(
    g: &[[F; 6]; MAX_GENERATORS],
    m: usize,
    residual: &mut [[F; 6]; MAX_GENERATORS],
    tol: F,
) -> Result<Span<F>, ConeError> {
    let mut basis = [[F::ZERO; 6]; 6];
    let mut chosen = [0usize; 6];
    let mut r = 0;
    for (res, gj) in residual.iter_mut().zip(g.iter()).take(m) {
        *res = *gj;
    }
    while r < 6 {
        let mut best: Option<(usize, F)> = None;
        for (j, res) in residual.iter().enumerate().take(m) {
            let n = dot(res, res).sqrt();
            if greater(n, tol) && best.is_none_or(|(_, b)| greater(n, b)) {
                best = Some((j, n));
            }
        }
        let Some((j, n)) = best else { break };
        let q = residual.get(j).ok_or(ConeError::Numerical)?.map(|v| v / n);
        for res in residual.iter_mut().take(m) {
            let k = dot(res, &q);
            for (a, b) in res.iter_mut().zip(&q) {
                *a -= k * *b;
            }
        }
        *basis.get_mut(r).ok_or(ConeError::Numerical)? = q;
        *chosen.get_mut(r).ok_or(ConeError::Numerical)? = j;
        r += 1;
    }
    Ok(Span { basis, chosen, r })
}

/// The first `m` generators in the span's basis (coordinates beyond `r`
/// are zero), written over the residuals, which are no longer needed.
#[inline(always)]
pub(super) fn coordinates<F: Real>(
    g: &[[F; 6]; MAX_GENERATORS],
    m: usize,
    basis: &[[F; 6]; 6],
    r: usize,
    coords: &mut [[F; 6]; MAX_GENERATORS],
) {
    for (c, gj) in coords.iter_mut().zip(g.iter()).take(m) {
        *c = [F::ZERO; 6];
        for (k, q) in basis.iter().enumerate().take(r) {
            if let Some(v) = c.get_mut(k) {
                *v = dot(gj, q);
            }
        }
    }
}

/// The pairs of rows `c w <= 0`, `-c w <= 0` confining a cone of dimension
/// `r < 6` to its span. Each pair confines one more direction: the
/// coordinate axis farthest from the span so far (its residual is at
/// least `sqrt((6 - dims) / 6)`, so one always qualifies; a fixed
/// threshold of 0.5 left a 5-dimensional cone whose normal spreads over
/// all six axes without its pair, found by the cone fuzz target).
#[inline(always)]
pub(super) fn confine_span<F: Real, const ROWS: usize>(
    basis: [[F; 6]; 6],
    r: usize,
    out: &mut HalfSpaces<F, ROWS>,
) -> Result<(), ConeError> {
    let mut complement = basis;
    let mut dims = r;
    while dims < 6 {
        let mut best: Option<([F; 6], F)> = None;
        for axis in 0..6 {
            let mut e = [F::ZERO; 6];
            *e.get_mut(axis).ok_or(ConeError::Numerical)? = F::ONE;
            // Twice, so that the residual is orthogonal to working precision.
            for _ in 0..2 {
                for q in complement.iter().take(dims) {
                    let k = dot(&e, q);
                    for (a, b) in e.iter_mut().zip(q) {
                        *a -= k * *b;
                    }
                }
            }
            let n = dot(&e, &e).sqrt();
            if best.is_none_or(|(_, b)| greater(n, b)) {
                best = Some((e, n));
            }
        }
        let c = best
            .and_then(|(e, _)| unit(e))
            .ok_or(ConeError::Numerical)?;
        *complement.get_mut(dims).ok_or(ConeError::Numerical)? = c;
        dims += 1;
        out.push(c)?;
        out.push(c.map(|v| -v))?;
    }
    Ok(())
}
