//! The typed model of the derivation output (`croc-kernel/curves.json`) and
//! its validation.
//!
//! Loading never stops at the first problem: every error is collected with
//! the path of the offending value (`variants[3].wrench_points.wy[2][1][0]`)
//! so a broken derivation is fixed in one round.

use std::collections::{HashMap, HashSet};
use std::fmt;

use serde::Deserialize;

use crate::expr::{Expr, OpCount};

/// The derivation output format this crate reads.
pub const FORMAT_VERSION: u32 = 1;

/// A boundary constraint on the CoM curve (docs/MATH.md section 4). The
/// one list of them: the kernel's `Constraint` type is emitted from it
/// ([`crate::emit::constraint_type`]), and the derivation's names are read
/// against it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Constraint {
    /// `c(0) = c0`
    InitPos,
    /// `dc(0) = dc0`
    InitVel,
    /// `ddc(0) = ddc0`
    InitAcc,
    /// `c(T) = c1`
    EndPos,
    /// `dc(T) = dc1`
    EndVel,
    /// `ddc(T) = ddc1`
    EndAcc,
    /// `dddc(0) = dddc0`
    InitJerk,
    /// `dddc(T) = dddc1`
    EndJerk,
    /// `L(0) = l0`: the angular momentum about the CoM (section 9).
    InitAm,
    /// `L(T) = l1`.
    EndAm,
}

impl Constraint {
    /// Every constraint, in the order of the kernel's bit flags.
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

    /// The name used in the derivation and in scenario files.
    pub fn name(self) -> &'static str {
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

    /// The kernel's `Constraint` variant name.
    pub fn rust_name(self) -> &'static str {
        match self {
            Constraint::InitPos => "InitPos",
            Constraint::InitVel => "InitVel",
            Constraint::InitAcc => "InitAcc",
            Constraint::EndPos => "EndPos",
            Constraint::EndVel => "EndVel",
            Constraint::EndAcc => "EndAcc",
            Constraint::InitJerk => "InitJerk",
            Constraint::EndJerk => "EndJerk",
            Constraint::InitAm => "InitAm",
            Constraint::EndAm => "EndAm",
        }
    }

    /// The boundary quantity it fixes, as variant names spell it (`dc0`).
    pub fn symbol(self) -> &'static str {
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

    /// What it says, as the kernel's documentation of the variant.
    pub fn doc(self) -> &'static str {
        match self {
            Constraint::InitPos => "`c(0) = c0`",
            Constraint::InitVel => "`dc(0) = dc0`",
            Constraint::InitAcc => "`ddc(0) = ddc0`",
            Constraint::EndPos => "`c(T) = c1`",
            Constraint::EndVel => "`dc(T) = dc1`",
            Constraint::EndAcc => "`ddc(T) = ddc1`",
            Constraint::InitJerk => "`dddc(0) = dddc0`",
            Constraint::EndJerk => "`dddc(T) = dddc1`",
            Constraint::InitAm => {
                "`L(0) = l0`: the angular momentum about the CoM starts at `l0` \
                 (docs/MATH.md section 9). Comes with [`Constraint::EndAm`]."
            }
            Constraint::EndAm => "`L(T) = l1`.",
        }
    }

    fn from_name(name: &str) -> Option<Constraint> {
        Constraint::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// The whole derivation output, validated.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The sympy version that produced it.
    pub sympy: String,
    /// Every variant, in file order.
    pub variants: Vec<Variant>,
}

impl Derivation {
    /// The variant called `name`.
    pub fn variant(&self, name: &str) -> Option<&Variant> {
        self.variants.iter().find(|v| v.name == name)
    }

    /// The largest curve degree over all variants (sizes the kernel's buffers).
    pub fn max_degree(&self) -> usize {
        self.variants.iter().map(|v| v.degree).max().unwrap_or(0)
    }

    /// The largest wrench-curve degree over all variants.
    pub fn max_wrench_degree(&self) -> usize {
        self.variants
            .iter()
            .map(|v| v.wrench_degree)
            .max()
            .unwrap_or(0)
    }
}

/// One constraint variant: a curve with one free control point.
#[derive(Clone, Debug)]
pub struct Variant {
    /// Canonical name, e.g. `c0_dc0_ddc0_ddc1_dc1_c1`.
    pub name: String,
    /// Its boundary constraints.
    pub constraints: Vec<Constraint>,
    /// Degree `n` of the CoM curve.
    pub degree: usize,
    /// Index of the free control point `y` (`n` when the end point is free).
    pub free_index: usize,
    /// Degree of the wrench curve.
    pub wrench_degree: usize,
    /// `P_i = alpha_i y + b_i`, `i = 0..=n`.
    pub control_points: Function<Vec<AffinePoint>>,
    /// Bezier control points `w_i = W_i y + s_i` of the wrench curve.
    pub wrench_points: Function<Vec<AffineWrench>>,
    /// Power-basis coefficients (in `s = t/T`) of the wrench curve.
    pub wrench_polynomial: Function<Vec<AffineWrench>>,
    /// Power-basis coefficients of `c`, `dc/dt`, `d2c/dt2`.
    pub curve_polynomial: Function<CurvePolynomial>,
    /// `integral_0^T |ddc|^2 dt = y^T Q y + q^T y + r`.
    pub acceleration_cost: Function<QuadraticCost>,
    /// The angular momentum's functions, for a variant with `init_am` and
    /// `end_am` (none otherwise).
    pub angular: Option<Angular>,
}

/// The angular momentum `L` about the CoM of a variant that has it: a
/// degree-2 Bezier curve `l0, z, l1` with a free point `z` (docs/MATH.md
/// section 9).
#[derive(Clone, Debug)]
pub struct Angular {
    /// Control points `L_i = alpha_i z + b_i`.
    pub points: Function<Vec<AffinePoint>>,
    /// Bezier points `mu_i z + nu_i` of `dL/dt` at the wrench degree.
    pub rate_points: Function<Vec<AffinePoint>>,
    /// `integral_0^T |dL/dt|^2 dt = z^T Q z + q^T z + r`.
    pub cost: Function<QuadraticCost>,
}

/// The kinds of generated function, each with its inputs and outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FunctionKind {
    /// See [`Variant::control_points`].
    ControlPoints,
    /// See [`Variant::wrench_points`].
    WrenchPoints,
    /// See [`Variant::wrench_polynomial`].
    WrenchPolynomial,
    /// See [`Variant::curve_polynomial`].
    CurvePolynomial,
    /// See [`Variant::acceleration_cost`].
    AccelerationCost,
    /// See [`Angular::points`].
    AngularPoints,
    /// See [`Angular::rate_points`].
    AngularRatePoints,
    /// See [`Angular::cost`].
    AngularCost,
}

impl FunctionKind {
    /// Every kind, in emission order.
    pub const ALL: [FunctionKind; 8] = [
        FunctionKind::ControlPoints,
        FunctionKind::WrenchPoints,
        FunctionKind::WrenchPolynomial,
        FunctionKind::CurvePolynomial,
        FunctionKind::AccelerationCost,
        FunctionKind::AngularPoints,
        FunctionKind::AngularRatePoints,
        FunctionKind::AngularCost,
    ];

    /// The key in the derivation output, also the Rust function name.
    pub fn name(self) -> &'static str {
        match self {
            FunctionKind::ControlPoints => "control_points",
            FunctionKind::WrenchPoints => "wrench_points",
            FunctionKind::WrenchPolynomial => "wrench_polynomial",
            FunctionKind::CurvePolynomial => "curve_polynomial",
            FunctionKind::AccelerationCost => "acceleration_cost",
            FunctionKind::AngularPoints => "angular_points",
            FunctionKind::AngularRatePoints => "angular_rate_points",
            FunctionKind::AngularCost => "angular_cost",
        }
    }

    /// Whether the function reads gravity (only the wrench does).
    pub fn reads_gravity(self) -> bool {
        matches!(
            self,
            FunctionKind::WrenchPoints | FunctionKind::WrenchPolynomial
        )
    }
}

/// Straight-line code: temporaries in order, then the outputs.
#[derive(Clone, Debug)]
pub struct Function<O> {
    /// `(name, value)`; a value reads inputs and earlier temporaries only.
    pub temporaries: Vec<(String, Expr)>,
    /// The outputs, reading inputs and temporaries.
    pub outputs: O,
}

impl<O> Function<O> {
    /// The temporaries' values in `f64`, in order, for inputs given by
    /// `input` (`c0x`, `T`, ...): a lookup [`Expr::eval`] then reads the
    /// outputs with. `None` when an expression reads an unknown symbol.
    pub fn eval_temporaries(
        &self,
        input: &dyn Fn(&str) -> Option<f64>,
    ) -> Option<HashMap<String, f64>> {
        let mut values = HashMap::new();
        for (name, e) in &self.temporaries {
            let v = e.eval(&|s| values.get(s).copied().or_else(|| input(s)))?;
            values.insert(name.clone(), v);
        }
        Some(values)
    }
}

impl<O: Outputs> Function<O> {
    /// Floating-point operations of the function as emitted.
    pub fn op_count(&self) -> OpCount {
        let mut ops = OpCount::default();
        for (_, e) in &self.temporaries {
            e.count_ops(&mut ops);
        }
        self.outputs.for_each_expr(&mut |e| e.count_ops(&mut ops));
        ops
    }
}

/// Anything holding output expressions.
pub trait Outputs {
    /// Visits every expression.
    fn for_each_expr(&self, f: &mut dyn FnMut(&Expr));
}

/// `alpha y + b` for a 3-vector, `alpha` scalar.
#[derive(Clone, Debug)]
pub struct AffinePoint {
    /// Scalar coefficient of `y`.
    pub alpha: Expr,
    /// Constant part.
    pub b: [Expr; 3],
}

/// `W y + s` for a 6-vector, `W` 6x3.
#[derive(Clone, Debug)]
pub struct AffineWrench {
    /// The 6x3 matrix `W_i` (row major).
    pub wy: [[Expr; 3]; 6],
    /// The 6-vector `s_i`.
    pub ws: [Expr; 6],
}

/// Power-basis coefficients of the curve and its time derivatives.
#[derive(Clone, Debug)]
pub struct CurvePolynomial {
    /// `c(s)`, `n + 1` coefficients.
    pub position: Vec<AffinePoint>,
    /// `dc/dt(s)`, `max(n, 1)` coefficients.
    pub velocity: Vec<AffinePoint>,
    /// `d2c/dt2(s)`, `max(n - 1, 1)` coefficients.
    pub acceleration: Vec<AffinePoint>,
}

/// `y^T Q y + q^T y + r`.
#[derive(Clone, Debug)]
pub struct QuadraticCost {
    /// The 3x3 matrix `Q`.
    pub q_matrix: [[Expr; 3]; 3],
    /// The 3-vector `q`.
    pub q_vector: [Expr; 3],
    /// The constant `r`.
    pub r: Expr,
}

impl Outputs for AffinePoint {
    fn for_each_expr(&self, f: &mut dyn FnMut(&Expr)) {
        f(&self.alpha);
        self.b.iter().for_each(&mut *f);
    }
}

impl Outputs for AffineWrench {
    fn for_each_expr(&self, f: &mut dyn FnMut(&Expr)) {
        self.wy.iter().flatten().for_each(&mut *f);
        self.ws.iter().for_each(&mut *f);
    }
}

impl<T: Outputs> Outputs for Vec<T> {
    fn for_each_expr(&self, f: &mut dyn FnMut(&Expr)) {
        self.iter().for_each(|x| x.for_each_expr(f));
    }
}

impl Outputs for CurvePolynomial {
    fn for_each_expr(&self, f: &mut dyn FnMut(&Expr)) {
        self.position.for_each_expr(f);
        self.velocity.for_each_expr(f);
        self.acceleration.for_each_expr(f);
    }
}

impl Outputs for QuadraticCost {
    fn for_each_expr(&self, f: &mut dyn FnMut(&Expr)) {
        self.q_matrix.iter().flatten().for_each(&mut *f);
        self.q_vector.iter().for_each(&mut *f);
        f(&self.r);
    }
}

/// The boundary vectors the kernel's `BoundaryConditions` holds, in order.
pub const BOUNDARY_VECTORS: [&str; 10] = [
    "c0", "dc0", "ddc0", "dddc0", "c1", "dc1", "ddc1", "dddc1", "l0", "l1",
];
/// The gravity vector, an argument of the wrench functions.
pub const GRAVITY: &str = "g";
/// The total duration `T`, `BoundaryConditions::duration` in the kernel.
pub const DURATION: &str = "T";
/// Axis suffixes of vector components (`c0x`, `c0y`, `c0z`).
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// What an input symbol stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// Component `axis` of a boundary vector.
    Boundary {
        /// `c0`, `dc0`, ... (a [`BOUNDARY_VECTORS`] entry).
        vector: &'static str,
        /// 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// Component `axis` of gravity.
    Gravity {
        /// 0, 1, 2 for x, y, z.
        axis: usize,
    },
    /// The duration `T`.
    Duration,
}

/// Resolves an input symbol name (`dc0y`, `gz`, `T`).
pub fn input_symbol(name: &str) -> Option<Input> {
    if name == DURATION {
        return Some(Input::Duration);
    }
    let (stem, axis) = name.split_at(name.len().checked_sub(1)?);
    let axis = AXES.iter().position(|a| *a == axis)?;
    if stem == GRAVITY {
        return Some(Input::Gravity { axis });
    }
    BOUNDARY_VECTORS
        .iter()
        .find(|v| **v == stem)
        .map(|vector| Input::Boundary { vector, axis })
}

/// Every problem found while loading, each with where it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    /// `(path, message)` pairs in file order.
    pub problems: Vec<(String, String)>,
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "invalid derivation output ({} problem{}):",
            self.problems.len(),
            if self.problems.len() == 1 { "" } else { "s" }
        )?;
        for (path, message) in &self.problems {
            writeln!(f, "  {path}: {message}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ModelError {}

/// Parses and validates the derivation output.
pub fn load(json: &str) -> Result<Derivation, ModelError> {
    let raw: raw::Derivation = serde_json::from_str(json).map_err(|e| ModelError {
        problems: vec![("<json>".into(), e.to_string())],
    })?;
    let mut cx = Checker::default();
    if raw.format != FORMAT_VERSION {
        cx.problem(
            "format",
            format!(
                "format {} is not the supported {FORMAT_VERSION}: regenerate with this version of derivate.py",
                raw.format
            ),
        );
    }
    check_inputs(&mut cx, &raw.inputs);
    let mut seen = HashSet::new();
    let mut variants = Vec::new();
    for (i, rv) in raw.variants.iter().enumerate() {
        let path = format!("variants[{i}] ({})", rv.name);
        if !seen.insert(rv.name.clone()) {
            cx.problem(&path, "duplicate variant name".into());
        }
        if let Some(v) = variant(&mut cx, &path, rv) {
            variants.push(v);
        }
    }
    if raw.variants.is_empty() {
        cx.problem("variants", "no variant".into());
    }
    if cx.problems.is_empty() {
        Ok(Derivation {
            sympy: raw.sympy,
            variants,
        })
    } else {
        Err(ModelError {
            problems: cx.problems,
        })
    }
}

#[derive(Default)]
struct Checker {
    problems: Vec<(String, String)>,
}

impl Checker {
    fn problem(&mut self, path: &str, message: String) {
        self.problems.push((path.to_string(), message));
    }
}

fn check_inputs(cx: &mut Checker, inputs: &raw::Inputs) {
    let mut expected: Vec<&str> = BOUNDARY_VECTORS.to_vec();
    expected.push(GRAVITY);
    if inputs.vectors != expected {
        cx.problem(
            "inputs.vectors",
            format!("expected {expected:?}, found {:?}", inputs.vectors),
        );
    }
    if inputs.axes != AXES {
        cx.problem(
            "inputs.axes",
            format!("expected {AXES:?}, found {:?}", inputs.axes),
        );
    }
    if inputs.scalars != [DURATION] {
        cx.problem(
            "inputs.scalars",
            format!("expected [\"{DURATION}\"], found {:?}", inputs.scalars),
        );
    }
}

fn variant(cx: &mut Checker, path: &str, rv: &raw::Variant) -> Option<Variant> {
    let before = cx.problems.len();
    if rv.name.is_empty()
        || !rv
            .name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
    {
        cx.problem(
            &format!("{path}.name"),
            "a variant name is lower-case letters, digits and '_'".into(),
        );
    }
    let mut constraints = Vec::new();
    for (j, name) in rv.constraints.iter().enumerate() {
        match Constraint::from_name(name) {
            Some(c) if constraints.contains(&c) => cx.problem(
                &format!("{path}.constraints[{j}]"),
                format!("`{name}` listed twice"),
            ),
            Some(c) => constraints.push(c),
            None => cx.problem(
                &format!("{path}.constraints[{j}]"),
                format!(
                    "unknown constraint `{name}` (known: {})",
                    Constraint::ALL.map(Constraint::name).join(", ")
                ),
            ),
        }
    }
    let n = rv.degree;
    if n == 0 {
        cx.problem(
            &format!("{path}.degree"),
            "degree must be at least 1".into(),
        );
    }
    if rv.free_index > n {
        cx.problem(
            &format!("{path}.free_index"),
            format!("free point {} beyond degree {n}", rv.free_index),
        );
    }
    let expected_wrench = (2 * n).saturating_sub(3).max(n);
    if rv.wrench_degree != expected_wrench {
        cx.problem(
            &format!("{path}.wrench_degree"),
            format!(
                "{} but a degree-{n} curve has a degree-{expected_wrench} wrench",
                rv.wrench_degree
            ),
        );
    }
    let f = &rv.functions;
    let fp = |kind: FunctionKind| format!("{path}.{}", kind.name());
    let d = rv.wrench_degree;
    let control_points = function(
        cx,
        &fp(FunctionKind::ControlPoints),
        FunctionKind::ControlPoints,
        &f.control_points,
        |cx, p, o| affine_points(cx, p, &o.alpha, &o.b, n + 1),
    );
    let wrench_points = function(
        cx,
        &fp(FunctionKind::WrenchPoints),
        FunctionKind::WrenchPoints,
        &f.wrench_points,
        |cx, p, o| affine_wrenches(cx, p, o, d + 1),
    );
    let wrench_polynomial = function(
        cx,
        &fp(FunctionKind::WrenchPolynomial),
        FunctionKind::WrenchPolynomial,
        &f.wrench_polynomial,
        |cx, p, o| affine_wrenches(cx, p, o, d + 1),
    );
    let curve_polynomial = function(
        cx,
        &fp(FunctionKind::CurvePolynomial),
        FunctionKind::CurvePolynomial,
        &f.curve_polynomial,
        |cx, p, o| {
            let position = affine_points(
                cx,
                &format!("{p}.position"),
                &o.position.alpha,
                &o.position.b,
                n + 1,
            );
            let velocity = affine_points(
                cx,
                &format!("{p}.velocity"),
                &o.velocity.alpha,
                &o.velocity.b,
                n.max(1),
            );
            let acceleration = affine_points(
                cx,
                &format!("{p}.acceleration"),
                &o.acceleration.alpha,
                &o.acceleration.b,
                n.saturating_sub(1).max(1),
            );
            Some(CurvePolynomial {
                position: position?,
                velocity: velocity?,
                acceleration: acceleration?,
            })
        },
    );
    let acceleration_cost = function(
        cx,
        &fp(FunctionKind::AccelerationCost),
        FunctionKind::AccelerationCost,
        &f.acceleration_cost,
        quadratic_cost,
    );
    let angular = angular(cx, path, rv, &constraints, d);
    if cx.problems.len() != before {
        return None;
    }
    Some(Variant {
        name: rv.name.clone(),
        constraints,
        degree: n,
        free_index: rv.free_index,
        wrench_degree: d,
        control_points: control_points?,
        wrench_points: wrench_points?,
        wrench_polynomial: wrench_polynomial?,
        curve_polynomial: curve_polynomial?,
        acceleration_cost: acceleration_cost?,
        angular: angular?,
    })
}

/// The angular functions: present exactly when the variant has both
/// `init_am` and `end_am`. `Some(None)`: none, as it should be.
fn angular(
    cx: &mut Checker,
    path: &str,
    rv: &raw::Variant,
    constraints: &[Constraint],
    wrench_degree: usize,
) -> Option<Option<Angular>> {
    let has = |c| constraints.contains(&c);
    let f = &rv.functions;
    let fp = |kind: FunctionKind| format!("{path}.{}", kind.name());
    if has(Constraint::InitAm) != has(Constraint::EndAm) {
        cx.problem(
            &format!("{path}.constraints"),
            "init_am and end_am come together (L(0) and L(T) given, one free point)".into(),
        );
        return None;
    }
    let wanted = has(Constraint::InitAm);
    let given = [
        (FunctionKind::AngularPoints, f.angular_points.is_some()),
        (
            FunctionKind::AngularRatePoints,
            f.angular_rate_points.is_some(),
        ),
        (FunctionKind::AngularCost, f.angular_cost.is_some()),
    ];
    let before = cx.problems.len();
    for (kind, present) in given.into_iter().filter(|(_, p)| *p != wanted) {
        let why = if present {
            "given for a variant without init_am and end_am"
        } else {
            "missing: the variant has init_am and end_am"
        };
        cx.problem(&fp(kind), why.into());
    }
    if cx.problems.len() != before {
        return None;
    }
    let (Some(points), Some(rate_points), Some(cost)) =
        (&f.angular_points, &f.angular_rate_points, &f.angular_cost)
    else {
        return Some(None);
    };
    let points = function(
        cx,
        &fp(FunctionKind::AngularPoints),
        FunctionKind::AngularPoints,
        points,
        |cx, p, o| affine_points(cx, p, &o.alpha, &o.b, 3),
    );
    let rate_points = function(
        cx,
        &fp(FunctionKind::AngularRatePoints),
        FunctionKind::AngularRatePoints,
        rate_points,
        |cx, p, o| affine_points(cx, p, &o.alpha, &o.b, wrench_degree + 1),
    );
    let cost = function(
        cx,
        &fp(FunctionKind::AngularCost),
        FunctionKind::AngularCost,
        cost,
        quadratic_cost,
    );
    Some(Some(Angular {
        points: points?,
        rate_points: rate_points?,
        cost: cost?,
    }))
}

fn quadratic_cost(cx: &mut Checker, p: &str, o: &raw::Cost) -> Option<QuadraticCost> {
    let q_matrix = matrix::<3, 3>(cx, &format!("{p}.q_matrix"), &o.q_matrix);
    let q_vector = array::<3>(cx, &format!("{p}.q_vector"), &o.q_vector);
    let r = expr(cx, &format!("{p}.r"), &o.r);
    Some(QuadraticCost {
        q_matrix: q_matrix?,
        q_vector: q_vector?,
        r: r?,
    })
}

/// Validates one function: expressions parse, every symbol is an input the
/// function may read or an earlier temporary, temporaries are defined once.
fn function<R, O: Outputs>(
    cx: &mut Checker,
    path: &str,
    kind: FunctionKind,
    raw: &raw::Function<R>,
    outputs: impl FnOnce(&mut Checker, &str, &R) -> Option<O>,
) -> Option<Function<O>> {
    let before = cx.problems.len();
    let mut defined: HashMap<&str, usize> = HashMap::new();
    let mut temporaries = Vec::new();
    for (i, (name, text)) in raw.temporaries.iter().enumerate() {
        let tpath = format!("{path}.temporaries[{i}] ({name})");
        let valid_ident = name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !valid_ident {
            cx.problem(&tpath, "a temporary name is a lower-case identifier".into());
        } else if input_symbol(name).is_some() {
            cx.problem(&tpath, "a temporary cannot shadow an input".into());
        } else if defined.contains_key(name.as_str()) {
            cx.problem(&tpath, "temporary defined twice".into());
        }
        if let Some(e) = expr(cx, &tpath, text) {
            check_symbols(cx, &tpath, kind, &e, &defined);
            temporaries.push((name.clone(), e));
        }
        defined.insert(name, i);
    }
    let outputs = outputs(cx, &format!("{path}.outputs"), &raw.outputs);
    if let Some(o) = &outputs {
        let mut unknown = Vec::new();
        o.for_each_expr(&mut |e| {
            for s in e.symbols() {
                if !symbol_visible(kind, s, &defined) && !unknown.iter().any(|u: &String| u == s) {
                    unknown.push(s.to_string());
                }
            }
        });
        for s in unknown {
            cx.problem(&format!("{path}.outputs"), unknown_symbol_message(kind, &s));
        }
    }
    if cx.problems.len() != before {
        return None;
    }
    Some(Function {
        temporaries,
        outputs: outputs?,
    })
}

fn symbol_visible(kind: FunctionKind, name: &str, defined: &HashMap<&str, usize>) -> bool {
    match input_symbol(name) {
        Some(Input::Gravity { .. }) => kind.reads_gravity(),
        Some(_) => true,
        None => defined.contains_key(name),
    }
}

fn unknown_symbol_message(kind: FunctionKind, name: &str) -> String {
    match input_symbol(name) {
        Some(Input::Gravity { .. }) => format!("`{name}`: {} does not take gravity", kind.name()),
        _ => format!("unknown symbol `{name}` (not an input, not an earlier temporary)"),
    }
}

fn check_symbols(
    cx: &mut Checker,
    path: &str,
    kind: FunctionKind,
    e: &Expr,
    defined: &HashMap<&str, usize>,
) {
    for s in e.symbols() {
        if !symbol_visible(kind, s, defined) {
            cx.problem(path, unknown_symbol_message(kind, s));
        }
    }
}

fn expr(cx: &mut Checker, path: &str, text: &str) -> Option<Expr> {
    match Expr::parse(text) {
        Ok(e) => {
            let mut finite = true;
            visit_numbers(&e, &mut |r| finite &= r.to_f64().is_finite());
            if !finite {
                cx.problem(path, format!("constant in `{text}` does not fit a float"));
                return None;
            }
            Some(e)
        }
        Err(err) => {
            cx.problem(path, err.0);
            None
        }
    }
}

fn visit_numbers(e: &Expr, f: &mut impl FnMut(crate::expr::Rational)) {
    match e {
        Expr::Number(r) => f(*r),
        Expr::Symbol(_) => {}
        Expr::Neg(x) | Expr::Powi(x, _) => visit_numbers(x, f),
        Expr::Binary(_, l, r) => {
            visit_numbers(l, f);
            visit_numbers(r, f);
        }
    }
}

fn array<const N: usize>(cx: &mut Checker, path: &str, texts: &[String]) -> Option<[Expr; N]> {
    if texts.len() != N {
        cx.problem(path, format!("expected {N} entries, found {}", texts.len()));
        return None;
    }
    let parsed: Vec<Option<Expr>> = texts
        .iter()
        .enumerate()
        .map(|(i, t)| expr(cx, &format!("{path}[{i}]"), t))
        .collect();
    let parsed: Option<Vec<Expr>> = parsed.into_iter().collect();
    parsed?.try_into().ok()
}

fn matrix<const R: usize, const C: usize>(
    cx: &mut Checker,
    path: &str,
    rows: &[Vec<String>],
) -> Option<[[Expr; C]; R]> {
    if rows.len() != R {
        cx.problem(path, format!("expected {R} rows, found {}", rows.len()));
        return None;
    }
    let parsed: Vec<Option<[Expr; C]>> = rows
        .iter()
        .enumerate()
        .map(|(i, row)| array::<C>(cx, &format!("{path}[{i}]"), row))
        .collect();
    let parsed: Option<Vec<[Expr; C]>> = parsed.into_iter().collect();
    parsed?.try_into().ok()
}

fn affine_points(
    cx: &mut Checker,
    path: &str,
    alpha: &[String],
    b: &[Vec<String>],
    expected: usize,
) -> Option<Vec<AffinePoint>> {
    if alpha.len() != expected || b.len() != expected {
        cx.problem(
            path,
            format!(
                "expected {expected} points, found {} alpha and {} b",
                alpha.len(),
                b.len()
            ),
        );
        return None;
    }
    let points: Vec<Option<AffinePoint>> = alpha
        .iter()
        .zip(b)
        .enumerate()
        .map(|(i, (a, b))| {
            let alpha = expr(cx, &format!("{path}.alpha[{i}]"), a);
            let b = array::<3>(cx, &format!("{path}.b[{i}]"), b);
            Some(AffinePoint {
                alpha: alpha?,
                b: b?,
            })
        })
        .collect();
    points.into_iter().collect()
}

fn affine_wrenches(
    cx: &mut Checker,
    path: &str,
    raw: &raw::Wrench,
    expected: usize,
) -> Option<Vec<AffineWrench>> {
    if raw.wy.len() != expected || raw.ws.len() != expected {
        cx.problem(
            path,
            format!(
                "expected {expected} points, found {} wy and {} ws",
                raw.wy.len(),
                raw.ws.len()
            ),
        );
        return None;
    }
    let points: Vec<Option<AffineWrench>> = raw
        .wy
        .iter()
        .zip(&raw.ws)
        .enumerate()
        .map(|(i, (wy, ws))| {
            let wy = matrix::<6, 3>(cx, &format!("{path}.wy[{i}]"), wy);
            let ws = array::<6>(cx, &format!("{path}.ws[{i}]"), ws);
            Some(AffineWrench { wy: wy?, ws: ws? })
        })
        .collect();
    points.into_iter().collect()
}

/// The file as serde reads it, before validation.
mod raw {
    use super::Deserialize;

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Derivation {
        pub format: u32,
        #[allow(dead_code)]
        pub generated_by: String,
        pub sympy: String,
        pub inputs: Inputs,
        pub variants: Vec<Variant>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Inputs {
        pub vectors: Vec<String>,
        pub axes: Vec<String>,
        pub scalars: Vec<String>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Variant {
        pub name: String,
        pub constraints: Vec<String>,
        pub degree: usize,
        pub free_index: usize,
        pub wrench_degree: usize,
        pub functions: Functions,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Functions {
        pub control_points: Function<Points>,
        pub wrench_points: Function<Wrench>,
        pub wrench_polynomial: Function<Wrench>,
        pub curve_polynomial: Function<CurvePolynomial>,
        pub acceleration_cost: Function<Cost>,
        #[serde(default)]
        pub angular_points: Option<Function<Points>>,
        #[serde(default)]
        pub angular_rate_points: Option<Function<Points>>,
        #[serde(default)]
        pub angular_cost: Option<Function<Cost>>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Function<O> {
        pub temporaries: Vec<(String, String)>,
        pub outputs: O,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Points {
        pub alpha: Vec<String>,
        pub b: Vec<Vec<String>>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Wrench {
        pub wy: Vec<Vec<Vec<String>>>,
        pub ws: Vec<Vec<String>>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct CurvePolynomial {
        pub position: Points,
        pub velocity: Points,
        pub acceleration: Points,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Cost {
        pub q_matrix: Vec<Vec<String>>,
        pub q_vector: Vec<String>,
        pub r: String,
    }
}
