//! The values generated code produces, and their evaluation.
//!
//! Everything is affine in the free control point `y`: a control point or
//! polynomial coefficient of the CoM curve is `alpha y + b` ([`AffinePoint`]),
//! one of the wrench curve is `W y + s` ([`AffineWrench`]). Buffers have a
//! compile-time capacity sized from the derivation ([`crate::MAX_DEGREE`]).

use crate::real::Real;
use crate::variants::{MAX_DEGREE, MAX_WRENCH_DEGREE};

/// Boundary states of a curve over `[0, duration]`. A variant reads only the
/// fields its constraints name (`dc1` only with `end_vel`, ...).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BoundaryConditions<F> {
    /// Initial position `c0`.
    pub c0: [F; 3],
    /// Initial velocity `dc0`.
    pub dc0: [F; 3],
    /// Initial acceleration `ddc0`.
    pub ddc0: [F; 3],
    /// Initial jerk `dddc0`.
    pub dddc0: [F; 3],
    /// Final position `c1` (ignored by free-end variants).
    pub c1: [F; 3],
    /// Final velocity `dc1`.
    pub dc1: [F; 3],
    /// Final acceleration `ddc1`.
    pub ddc1: [F; 3],
    /// Final jerk `dddc1`.
    pub dddc1: [F; 3],
    /// Initial angular momentum about the CoM `l0` (kg m^2/s), read by
    /// variants with `init_am`.
    pub l0: [F; 3],
    /// Final angular momentum `l1`, read by variants with `end_am`.
    pub l1: [F; 3],
    /// Total duration `T > 0`.
    pub duration: F,
}

/// `alpha y + b`: a point (or vector) of the CoM curve, affine in `y`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AffinePoint<F> {
    /// Scalar coefficient of `y`.
    pub alpha: F,
    /// Constant part.
    pub b: [F; 3],
}

impl<F: Real> AffinePoint<F> {
    /// `0 y + 0`.
    pub const ZERO: Self = AffinePoint {
        alpha: F::ZERO,
        b: [F::ZERO; 3],
    };
}

/// `W y + s`: a 6-D wrench value, affine in `y`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AffineWrench<F> {
    /// `W` (6x3, row major).
    pub wy: [[F; 3]; 6],
    /// `s`.
    pub ws: [F; 6],
}

impl<F: Real> AffineWrench<F> {
    /// `0 y + 0`.
    pub const ZERO: Self = AffineWrench {
        wy: [[F::ZERO; 3]; 6],
        ws: [F::ZERO; 6],
    };
}

/// `y^T Q y + q^T y + r`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuadraticCost<F> {
    /// `Q` (symmetric).
    pub q_matrix: [[F; 3]; 3],
    /// `q`.
    pub q_vector: [F; 3],
    /// `r`.
    pub r: F,
}

/// Values that are affine in `y` and so can be combined linearly.
pub trait Affine<F: Real>: Copy {
    /// `self * k + other`.
    fn mul_add(self, k: F, other: Self) -> Self;

    /// `self * (1 - s) + other * s`, given `one_minus = 1 - s`: a de
    /// Casteljau step.
    #[inline]
    fn lerp(self, one_minus: F, other: Self, s: F) -> Self
    where
        Self: Default,
    {
        self.mul_add(one_minus, other.mul_add(s, Self::default()))
    }
}

impl<F: Real> Affine<F> for AffinePoint<F> {
    #[inline]
    fn mul_add(self, k: F, other: Self) -> Self {
        let mut b = other.b;
        for (o, s) in b.iter_mut().zip(self.b) {
            *o += s * k;
        }
        AffinePoint {
            alpha: self.alpha * k + other.alpha,
            b,
        }
    }
}

impl<F: Real> Affine<F> for AffineWrench<F> {
    #[inline]
    fn mul_add(self, k: F, other: Self) -> Self {
        let mut out = other;
        for (orow, srow) in out.wy.iter_mut().zip(self.wy) {
            for (o, s) in orow.iter_mut().zip(srow) {
                *o += s * k;
            }
        }
        for (o, s) in out.ws.iter_mut().zip(self.ws) {
            *o += s * k;
        }
        out
    }

    /// Entry by entry, without the zero the default adds (24 entries:
    /// the step is most of the cost of cutting a wrench curve into pieces).
    #[inline]
    fn lerp(self, one_minus: F, other: Self, s: F) -> Self {
        let mut out = self;
        for (orow, brow) in out.wy.iter_mut().zip(other.wy) {
            for (o, b) in orow.iter_mut().zip(brow) {
                *o = *o * one_minus + b * s;
            }
        }
        for (o, b) in out.ws.iter_mut().zip(other.ws) {
            *o = *o * one_minus + b * s;
        }
        out
    }
}

/// `W y + s` with `W = [a I; [v]x]` (so `W y = [a y; v x y]`): the form
/// every wrench control point of a curve with one free control point has.
/// With `c = alpha y + b` and `ddc = beta y + d`, the wrench `[m (ddc - g);
/// m c x (ddc - g)]` has force part `beta y` and torque part `(beta b -
/// alpha (d - g)) x y`. Ten numbers instead of twenty-four: the assembly
/// cuts pieces and forms rows from these.
///
/// With angular momentum (docs/MATH.md section 9) the torque part also
/// gains `dL/dt / m = (mu_i z + nu_i) / m`: `mu` holds `mu_i / m`, the
/// coefficient of the second free point `z`, and `s` the constant part.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WrenchForm<F> {
    /// `a`.
    pub a: F,
    /// `v`.
    pub v: [F; 3],
    /// `s`.
    pub s: [F; 6],
    /// The coefficient of `z` in the torque part (0 without angular momentum).
    pub mu: F,
}

impl<F: Real> WrenchForm<F> {
    /// `w` in this form, if its `W` is exactly `[a I; [v]x]`. The generated
    /// code builds every entry of that form from the same few values, and
    /// de Casteljau steps act entry by entry, so the form holds exactly,
    /// not to rounding, for every variant's points and pieces.
    pub fn of(w: &AffineWrench<F>) -> Option<Self> {
        let [f0, f1, f2, t0, t1, t2] = &w.wy;
        let (a, [vx, vy, vz]) = (f0[0], [t2[1], t0[2], t1[0]]);
        let zero = F::ZERO;
        let exact = *f0 == [a, zero, zero]
            && *f1 == [zero, a, zero]
            && *f2 == [zero, zero, a]
            && *t0 == [zero, -vz, vy]
            && *t1 == [vz, zero, -vx]
            && *t2 == [-vy, vx, zero];
        exact.then_some(WrenchForm {
            a,
            v: [vx, vy, vz],
            s: w.ws,
            mu: F::ZERO,
        })
    }
}

impl<F: Real> Affine<F> for WrenchForm<F> {
    #[inline]
    fn mul_add(self, k: F, other: Self) -> Self {
        let mut out = other;
        out.a += self.a * k;
        out.mu += self.mu * k;
        for (o, s) in out.v.iter_mut().zip(self.v) {
            *o += s * k;
        }
        for (o, s) in out.s.iter_mut().zip(self.s) {
            *o += s * k;
        }
        out
    }

    /// Entry by entry, as for [`AffineWrench`] (so a piece cut from the
    /// forms is the form of the piece cut from the wrench points).
    #[inline]
    fn lerp(self, one_minus: F, other: Self, s: F) -> Self {
        let step = |a: F, b: F| a * one_minus + b * s;
        let mut out = self;
        out.a = step(out.a, other.a);
        out.mu = step(out.mu, other.mu);
        for (o, b) in out.v.iter_mut().zip(other.v) {
            *o = step(*o, b);
        }
        for (o, b) in out.s.iter_mut().zip(other.s) {
            *o = step(*o, b);
        }
        out
    }
}

impl<F: Real> AffinePoint<F> {
    /// The point for a given free point `y`.
    #[inline]
    pub fn at(&self, y: &[F; 3]) -> [F; 3] {
        let mut p = self.b;
        for (p, y) in p.iter_mut().zip(y) {
            *p += self.alpha * *y;
        }
        p
    }
}

impl<F: Real> AffineWrench<F> {
    /// The wrench for a given free point `y`.
    #[inline]
    pub fn at(&self, y: &[F; 3]) -> [F; 6] {
        let mut w = self.ws;
        for (w, row) in w.iter_mut().zip(&self.wy) {
            *w += row[0] * y[0] + row[1] * y[1] + row[2] * y[2];
        }
        w
    }
}

impl<F: Real> QuadraticCost<F> {
    /// The cost for a given free point `y`.
    pub fn at(&self, y: &[F; 3]) -> F {
        let mut total = self.r;
        for ((row, q), yj) in self.q_matrix.iter().zip(&self.q_vector).zip(y) {
            let mut inner = *q;
            for (qjk, yk) in row.iter().zip(y) {
                inner += *qjk * *yk;
            }
            total += inner * *yj;
        }
        total
    }
}

/// A list of at most `CAP` values (control points or polynomial
/// coefficients) stored inline: no heap, `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Points<T, const CAP: usize> {
    len: usize,
    items: [T; CAP],
}

impl<T: Copy + Default, const CAP: usize> Points<T, CAP> {
    /// The values of `array`; `N > CAP` is a compile-time error.
    #[inline]
    pub fn from_array<const N: usize>(array: [T; N]) -> Self {
        const { assert!(N <= CAP, "more points than the buffer capacity") };
        let mut items = [T::default(); CAP];
        for (dst, src) in items.iter_mut().zip(array) {
            *dst = src;
        }
        Points { len: N, items }
    }

    /// The values, in order.
    #[inline]
    pub fn as_slice(&self) -> &[T] {
        self.items.get(..self.len).unwrap_or(&[])
    }

    /// The values, in order, to change in place.
    #[inline]
    pub fn as_mut_slice(&mut self) -> &mut [T] {
        self.items.get_mut(..self.len).unwrap_or(&mut [])
    }

    /// How many values there are.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Removes every value (the storage is kept).
    #[inline]
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Appends `value`; `false` (and nothing stored) when full. Generated
    /// code checks at compile time that its points fit.
    #[inline]
    pub fn push(&mut self, value: T) -> bool {
        match self.items.get_mut(self.len) {
            Some(slot) => {
                *slot = value;
                self.len += 1;
                true
            }
            None => false,
        }
    }

    /// Treats the values as Bezier control points on `s in [0, 1]` and
    /// evaluates the curve at `s` (de Casteljau: stable, no binomials), on
    /// a copy ([`Self::value_in_place`] without it).
    pub fn bezier_at<F: Real>(&self, s: F) -> T
    where
        T: Affine<F>,
    {
        let mut work = *self;
        work.value_in_place(s)
    }

    /// Control point `k` of the same Bezier curve written at `r` degrees
    /// more (degree elevation): `Q_k = sum_i C(d, i) C(r, k - i) / C(d + r, k) P_i`,
    /// a convex combination of the points, `k` from 0 to `d + r`. Computed
    /// one at a time, so an elevated curve needs no larger buffer.
    pub fn elevated_point<F: Real>(&self, r: usize, k: usize) -> T
    where
        T: Affine<F>,
    {
        let points = self.as_slice();
        let d = points.len().saturating_sub(1);
        let total = binomial::<F>(d + r, k);
        let lo = k.saturating_sub(r);
        points
            .iter()
            .enumerate()
            .take(k.min(d) + 1)
            .skip(lo)
            .fold(T::default(), |acc, (i, p)| {
                let weight = binomial::<F>(d, i) * binomial::<F>(r, k - i) / total;
                p.mul_add(weight, acc)
            })
    }

    /// Control points, on `[0, 1]` again, of the same Bezier curve restricted
    /// to `s in [from, to]` (two de Casteljau subdivisions; exact up to
    /// rounding, and the convex-hull property holds for the piece).
    pub fn segment<F: Real>(&self, from: F, to: F) -> Self
    where
        T: Affine<F>,
    {
        let mut out = *self;
        out.restrict(from, to);
        out
    }

    /// [`Self::segment`] in place: no copy of the points.
    pub fn restrict<F: Real>(&mut self, from: F, to: F)
    where
        T: Affine<F>,
    {
        // Cutting at an end (the first and last phases) changes nothing.
        if to != F::ONE {
            self.keep_left(to);
        }
        if to > F::ZERO && from != F::ZERO {
            self.keep_right(from / to);
        }
    }

    /// The curve's value at `s` by de Casteljau, in place (the points are
    /// left as those of the curve on `[0, s]`): [`Self::bezier_at`]
    /// without a copy of the points on the stack.
    pub fn value_in_place<F: Real>(&mut self, s: F) -> T
    where
        T: Affine<F>,
    {
        self.keep_left(s);
        self.as_slice().last().copied().unwrap_or_default()
    }

    /// The control points of the curve on `[0, s]`, in place: after step
    /// `k` of de Casteljau, point `i >= k` holds the level-`k` point `i - k`
    /// (updated from the top so that its left neighbour is still of level
    /// `k - 1`), and point `k` is final.
    fn keep_left<F: Real>(&mut self, s: F)
    where
        T: Affine<F>,
    {
        let one_minus = F::ONE - s;
        let n = self.len.min(CAP);
        for k in 1..n {
            for i in (k..n).rev() {
                if let Some([a, b]) = self.items.get_mut(i - 1..=i) {
                    *b = a.lerp(one_minus, *b, s);
                }
            }
        }
    }

    /// The control points of the curve on `[s, 1]`, in place: after step
    /// `k`, point `i < n - k` holds the level-`k` point `i`, and point
    /// `n - 1 - k` is final.
    fn keep_right<F: Real>(&mut self, s: F)
    where
        T: Affine<F>,
    {
        self.keep_right_recording(s, |_, _| {});
    }

    /// Splits the curve at `s` in one de Casteljau pass: `left` gets the
    /// control points of the curve on `[0, s]` (the first point of each
    /// level) and `self` keeps those on `[s, 1]`. Half the work of
    /// cutting both pieces from the curve.
    pub fn split_left_off<F: Real>(&mut self, s: F, left: &mut Self)
    where
        T: Affine<F>,
    {
        left.len = self.len;
        self.keep_right_recording(s, |k, point| {
            if let Some(slot) = left.items.get_mut(k) {
                *slot = point;
            }
        });
    }

    /// [`Self::keep_right`], handing `record` each level's first point
    /// with its level (from 0).
    #[inline(always)]
    fn keep_right_recording<F: Real>(&mut self, s: F, mut record: impl FnMut(usize, T))
    where
        T: Affine<F>,
    {
        let one_minus = F::ONE - s;
        let n = self.len.min(CAP);
        if let Some(first) = self.items.first() {
            record(0, *first);
        }
        for k in 1..n {
            for i in 0..n - k {
                if let Some([a, b]) = self.items.get_mut(i..=i + 1) {
                    *a = a.lerp(one_minus, *b, s);
                }
            }
            if let Some(first) = self.items.first() {
                record(k, *first);
            }
        }
    }

    /// `factor (P_{i+1} - P_i)`: with `factor = n / T`, the control points of
    /// the time derivative of a degree-`n` curve on `[0, T]`.
    pub fn differences<F: Real>(&self, factor: F) -> Self
    where
        T: Affine<F>,
    {
        let mut out = *self;
        out.len = self.len.saturating_sub(1);
        for i in 0..out.len {
            if let (Some(&a), Some(&b)) = (self.items.get(i), self.items.get(i + 1)) {
                if let Some(o) = out.items.get_mut(i) {
                    *o = b.mul_add(factor, a.mul_add(-factor, T::default()));
                }
            }
        }
        out
    }

    /// Treats the values as power-basis coefficients (constant first) and
    /// evaluates the polynomial at `s` (Horner).
    pub fn polynomial_at<F: Real>(&self, s: F) -> T
    where
        T: Affine<F>,
    {
        let mut coeffs = self.as_slice().iter().rev();
        let mut acc = coeffs.next().copied().unwrap_or_default();
        for c in coeffs {
            acc = acc.mul_add(s, *c);
        }
        acc
    }
}

impl<F: Real, const CAP: usize> Points<AffinePoint<F>, CAP> {
    /// No point (a constant).
    pub const EMPTY: Self = Points {
        len: 0,
        items: [AffinePoint::ZERO; CAP],
    };
}

impl<F: Real, const CAP: usize> Points<AffineWrench<F>, CAP> {
    /// No point (a constant).
    pub const EMPTY: Self = Points {
        len: 0,
        items: [AffineWrench::ZERO; CAP],
    };
}

impl<F: Real, const CAP: usize> Points<WrenchForm<F>, CAP> {
    /// No point (a constant).
    pub const EMPTY: Self = Points {
        len: 0,
        items: [WrenchForm {
            a: F::ZERO,
            v: [F::ZERO; 3],
            s: [F::ZERO; 6],
            mu: F::ZERO,
        }; CAP],
    };
}

impl<T: Copy + Default, const CAP: usize> core::ops::Deref for Points<T, CAP> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        self.as_slice()
    }
}

/// Capacity of a curve's control-point buffer.
pub const MAX_CURVE_POINTS: usize = MAX_DEGREE + 1;
/// Capacity of a wrench curve's control-point buffer.
pub const MAX_WRENCH_POINTS: usize = MAX_WRENCH_DEGREE + 1;

/// Control points (or power coefficients) of a CoM curve, affine in `y`.
pub type ControlPoints<F> = Points<AffinePoint<F>, MAX_CURVE_POINTS>;
/// Control points (or power coefficients) of a wrench curve, affine in `y`.
pub type WrenchPoints<F> = Points<AffineWrench<F>, MAX_WRENCH_POINTS>;
/// The control points of a wrench curve, each a [`WrenchForm`].
pub type WrenchForms<F> = Points<WrenchForm<F>, MAX_WRENCH_POINTS>;
/// Points `mu_i z + nu_i` of a curve written at the wrench degree (`dL/dt`).
pub type RatePoints<F> = Points<AffinePoint<F>, MAX_WRENCH_POINTS>;

/// Power-basis coefficients in `s = t / T` of the CoM curve and its time
/// derivatives (`dc/dt`, `d2c/dt2`, not `d/ds`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePolynomial<F> {
    /// `c(s)`.
    pub position: ControlPoints<F>,
    /// `dc/dt (s)`.
    pub velocity: ControlPoints<F>,
    /// `d2c/dt2 (s)`.
    pub acceleration: ControlPoints<F>,
}

impl<F: Real> CurvePolynomial<F> {
    /// No coefficient (a constant).
    pub const EMPTY: Self = CurvePolynomial {
        position: ControlPoints::EMPTY,
        velocity: ControlPoints::EMPTY,
        acceleration: ControlPoints::EMPTY,
    };

    /// `c` at `s = t / T`, affine in `y`.
    pub fn position_at(&self, s: F) -> AffinePoint<F> {
        self.position.polynomial_at(s)
    }
    /// `dc/dt` at `s = t / T`, affine in `y`.
    pub fn velocity_at(&self, s: F) -> AffinePoint<F> {
        self.velocity.polynomial_at(s)
    }
    /// `d2c/dt2` at `s = t / T`, affine in `y`.
    pub fn acceleration_at(&self, s: F) -> AffinePoint<F> {
        self.acceleration.polynomial_at(s)
    }
}

/// `C(n, k)` as a float (0 for `k > n`), by the multiplicative formula:
/// exact for the small degrees of a curve.
fn binomial<F: Real>(n: usize, k: usize) -> F {
    if k > n {
        return F::ZERO;
    }
    let k = k.min(n - k);
    (0..k).fold(F::ONE, |c, j| {
        c * F::from_usize(n - j) / F::from_usize(j + 1)
    })
}
