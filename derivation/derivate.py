#!/usr/bin/env python3
"""Exact symbolic derivation of the CROC curve variants.

For every variant listed in ``variants.toml`` this script derives, with sympy
and exact rationals only:

* the degree ``n`` of the CoM Bezier curve and its control points
  ``P_i = alpha_i * y + b_i`` (one free point ``y``);
* the Bezier control points of the 6-D wrench curve
  ``w = [ddc ; c x ddc + g x c]`` as ``w_i = W_i y + s_i`` (degree
  ``max(2n - 3, n)``: ``2n - 3`` as in the paper for n >= 3, the ``g x c``
  term dominates for n <= 2);
* the power-basis (polynomial in ``s = t / T``) forms of ``c``, ``dc``,
  ``ddc`` and ``w``, for sampled (discretized) constraints;
* the exact cost ``integral_0^T |ddc|^2 dt = y^T Q y + q^T y + r``;
* for variants with ``init_am`` and ``end_am``, the angular momentum about the
  CoM, ``L``, a Bezier curve of degree 2 with points ``L0``, a free point
  ``z`` and ``L1`` (docs/MATH.md section 9): its control points, the Bezier
  points of ``dL/dt`` at the wrench degree as ``mu_i z + nu_i`` (what the
  torque rows add, divided by the mass) and the exact cost
  ``integral_0^T |dL/dt|^2 dt = z^T Q z + q^T z + r``.

Conventions are those of ``docs/MATH.md`` (sections 2 and 4).

The output, ``curves.json``, holds every expression after common-subexpression
elimination, printed in a small arithmetic grammar (integers, symbols,
``+ - * /``, unary minus, parentheses and ``powi(expr, k)``) that
``croc-codegen`` parses and turns into Rust. ``fixture.json`` holds random
exact inputs with the outputs sympy evaluates for them, so the generated Rust
can be checked against sympy itself.

Usage:
    derivate.py            rewrite croc-kernel/curves.json and fixture.json
    derivate.py --check    regenerate into a temporary place, diff, exit 1 if stale
    derivate.py --out DIR  write both files into DIR instead
    derivate.py --variants FILE   derive the variants listed in FILE
"""

from __future__ import annotations

import argparse
import difflib
import json
import os
import random
import sys
import tempfile
import tomllib
from fractions import Fraction
from pathlib import Path

# sympy's internal ordering can depend on string hashing; pin it so the output
# is byte-identical on every run.
if os.environ.get("PYTHONHASHSEED") != "0":
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, [sys.executable, *sys.argv])

HERE = Path(__file__).resolve().parent
REQUIREMENTS = HERE / "requirements.txt"
VARIANTS_FILE = HERE / "variants.toml"
OUTPUT_NAME = "curves.json"
FIXTURE_NAME = "fixture.json"
# The kernel expands curves.json at compile time, so it lives in the
# kernel's crate (packaged with it); the fixture is test data and stays here.
KERNEL_DIR = HERE.parent / "croc-kernel"
FORMAT_VERSION = 1


def pinned_sympy_version() -> str:
    for line in REQUIREMENTS.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("sympy=="):
            return line.split("==", 1)[1]
    raise SystemExit(f"{REQUIREMENTS}: no 'sympy==' pin found")


try:
    import sympy as sp
    from sympy.printing.precedence import PRECEDENCE
    from sympy.printing.str import StrPrinter
except ImportError:  # pragma: no cover - depends on the machine
    raise SystemExit(
        "derivate.py needs sympy: pip install -r derivation/requirements.txt "
        "(or run `cargo run -p croc-codegen-cli -- regenerate`, which provisions it)"
    )

if sp.__version__ != pinned_sympy_version():
    raise SystemExit(
        f"derivate.py: sympy {sp.__version__} is installed but {pinned_sympy_version()} "
        f"is pinned in {REQUIREMENTS.name}; other versions print different (equally "
        "correct) expressions. Install the pinned one: pip install -r derivation/requirements.txt"
    )

# --------------------------------------------------------------------------
# Variants
# --------------------------------------------------------------------------

INIT = ["init_pos", "init_vel", "init_acc", "init_jerk"]
END = ["end_pos", "end_vel", "end_acc", "end_jerk"]
# The angular momentum's boundary values: both or neither (section 9).
ANGULAR = ["init_am", "end_am"]
KNOWN = set(INIT + END + ANGULAR)
# The boundary vector each constraint fixes. Their order is the order of the
# kernel's BoundaryConditions fields and of the output's input vectors.
BOUNDARY = {"init_pos": "c0", "init_vel": "dc0", "init_acc": "ddc0", "init_jerk": "dddc0",
            "end_pos": "c1", "end_vel": "dc1", "end_acc": "ddc1", "end_jerk": "dddc1",
            "init_am": "l0", "end_am": "l1"}
# The derivative of c each constraint fixes (0 for the position).
ORDER = {"init_pos": 0, "init_vel": 1, "init_acc": 2, "init_jerk": 3,
         "end_pos": 0, "end_vel": 1, "end_acc": 2, "end_jerk": 3}
AXES = "xyz"


class Variant:
    """A set of boundary constraints and everything derived from it."""

    def __init__(self, constraints: list[str]):
        unknown = [c for c in constraints if c not in KNOWN]
        if unknown:
            raise ValueError(f"unknown constraint(s) {unknown}; known: {sorted(KNOWN)}")
        if len(set(constraints)) != len(constraints):
            raise ValueError(f"repeated constraint in {constraints}")
        self.constraints = [c for c in INIT + END + ANGULAR if c in constraints]
        # The constraints on the CoM curve (the others are on L).
        self.com = [c for c in INIT + END if c in constraints]
        angular = [c for c in ANGULAR if c in constraints]
        if angular not in ([], ANGULAR):
            raise ValueError(f"{constraints}: the angular momentum needs both init_am and end_am "
                             "(L(0) and L(T) given, one free point between)")
        self.angular = bool(angular)
        init = [c for c in INIT if c in constraints]
        if init != INIT[: len(init)] or not init:
            raise ValueError(
                f"{constraints}: the initial constraints must be a prefix of "
                "init_pos, init_vel, init_acc, init_jerk")
        if "end_jerk" in constraints and "end_acc" not in constraints:
            raise ValueError(f"{constraints}: end_jerk needs end_acc (the third difference "
                             "of the last points extends the second)")
        self.n_init = len(init)
        self.end_pos = "end_pos" in constraints
        self.end_derivs = [c for c in END[1:] if c in constraints]
        # Smallest degree leaving exactly one free control point.
        self.degree = self.n_init + len(self.end_derivs) + (1 if self.end_pos else 0)
        # A derivative of order k exists only on a curve of degree >= k.
        highest = max(ORDER[c] for c in self.com)
        if self.degree < highest:
            raise ValueError(f"{constraints}: a degree-{self.degree} curve has no derivative "
                             f"of order {highest}")
        # With END_POS the first point the start does not fix is free;
        # without it the end point itself is free.
        self.free_index = self.n_init if self.end_pos else self.degree
        self.wrench_degree = max(2 * self.degree - 3, self.degree)
        self.name = self._name()

    def _name(self) -> str:
        parts = [BOUNDARY[c] for c in INIT if c in self.constraints]
        if self.end_pos:
            # The field's naming: c0_dc0_ddc0_ddc1_dc1_c1 (end constraints outward in).
            parts += [BOUNDARY[c] for c in reversed(END) if c in self.constraints]
        else:
            parts += [BOUNDARY[c] for c in END if c in self.constraints]
        parts += [BOUNDARY[c] for c in ANGULAR if c in self.constraints]
        return "_".join(parts)

    def uses(self, vector: str) -> bool:
        return any(BOUNDARY[c] == vector for c in self.constraints)


def load_variants(path: Path) -> list[Variant]:
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SystemExit(f"{path}: {e}")
    variants = []
    for i, entry in enumerate(data.get("variant", [])):
        try:
            variants.append(Variant(list(entry["constraints"])))
        except (KeyError, TypeError):
            raise SystemExit(f"{path}: variant[{i}]: needs `constraints = [...]`")
        except ValueError as e:
            raise SystemExit(f"{path}: variant[{i}]: {e}")
    if not variants:
        raise SystemExit(f"{path}: no [[variant]] listed")
    names = [v.name for v in variants]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise SystemExit(f"{path}: duplicate variant(s) {dupes}")
    return variants


# --------------------------------------------------------------------------
# Symbols
# --------------------------------------------------------------------------

T = sp.Symbol("T", positive=True)
s = sp.Symbol("s")
scalar = {name: sp.Symbol(name) for name in BOUNDARY.values()}
y_scalar = sp.Symbol("y")


def vec(name: str) -> sp.Matrix:
    return sp.Matrix([sp.Symbol(f"{name}{a}") for a in AXES])


Y = vec("y")
G = vec("g")
BOUNDARY_VECS = {name: vec(name) for name in BOUNDARY.values()}


def bernstein(i: int, n: int, x):
    return sp.binomial(n, i) * x**i * (1 - x) ** (n - i)


def cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    return a.cross(b)


# --------------------------------------------------------------------------
# Derivation
# --------------------------------------------------------------------------


def scalar_control_points(v: Variant) -> list[sp.Expr]:
    """P_i = alpha_i y + b_i with the boundary vectors as scalar stand-ins.

    The boundary equations act on each axis alike, so solving them once with
    scalars gives every component."""
    n = v.degree
    P = sp.symbols(f"P0:{n + 1}")
    eqs = [sp.Eq(P[v.free_index], y_scalar)]
    # The k-th derivative at s = 0 is n!/(n-k)! / T^k times the k-th forward
    # difference of P0..Pk; at s = 1, of P(n-k)..Pn. Each constraint fixes
    # that difference (docs/MATH.md section 4).
    for name in v.com:
        k = ORDER[name]
        value = scalar[BOUNDARY[name]] * T**k / sp.ff(n, k)
        points = P[: k + 1] if name in INIT else P[n - k:]
        difference = sum((sp.binomial(k, j) * (-1) ** (k - j) * points[j] for j in range(k + 1)), sp.S.Zero)
        eqs.append(sp.Eq(difference, value))
    sol = sp.solve(eqs, P, dict=True)
    if len(sol) != 1 or len(sol[0]) != n + 1:
        raise SystemExit(f"{v.name}: boundary equations do not fix all control points but one")
    return [sp.expand(sol[0][p]) for p in P]


def affine_split(expr: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    alpha = sp.diff(expr, y_scalar)
    if alpha.free_symbols:
        raise SystemExit(f"alpha is not a constant: {alpha}")
    b = sp.expand(expr - alpha * y_scalar)
    return alpha, b


def to_vector(b_scalar: sp.Expr) -> sp.Matrix:
    """The vector b_i from its scalar stand-in (c0 -> (c0x, c0y, c0z), ...)."""
    return sp.Matrix([
        b_scalar.xreplace({scalar[name]: BOUNDARY_VECS[name][k] for name in scalar})
        for k in range(3)
    ])


class Curve:
    """The curve of one variant, with each constant part b_i as a symbol p_i.

    Working on the p_i keeps the wrench expressions short (they are quadratic
    in the p_i); the p_i definitions become the first temporaries of the
    generated functions."""

    def __init__(self, v: Variant):
        self.v = v
        n = v.degree
        pts = [affine_split(p) for p in scalar_control_points(v)]
        self.alpha = [a for a, _ in pts]
        self.b = [to_vector(b) for _, b in pts]
        # A b_i that is zero or a bare input needs no temporary.
        self.p = []
        self.p_defs = []
        for i, b in enumerate(self.b):
            if all(e == 0 or e.is_Symbol for e in b):
                self.p.append(b)
            else:
                sym = vec(f"p{i}")
                self.p.append(sym)
                self.p_defs += list(zip(sym, b))
        self.c = sp.zeros(3, 1)
        for i in range(n + 1):
            self.c += bernstein(i, n, s) * (self.alpha[i] * Y + self.p[i])
        self.c = self.c.applyfunc(sp.expand)
        self.dc = (sp.diff(self.c, s) / T).applyfunc(sp.expand)
        self.ddc = (sp.diff(self.c, s, 2) / T**2).applyfunc(sp.expand)
        self.dddc = (sp.diff(self.c, s, 3) / T**3).applyfunc(sp.expand)
        self.w = sp.Matrix.vstack(self.ddc, cross(self.c, self.ddc) + cross(G, self.c)).applyfunc(sp.expand)

    def substitute_p(self, expr: sp.Expr) -> sp.Expr:
        return expr.xreplace(dict(self.p_defs))

    def check_boundary(self) -> None:
        """The curve meets every boundary constraint of its variant, exactly."""
        v, sub = self.v, self.substitute_p
        derivatives = [self.c, self.dc, self.ddc, self.dddc]
        checks = {name: (derivatives[ORDER[name]], 0 if name in INIT else 1, BOUNDARY[name])
                  for name in INIT + END}
        for name in v.com:
            curve, s_val, vector = checks[name]
            diff = (curve.subs(s, s_val).applyfunc(sub) - BOUNDARY_VECS[vector]).applyfunc(sp.expand)
            if diff != sp.zeros(3, 1):
                raise SystemExit(f"{v.name}: {name} does not hold: {list(diff)}")
        if not v.end_pos:
            end = (self.c.subs(s, 1) - Y).applyfunc(sub).applyfunc(sp.expand)
            if end != sp.zeros(3, 1):
                raise SystemExit(f"{v.name}: the end point is not the free point")

    def wrench_affine(self):
        """W(s) (6x3) and s(s) (6) with w(s) = W(s) y + s(s), checked affine."""
        W = self.w.jacobian(Y).applyfunc(sp.expand)
        if any(e.has(*Y) for e in W):
            raise SystemExit(f"{self.v.name}: w is not affine in y")
        zero_y = {yk: 0 for yk in Y}
        S = self.w.xreplace(zero_y).applyfunc(sp.expand)
        return W, S


def power_coefficients(expr: sp.Expr, degree: int) -> list[sp.Expr]:
    """Coefficients of s^0 .. s^degree."""
    poly = sp.Poly(expr, s)
    if poly.degree() > degree:
        raise SystemExit(f"degree {poly.degree()} exceeds {degree}")
    coeffs = [sp.expand(poly.coeff_monomial(s**k)) for k in range(degree + 1)]
    return coeffs


def integrate_unit(expr: sp.Expr) -> sp.Expr:
    """integral_0^1 expr ds for an expression polynomial in s (term by term)."""
    poly = sp.Poly(expr, s)
    return sum((c / (k + 1) for (k,), c in poly.terms()), sp.S.Zero)


def bernstein_from_power(coeffs: list[sp.Expr]) -> list[sp.Expr]:
    """Bezier control points of the polynomial sum_k coeffs[k] s^k (degree d):
    b_i = sum_{k<=i} C(i,k)/C(d,k) a_k."""
    d = len(coeffs) - 1
    return [
        sp.expand(sum((sp.Rational(sp.binomial(i, k), sp.binomial(d, k)) * coeffs[k] for k in range(i + 1)), sp.S.Zero))
        for i in range(d + 1)
    ]


def check_bernstein(points: list[sp.Expr], expr: sp.Expr) -> None:
    d = len(points) - 1
    total = sum((bernstein(i, d, s) * points[i] for i in range(d + 1)), sp.S.Zero)
    if sp.expand(total - expr) != 0:
        raise SystemExit("Bernstein conversion is not exact")


# --------------------------------------------------------------------------
# Functions of one variant (each becomes one generated Rust function)
# --------------------------------------------------------------------------


def derive(v: Variant):
    """All generated functions of one variant, as {name: (outputs, p_defs)}.

    Outputs are nested lists of expressions in the input and p symbols."""
    curve = Curve(v)
    curve.check_boundary()
    n, d = v.degree, v.wrench_degree

    control_points = {
        "alpha": list(curve.alpha),
        "b": [list(b) for b in curve.b],
    }

    W, S = curve.wrench_affine()
    W_pow = [[power_coefficients(W[r, c], d) for c in range(3)] for r in range(6)]
    S_pow = [power_coefficients(S[r], d) for r in range(6)]
    W_bez = [[bernstein_from_power(W_pow[r][c]) for c in range(3)] for r in range(6)]
    S_bez = [bernstein_from_power(S_pow[r]) for r in range(6)]
    for r in range(6):
        check_bernstein(S_bez[r], S[r])
        for c in range(3):
            check_bernstein(W_bez[r][c], W[r, c])

    def per_point(table_w, table_s):
        return {
            "wy": [[[table_w[r][c][i] for c in range(3)] for r in range(6)] for i in range(d + 1)],
            "ws": [[table_s[r][i] for r in range(6)] for i in range(d + 1)],
        }

    def affine_poly(vector: sp.Matrix, degree: int):
        """Power coefficients of an affine-in-y vector curve alpha(s) y + b(s)."""
        alpha = power_coefficients(sp.diff(vector[0], Y[0]), degree)
        rest = vector - sp.diff(vector[0], Y[0]) * Y
        b = [power_coefficients(sp.expand(rest[k]), degree) for k in range(3)]
        return {"alpha": alpha, "b": [[b[k][i] for k in range(3)] for i in range(degree + 1)]}

    curve_polynomial = {
        "position": affine_poly(curve.c, n),
        "velocity": affine_poly(curve.dc, max(n - 1, 0)),
        "acceleration": affine_poly(curve.ddc, max(n - 2, 0)),
    }

    acceleration_cost, cost_defs = derive_cost(curve)
    functions = {
        "control_points": control_points,
        "wrench_points": per_point(W_bez, S_bez),
        "wrench_polynomial": per_point(W_pow, S_pow),
        "curve_polynomial": curve_polynomial,
        "acceleration_cost": acceleration_cost,
    }
    if v.angular:
        functions.update(derive_angular(v))
    return curve, functions, curve.p_defs + cost_defs


Z = vec("z")


def derive_angular(v: Variant):
    """The angular momentum's functions (docs/MATH.md section 9): L is the
    degree-2 Bezier curve L0, z, L1 over the whole motion, so dL/dt is
    affine in z with a scalar coefficient, like the CoM in y."""
    d = v.wrench_degree
    L0, L1 = BOUNDARY_VECS["l0"], BOUNDARY_VECS["l1"]
    points = [L0, Z, L1]
    L = sp.zeros(3, 1)
    for i, p in enumerate(points):
        L += bernstein(i, 2, s) * p
    L = L.applyfunc(sp.expand)
    for s_val, value in ((0, L0), (1, L1)):
        if (L.subs(s, s_val) - value).applyfunc(sp.expand) != sp.zeros(3, 1):
            raise SystemExit(f"{v.name}: L does not meet its boundary value at s = {s_val}")
    rate = (sp.diff(L, s) / T).applyfunc(sp.expand)
    jacobian = rate.jacobian(Z).applyfunc(sp.expand)
    mu = jacobian[0, 0]
    if jacobian != mu * sp.eye(3) or mu.has(*Z):
        raise SystemExit(f"{v.name}: dL/dt is not mu z + nu with a scalar mu")
    nu = (rate - mu * Z).applyfunc(sp.expand)
    if d < 1:
        raise SystemExit(f"{v.name}: a wrench curve of degree {d} cannot hold dL/dt (degree 1)")
    mu_bez = bernstein_from_power(power_coefficients(mu, d))
    nu_bez = [bernstein_from_power(power_coefficients(nu[k], d)) for k in range(3)]
    check_bernstein(mu_bez, mu)
    for k in range(3):
        check_bernstein(nu_bez[k], nu[k])
    angular_points = {
        "alpha": [sp.S.Zero, sp.S.One, sp.S.Zero],
        "b": [list(L0), [sp.S.Zero] * 3, list(L1)],
    }
    angular_rate_points = {
        "alpha": mu_bez,
        "b": [[nu_bez[k][i] for k in range(3)] for i in range(d + 1)],
    }
    # integral_0^T |dL/dt|^2 dt = T integral_0^1 |rate|^2 ds, as z^T Q z + q^T z + r.
    integral = sp.expand(T * integrate_unit(sp.expand((rate.T * rate)[0, 0])))
    hessian = sp.hessian(integral, Z).applyfunc(sp.expand)
    q_vector = [sp.expand(sp.diff(integral, zk).xreplace({zj: 0 for zj in Z})) for zk in Z]
    r = sp.expand(integral.xreplace({zj: 0 for zj in Z}))
    cost = {
        "q_matrix": [[sp.expand(hessian[j, k] / 2) for k in range(3)] for j in range(3)],
        "q_vector": q_vector,
        "r": r,
    }
    rebuilt = sum((cost["q_matrix"][j][k] * Z[j] * Z[k] for j in range(3) for k in range(3)), sp.S.Zero)
    rebuilt += sum((q_vector[j] * Z[j] for j in range(3)), sp.S.Zero) + r
    if sp.expand(rebuilt - integral) != 0:
        raise SystemExit(f"{v.name}: the angular cost is not the integral of |dL/dt|^2")
    return {
        "angular_points": angular_points,
        "angular_rate_points": angular_rate_points,
        "angular_cost": cost,
    }


def derive_cost(curve: Curve):
    """integral_0^T |ddc|^2 dt = y^T Q y + q^T y + r, exactly.

    The expressions are written over the Bezier control points of ddc,
    D_j = a_j y + d_j (the d_j become temporaries), with the positive Gram
    weights G_jk = integral B_j B_k ds: a sum without the cancellations of
    the fully expanded polynomial, so f32 keeps its precision."""
    v = curve.v
    n = v.degree
    m = max(n - 2, 0)
    scale = sp.Integer(n * (n - 1)) / T**2
    if n >= 2:
        a = [scale * (curve.alpha[j + 2] - 2 * curve.alpha[j + 1] + curve.alpha[j]) for j in range(m + 1)]
        d_values = [scale * (curve.p[j + 2] - 2 * curve.p[j + 1] + curve.p[j]) for j in range(m + 1)]
    else:
        a, d_values = [sp.S.Zero], [sp.zeros(3, 1)]
    d, d_defs = [], []
    for j, value in enumerate(d_values):
        value = value.applyfunc(sp.expand)
        if all(e == 0 or e.is_Symbol for e in value):
            d.append(value)
        else:
            sym = vec(f"d{j}")
            d.append(sym)
            d_defs += list(zip(sym, value))
    gram = [[sp.Rational(sp.binomial(m, j) * sp.binomial(m, k), (2 * m + 1) * sp.binomial(2 * m, j + k))
             for k in range(m + 1)] for j in range(m + 1)]
    pairs = [(j, k) for j in range(m + 1) for k in range(m + 1)]
    quad = T * sum((gram[j][k] * a[j] * a[k] for j, k in pairs), sp.S.Zero)
    q_vec = [sp.expand(2 * T * sum((gram[j][k] * a[j] * d[k][r] for j, k in pairs), sp.S.Zero)) for r in range(3)]
    r = sp.expand(T * sum((gram[j][k] * (d[j].T * d[k])[0, 0] for j, k in pairs), sp.S.Zero))
    cost = {
        "q_matrix": [[sp.expand(quad) if j == k else sp.S.Zero for k in range(3)] for j in range(3)],
        "q_vector": q_vec,
        "r": r,
    }
    # Exactness: the form equals the integral computed directly from the curve.
    direct = sp.expand(T * integrate_unit(sp.expand((curve.ddc.T * curve.ddc)[0, 0])))
    rebuilt = sum((cost["q_matrix"][j][k] * Y[j] * Y[k] for j in range(3) for k in range(3)), sp.S.Zero)
    rebuilt += sum((cost["q_vector"][j] * Y[j] for j in range(3)), sp.S.Zero) + cost["r"]
    if sp.expand(rebuilt.xreplace(dict(d_defs)) - direct) != 0:
        raise SystemExit(f"{v.name}: the cost is not the integral of |ddc|^2")
    return cost, d_defs


# --------------------------------------------------------------------------
# Printing
# --------------------------------------------------------------------------


class KernelPrinter(StrPrinter):
    """Prints the grammar croc-codegen reads: `powi(x, k)` for powers, exact
    integers and rationals, nothing else."""

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        if not (exp.is_Integer):
            raise SystemExit(f"non-integer power in {expr}")
        k = int(exp)
        if k < 0:
            inverse = base if k == -1 else sp.Pow(base, -k, evaluate=False)
            return f"1/{self.parenthesize(inverse, PRECEDENCE['Mul'])}"
        return f"powi({self._print(base)}, {k})"

    def _print_Float(self, expr):
        raise SystemExit(f"float {expr} in an exact derivation")

    def _print_Rational(self, expr):
        return f"{expr.p}/{expr.q}"


PRINTER = KernelPrinter({"order": "none"})


def code(expr) -> str:
    return PRINTER.doprint(sp.sympify(expr))


def flatten(tree):
    if isinstance(tree, dict):
        for key in tree:
            yield from flatten(tree[key])
    elif isinstance(tree, list):
        for item in tree:
            yield from flatten(item)
    else:
        yield tree


def rebuild(tree, values):
    if isinstance(tree, dict):
        return {key: rebuild(tree[key], values) for key in tree}
    if isinstance(tree, list):
        return [rebuild(item, values) for item in tree]
    return next(values)


def emit_function(outputs, definitions):
    """CSE over every output of one function; the definitions (p_i, d_j) it
    uses, directly or through another definition, come first."""
    exprs = list(flatten(outputs))
    used = set().union(*(sp.sympify(e).free_symbols for e in exprs)) if exprs else set()
    for sym, val in reversed(definitions):
        if sym in used:
            used |= val.free_symbols
    defs = [(sym, val) for sym, val in definitions if sym in used]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="canonical")
    temporaries = [[str(sym), code(val)] for sym, val in defs]
    temporaries += [[str(sym), code(val)] for sym, val in temps]
    return {"temporaries": temporaries, "outputs": rebuild(outputs, iter(code(e) for e in reduced))}


# --------------------------------------------------------------------------
# Fixture: exact evaluation at random rational inputs
# --------------------------------------------------------------------------


def random_inputs(rng: random.Random, v: Variant) -> dict[str, Fraction]:
    """Dyadic rationals, so the floats the fixture stores are the exact inputs.
    The angular momentum's are drawn last, and only for the variants that
    read them, so adding them left every other case as it was."""
    vals = {}
    com = [BOUNDARY[c] for c in INIT + END]
    for name in com + ["g"]:
        for a in AXES:
            vals[f"{name}{a}"] = Fraction(rng.randint(-1024, 1024), 1024)
    vals["T"] = Fraction(rng.randint(103, 3072), 1024)
    if v.angular:
        # kg m^2/s: a few units, as a walking robot's.
        for name in (BOUNDARY[c] for c in ANGULAR):
            for a in AXES:
                vals[f"{name}{a}"] = Fraction(rng.randint(-4096, 4096), 1024)
    return vals


def evaluate(definitions, outputs, inputs: dict[str, Fraction]):
    env = {sp.Symbol(k): sp.Rational(v.numerator, v.denominator) for k, v in inputs.items()}
    env[T] = sp.Rational(inputs["T"].numerator, inputs["T"].denominator)
    for sym, val in definitions:  # in order: a definition reads earlier ones
        env[sym] = val.xreplace(env)

    def value(e):
        r = sp.sympify(e).xreplace(env)
        if not r.is_Rational:
            raise SystemExit(f"fixture value is not exact: {r}")
        return float(Fraction(int(r.p), int(r.q)))

    return rebuild(outputs, iter(value(e) for e in flatten(outputs)))


# --------------------------------------------------------------------------
# Driver
# --------------------------------------------------------------------------


def inputs_header():
    return {
        "vectors": [*BOUNDARY.values(), "g"],
        "axes": list(AXES),
        "scalars": ["T"],
    }


def build(variants_file: Path) -> tuple[str, str]:
    variants = load_variants(variants_file)
    rng = random.Random(20181001)
    out_variants, fixture_variants = [], []
    for v in variants:
        curve, functions, definitions = derive(v)
        out_variants.append({
            "name": v.name,
            "constraints": v.constraints,
            "degree": v.degree,
            "free_index": v.free_index,
            "wrench_degree": v.wrench_degree,
            "functions": {name: emit_function(outs, definitions) for name, outs in functions.items()},
        })
        cases = []
        for _ in range(3):
            inputs = random_inputs(rng, v)
            cases.append({
                "inputs": {k: float(x) for k, x in inputs.items()},
                "outputs": {name: evaluate(definitions, outs, inputs) for name, outs in functions.items()},
            })
        fixture_variants.append({"name": v.name, "cases": cases})
        print(f"derived {v.name:<28} n={v.degree} w degree={v.wrench_degree}", file=sys.stderr)
    header = {
        "format": FORMAT_VERSION,
        "generated_by": "derivation/derivate.py from derivation/variants.toml; do not edit by hand",
        "sympy": sp.__version__,
        "inputs": inputs_header(),
    }
    curves = json.dumps({**header, "variants": out_variants}, indent=1) + "\n"
    fixture = json.dumps({**header, "variants": fixture_variants}, indent=1) + "\n"
    return curves, fixture


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="fail with a diff if the committed output is stale")
    parser.add_argument("--out", type=Path, help="directory to write into (default: next to this script)")
    parser.add_argument("--variants", type=Path, default=VARIANTS_FILE,
                        help="variant list to derive (default: variants.toml next to this script)")
    args = parser.parse_args()

    curves, fixture = build(args.variants)
    if args.check:
        stale = False
        with tempfile.TemporaryDirectory() as tmp:
            for name, fresh, home in ((OUTPUT_NAME, curves, KERNEL_DIR), (FIXTURE_NAME, fixture, HERE)):
                (Path(tmp) / name).write_text(fresh)
                committed_path = home / name
                committed = committed_path.read_text() if committed_path.exists() else ""
                if committed != fresh:
                    stale = True
                    diff = difflib.unified_diff(
                        committed.splitlines(keepends=True), fresh.splitlines(keepends=True),
                        fromfile=f"{committed_path.relative_to(HERE.parent)} (committed)",
                        tofile=f"{committed_path.relative_to(HERE.parent)} (fresh)", n=2)
                    sys.stdout.writelines(list(diff)[:400])
        if stale:
            print("\nderivation output is stale: run `cargo run -p croc-codegen-cli -- regenerate`", file=sys.stderr)
            return 1
        print("derivation output is up to date", file=sys.stderr)
        return 0

    # --out DIR: both files there; otherwise each in its home.
    targets = ((OUTPUT_NAME, curves, args.out or KERNEL_DIR), (FIXTURE_NAME, fixture, args.out or HERE))
    # Write both files atomically: a failure leaves the previous copies intact.
    for name, text, out_dir in targets:
        out_dir.mkdir(parents=True, exist_ok=True)
        tmp = out_dir / f".{name}.tmp"
        tmp.write_text(text)
        tmp.replace(out_dir / name)
    print(f"wrote {targets[0][2] / OUTPUT_NAME} and {targets[1][2] / FIXTURE_NAME}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
