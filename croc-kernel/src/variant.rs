//! Constraint variants: what a variant is, the trait every generated variant
//! implements, and run-time lookup by name or constraint set.

use crate::curve::{
    BoundaryConditions, ControlPoints, CurvePolynomial, QuadraticCost, RatePoints, WrenchPoints,
};
use crate::real::Real;
use crate::variants::VariantId;

/// A boundary constraint on the CoM curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Constraint {
    /// `c(0) = c0`
    InitPos = 0,
    /// `dc(0) = dc0`
    InitVel = 1,
    /// `ddc(0) = ddc0`
    InitAcc = 2,
    /// `c(T) = c1`
    EndPos = 3,
    /// `dc(T) = dc1`
    EndVel = 4,
    /// `ddc(T) = ddc1`
    EndAcc = 5,
    /// `dddc(0) = dddc0`
    InitJerk = 6,
    /// `dddc(T) = dddc1`
    EndJerk = 7,
    /// `L(0) = l0`: the angular momentum about the CoM starts at `l0`
    /// (docs/MATH.md section 9). Comes with [`Constraint::EndAm`].
    InitAm = 8,
    /// `L(T) = l1`.
    EndAm = 9,
}

impl Constraint {
    /// Every constraint.
    pub const ALL: [Constraint; 10] = [
        Constraint::InitPos,
        Constraint::InitVel,
        Constraint::InitAcc,
        Constraint::EndPos,
        Constraint::EndVel,
        Constraint::EndAcc,
        Constraint::InitJerk,
        Constraint::EndJerk,
        Constraint::InitAm,
        Constraint::EndAm,
    ];

    /// The constraint's name (`init_pos`, ... as in scenario files).
    pub const fn name(self) -> &'static str {
        match self {
            Constraint::InitPos => "init_pos",
            Constraint::InitVel => "init_vel",
            Constraint::InitAcc => "init_acc",
            Constraint::EndPos => "end_pos",
            Constraint::EndVel => "end_vel",
            Constraint::EndAcc => "end_acc",
            Constraint::InitJerk => "init_jerk",
            Constraint::EndJerk => "end_jerk",
            Constraint::InitAm => "init_am",
            Constraint::EndAm => "end_am",
        }
    }

    /// The boundary quantity it fixes, as it appears in variant names (`dc0`).
    pub const fn symbol(self) -> &'static str {
        match self {
            Constraint::InitPos => "c0",
            Constraint::InitVel => "dc0",
            Constraint::InitAcc => "ddc0",
            Constraint::EndPos => "c1",
            Constraint::EndVel => "dc1",
            Constraint::EndAcc => "ddc1",
            Constraint::InitJerk => "dddc0",
            Constraint::EndJerk => "dddc1",
            Constraint::InitAm => "l0",
            Constraint::EndAm => "l1",
        }
    }

    /// The constraint called `name` (`init_vel`).
    pub fn from_name(name: &str) -> Option<Constraint> {
        Constraint::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// A set of [`Constraint`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ConstraintSet(u16);

impl ConstraintSet {
    /// No constraint.
    pub const EMPTY: ConstraintSet = ConstraintSet(0);

    /// This set plus `c`.
    pub const fn with(self, c: Constraint) -> ConstraintSet {
        ConstraintSet(self.0 | (1 << c as u16))
    }

    /// Whether `c` is in the set.
    pub const fn contains(self, c: Constraint) -> bool {
        self.0 & (1 << c as u16) != 0
    }

    /// The members, in [`Constraint::ALL`] order.
    pub fn iter(self) -> impl Iterator<Item = Constraint> {
        Constraint::ALL
            .into_iter()
            .filter(move |c| self.contains(*c))
    }

    /// How many constraints.
    pub const fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Parses a variant name (`c0_dc0_ddc1_dc1_c1`, parts in any order).
    pub fn from_variant_name(name: &str) -> Option<ConstraintSet> {
        let mut set = ConstraintSet::EMPTY;
        for part in name.split('_') {
            let c = Constraint::ALL.into_iter().find(|c| c.symbol() == part)?;
            if set.contains(c) {
                return None;
            }
            set = set.with(c);
        }
        Some(set)
    }
}

/// What a variant is: its name, constraints and degrees.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VariantInfo {
    /// Canonical name, e.g. `c0_dc0_ddc0_ddc1_dc1_c1`.
    pub name: &'static str,
    /// The boundary constraints the curve meets.
    pub constraints: ConstraintSet,
    /// Degree `n` of the CoM Bezier curve.
    pub degree: usize,
    /// Index of the free control point `y`; `degree` when the end point is free.
    pub free_index: usize,
    /// Degree of the wrench curve `w` (`max(2n - 3, n)`).
    pub wrench_degree: usize,
}

impl VariantInfo {
    /// Whether the end point is the free point (no `end_pos`: capturability).
    pub const fn free_end(&self) -> bool {
        !self.constraints.contains(Constraint::EndPos)
    }

    /// Whether the angular momentum about the CoM is part of the curve
    /// (`init_am` and `end_am`): then the wrench also depends on its free
    /// point `z`, and a problem has six unknowns (docs/MATH.md section 9).
    pub const fn angular_momentum(&self) -> bool {
        self.constraints.contains(Constraint::InitAm)
    }
}

/// One constraint variant. Every implementation is generated by
/// `croc_macros::curve_variants!` from the sympy derivation; none is written
/// by hand. All functions are straight-line code: no loops, no heap, no
/// panics, for `f32` and `f64` alike.
///
/// Curves are written into the caller's buffer (`*_into`): a wrench curve
/// is one or two kilobytes, and firmware keeps it in a workspace, not on the
/// stack. The by-value forms are for hosts.
pub trait CurveVariant {
    /// Name, constraints and degrees.
    const INFO: VariantInfo;

    /// Control points `P_i = alpha_i y + b_i` of the CoM curve on `[0, T]`.
    fn control_points_into<F: Real>(bc: &BoundaryConditions<F>, out: &mut ControlPoints<F>);

    /// Bezier control points `w_i = W_i y + s_i` of `w = [ddc; c x ddc + g x c]`.
    fn wrench_points_into<F: Real>(
        bc: &BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut WrenchPoints<F>,
    );

    /// Power-basis coefficients of `w(s)`, `s = t / T`, for sampled constraints.
    fn wrench_polynomial_into<F: Real>(
        bc: &BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut WrenchPoints<F>,
    );

    /// Power-basis coefficients of `c`, `dc/dt`, `d2c/dt2` in `s = t / T`.
    fn curve_polynomial_into<F: Real>(bc: &BoundaryConditions<F>, out: &mut CurvePolynomial<F>);

    /// `integral_0^T |ddc|^2 dt` as a quadratic form in `y`.
    fn acceleration_cost<F: Real>(bc: &BoundaryConditions<F>) -> QuadraticCost<F>;

    /// Control points `L_i = alpha_i z + b_i` of the angular momentum about
    /// the CoM (`l0`, `z`, `l1`); none for a variant without it.
    fn angular_points_into<F: Real>(bc: &BoundaryConditions<F>, out: &mut ControlPoints<F>) {
        let _ = bc;
        out.clear();
    }

    /// Bezier points `mu_i z + nu_i` of `dL/dt` at the wrench degree: what
    /// the torque part of wrench point `i` gains, divided by the mass. None
    /// for a variant without angular momentum.
    fn angular_rate_points_into<F: Real>(bc: &BoundaryConditions<F>, out: &mut RatePoints<F>) {
        let _ = bc;
        out.clear();
    }

    /// `integral_0^T |dL/dt|^2 dt` as a quadratic form in `z` (zero for a
    /// variant without angular momentum).
    fn angular_cost<F: Real>(bc: &BoundaryConditions<F>) -> QuadraticCost<F> {
        let _ = bc;
        QuadraticCost::default()
    }

    /// [`Self::angular_points_into`], returned by value.
    fn angular_points<F: Real>(bc: &BoundaryConditions<F>) -> ControlPoints<F> {
        let mut out = ControlPoints::EMPTY;
        Self::angular_points_into(bc, &mut out);
        out
    }

    /// [`Self::angular_rate_points_into`], returned by value.
    fn angular_rate_points<F: Real>(bc: &BoundaryConditions<F>) -> RatePoints<F> {
        let mut out = RatePoints::EMPTY;
        Self::angular_rate_points_into(bc, &mut out);
        out
    }

    /// [`Self::control_points_into`], returned by value.
    fn control_points<F: Real>(bc: &BoundaryConditions<F>) -> ControlPoints<F> {
        let mut out = ControlPoints::EMPTY;
        Self::control_points_into(bc, &mut out);
        out
    }

    /// [`Self::wrench_points_into`], returned by value.
    fn wrench_points<F: Real>(bc: &BoundaryConditions<F>, g: &[F; 3]) -> WrenchPoints<F> {
        let mut out = WrenchPoints::EMPTY;
        Self::wrench_points_into(bc, g, &mut out);
        out
    }

    /// [`Self::wrench_polynomial_into`], returned by value.
    fn wrench_polynomial<F: Real>(bc: &BoundaryConditions<F>, g: &[F; 3]) -> WrenchPoints<F> {
        let mut out = WrenchPoints::EMPTY;
        Self::wrench_polynomial_into(bc, g, &mut out);
        out
    }

    /// [`Self::curve_polynomial_into`], returned by value.
    fn curve_polynomial<F: Real>(bc: &BoundaryConditions<F>) -> CurvePolynomial<F> {
        let mut out = CurvePolynomial::EMPTY;
        Self::curve_polynomial_into(bc, &mut out);
        out
    }
}

/// The variant a problem uses, fixed at compile time or picked at run time.
///
/// Every generated type (`C0Dc0C1`, ...) is a `Variant` through its
/// [`CurveVariant`] implementation: a problem over one of them is
/// monomorphised, calls the generated code directly and links that variant
/// alone. [`VariantId`] (and the `VariantId` of any other
/// `curve_variants!` expansion) is a `Variant` too, dispatching at run time
/// over every variant it lists, all of which it links.
pub trait Variant: Copy {
    /// Name, constraints and degrees.
    fn info(self) -> VariantInfo;
    /// See [`CurveVariant::control_points_into`].
    fn control_points_into<F: Real>(self, bc: &BoundaryConditions<F>, out: &mut ControlPoints<F>);
    /// See [`CurveVariant::wrench_points_into`].
    fn wrench_points_into<F: Real>(
        self,
        bc: &BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut WrenchPoints<F>,
    );
    /// See [`CurveVariant::wrench_polynomial_into`].
    fn wrench_polynomial_into<F: Real>(
        self,
        bc: &BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut WrenchPoints<F>,
    );
    /// See [`CurveVariant::curve_polynomial_into`].
    fn curve_polynomial_into<F: Real>(
        self,
        bc: &BoundaryConditions<F>,
        out: &mut CurvePolynomial<F>,
    );
    /// See [`CurveVariant::acceleration_cost`].
    fn acceleration_cost<F: Real>(self, bc: &BoundaryConditions<F>) -> QuadraticCost<F>;
    /// See [`CurveVariant::angular_points_into`].
    fn angular_points_into<F: Real>(self, bc: &BoundaryConditions<F>, out: &mut ControlPoints<F>);
    /// See [`CurveVariant::angular_rate_points_into`].
    fn angular_rate_points_into<F: Real>(self, bc: &BoundaryConditions<F>, out: &mut RatePoints<F>);
    /// See [`CurveVariant::angular_cost`].
    fn angular_cost<F: Real>(self, bc: &BoundaryConditions<F>) -> QuadraticCost<F>;

    /// [`Self::angular_points_into`], returned by value.
    fn angular_points<F: Real>(self, bc: &BoundaryConditions<F>) -> ControlPoints<F> {
        let mut out = ControlPoints::EMPTY;
        self.angular_points_into(bc, &mut out);
        out
    }
    /// [`Self::angular_rate_points_into`], returned by value.
    fn angular_rate_points<F: Real>(self, bc: &BoundaryConditions<F>) -> RatePoints<F> {
        let mut out = RatePoints::EMPTY;
        self.angular_rate_points_into(bc, &mut out);
        out
    }

    /// [`Self::control_points_into`], returned by value.
    fn control_points<F: Real>(self, bc: &BoundaryConditions<F>) -> ControlPoints<F> {
        let mut out = ControlPoints::EMPTY;
        self.control_points_into(bc, &mut out);
        out
    }
    /// [`Self::wrench_points_into`], returned by value.
    fn wrench_points<F: Real>(self, bc: &BoundaryConditions<F>, g: &[F; 3]) -> WrenchPoints<F> {
        let mut out = WrenchPoints::EMPTY;
        self.wrench_points_into(bc, g, &mut out);
        out
    }
    /// [`Self::wrench_polynomial_into`], returned by value.
    fn wrench_polynomial<F: Real>(self, bc: &BoundaryConditions<F>, g: &[F; 3]) -> WrenchPoints<F> {
        let mut out = WrenchPoints::EMPTY;
        self.wrench_polynomial_into(bc, g, &mut out);
        out
    }
    /// [`Self::curve_polynomial_into`], returned by value.
    fn curve_polynomial<F: Real>(self, bc: &BoundaryConditions<F>) -> CurvePolynomial<F> {
        let mut out = CurvePolynomial::EMPTY;
        self.curve_polynomial_into(bc, &mut out);
        out
    }
}

impl<V: CurveVariant + Copy> Variant for V {
    #[inline]
    fn info(self) -> VariantInfo {
        V::INFO
    }
    #[inline]
    fn control_points_into<F: Real>(self, bc: &BoundaryConditions<F>, out: &mut ControlPoints<F>) {
        V::control_points_into(bc, out)
    }
    #[inline]
    fn wrench_points_into<F: Real>(
        self,
        bc: &BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut WrenchPoints<F>,
    ) {
        V::wrench_points_into(bc, g, out)
    }
    #[inline]
    fn wrench_polynomial_into<F: Real>(
        self,
        bc: &BoundaryConditions<F>,
        g: &[F; 3],
        out: &mut WrenchPoints<F>,
    ) {
        V::wrench_polynomial_into(bc, g, out)
    }
    #[inline]
    fn curve_polynomial_into<F: Real>(
        self,
        bc: &BoundaryConditions<F>,
        out: &mut CurvePolynomial<F>,
    ) {
        V::curve_polynomial_into(bc, out)
    }
    #[inline]
    fn acceleration_cost<F: Real>(self, bc: &BoundaryConditions<F>) -> QuadraticCost<F> {
        V::acceleration_cost(bc)
    }
    #[inline]
    fn angular_points_into<F: Real>(self, bc: &BoundaryConditions<F>, out: &mut ControlPoints<F>) {
        V::angular_points_into(bc, out)
    }
    #[inline]
    fn angular_rate_points_into<F: Real>(
        self,
        bc: &BoundaryConditions<F>,
        out: &mut RatePoints<F>,
    ) {
        V::angular_rate_points_into(bc, out)
    }
    #[inline]
    fn angular_cost<F: Real>(self, bc: &BoundaryConditions<F>) -> QuadraticCost<F> {
        V::angular_cost(bc)
    }
}

impl VariantId {
    /// The canonical name.
    pub const fn name(self) -> &'static str {
        self.info().name
    }

    /// The variant meeting exactly `constraints`, if one was generated.
    pub fn from_constraints(constraints: ConstraintSet) -> Option<VariantId> {
        VariantId::ALL
            .into_iter()
            .find(|v| v.info().constraints == constraints)
    }

    /// The variant called `name`; the parts may come in any order
    /// (`c0_dc0_c1_dc1` finds `c0_dc0_dc1_c1`).
    pub fn from_name(name: &str) -> Option<VariantId> {
        ConstraintSet::from_variant_name(name).and_then(VariantId::from_constraints)
    }
}
