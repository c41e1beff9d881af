"""A full centroidal NLP, the ground truth croc is judged against.

croc restricts the centre of mass to one Bezier curve with a single free
control point and proves feasibility on its control points. This module
poses the problem croc approximates with nothing restricted but by a fine
time grid:

* the CoM is a C2 piecewise polynomial: on each interval of the grid, the
  quintic Hermite interpolant of the position, velocity and acceleration at
  its two knots, and those nine numbers are free at every knot; where a
  boundary condition fixes the jerk at an end, the interval there is a
  sextic meeting it too. A polynomial is its own interpolant when its
  degree allows, so every croc curve (degree at most 6, and 6 only with a
  jerk fixed) is exactly a point of this space: croc's answer is a valid
  initial guess, not an approximation of one. (A septic with the jerk free
  at every knot was tried first: IPOPT swung its pieces between the
  collocation times, meeting every constraint at them and none between);
* each phase's contact forces are free non-negative weights on the
  generators of its linearised friction cones (docs/MATH.md section 3: a
  rectangle's four corners, each a pyramid of four edges inscribed in the
  Coulomb cone), at every collocation time (every knot, and the middle of
  every interval); a time where two phases meet carries both phases'
  forces, each balancing the dynamics alone;
* Newton and Euler about the origin, exactly (docs/MATH.md section 2):
  ``sum f = m (ddc - g)``, ``sum p x f = m c x (ddc - g) + dL/dt``, with
  ``dL/dt = 0`` unless the scenario carries angular momentum (``init_am``),
  in which case ``L`` is a free C1 piecewise cubic with its own knots;
* the boundary conditions the scenario's constraints name (and, for
  ``zero_step`` and ``one_step``, the rest they imply), the kinematic rows,
  the region and the bounds, at every collocation time.

The objective is the exact integral of ``|ddc|^2`` (the cost croc
minimises) with a little ``|dddc|^2`` and ``|dc|^2`` (``OBJECTIVE``); the NLP is a feasibility question,
and the objective only makes the answer unique enough for IPOPT.

The scenario is read from the ``croc`` command's schema (docs/COMMAND.md),
as a dict (TOML or JSON loaded); what this module does not model is refused
with :class:`NlpInputError` naming the field, never silently ignored.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.optimize import nnls
from scipy.sparse import csc_matrix


class NlpInputError(ValueError):
    """A scenario the NLP cannot pose: the message names the field."""


# --------------------------------------------------------------------------
# Contacts: the generators of docs/MATH.md section 3, computed here from the
# scenario's own numbers (not taken from croc), so that the NLP is an
# independent statement of the problem.


def _unit(v, what):
    v = np.asarray(v, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise NlpInputError(f"{what}: three finite numbers, found {v.tolist()!r}")
    n = np.linalg.norm(v)
    if n == 0.0:
        raise NlpInputError(f"{what}: a non-zero direction")
    return v / n


def tangents(n):
    """The friction pyramid's tangents of the convention (MATH.md section 3):
    ``t1 = n x e_y`` (``n x e_x`` when n is along e_y), ``t2 = n x t1``."""
    t1 = np.cross(n, [0.0, 1.0, 0.0])
    if np.linalg.norm(t1) <= 1e-5:
        t1 = np.cross(n, [1.0, 0.0, 0.0])
    t1 = t1 / np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    return t1, t2 / np.linalg.norm(t2)


def pyramid(n, mu):
    """The four unit edges of the pyramid inscribed in the Coulomb cone of
    normal ``n`` and friction ``mu``: ``t_j = pi/4 + j pi/2``."""
    t1, t2 = tangents(n)
    edges = []
    for j in range(4):
        a = math.pi / 4 + j * math.pi / 2
        u = n + mu * (math.sin(a) * t1 + math.cos(a) * t2)
        edges.append(u / np.linalg.norm(u))
    return edges


def _rotation(value, what):
    """A rotation as the schema writes it: a quaternion [x, y, z, w] or a
    3x3 matrix by its rows (its columns the frame's axes)."""
    a = np.asarray(value, dtype=float)
    if a.shape == (4,):
        x, y, z, w = a / np.linalg.norm(a)
        return np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
    if a.shape == (3, 3):
        if np.abs(a.T @ a - np.eye(3)).max() > 1e-6 or np.linalg.det(a) < 0:
            raise NlpInputError(f"{what}: not a rotation (orthonormal, right-handed) to 1e-6")
        return a
    raise NlpInputError(f"{what}: a quaternion [x, y, z, w] or a 3x3 matrix by its rows")


def _placement(value, what):
    """(rotation, translation) of a placement: a 4x4 matrix by its rows or
    ``{rotation, translation}``."""
    if isinstance(value, dict):
        if set(value) != {"rotation", "translation"}:
            raise NlpInputError(f"{what}: exactly rotation and translation")
        return _rotation(value["rotation"], f"{what}.rotation"), np.asarray(value["translation"], float)
    m = np.asarray(value, dtype=float)
    if m.shape != (4, 4) or np.abs(m[3] - [0, 0, 0, 1]).max() > 1e-12:
        raise NlpInputError(f"{what}: a 4x4 homogeneous matrix ending in [0, 0, 0, 1]")
    return _rotation(m[:3, :3], what), m[:3, 3]


def contact_generators(contact, what="contact"):
    """The (point, unit edge) pairs of one contact of the schema."""
    if "mu" not in contact:
        raise NlpInputError(f"{what}.mu: missing")
    mu = float(contact["mu"])
    if not mu > 0:
        raise NlpInputError(f"{what}.mu: positive, found {mu}")
    out = []
    if "rectangle" in contact:
        r = contact["rectangle"]
        length, width = float(r["length"]), float(r["width"])
        if "placement" in r:
            rot, center = _placement(r["placement"], f"{what}.rectangle.placement")
            x, y, n = rot[:, 0], rot[:, 1], rot[:, 2]
        else:
            if "center" not in r:
                raise NlpInputError(f"{what}.rectangle: center (or placement) missing")
            center = np.asarray(r["center"], dtype=float)
            if "rotation" in r:
                rot = _rotation(r["rotation"], f"{what}.rectangle.rotation")
                x, y, n = rot[:, 0], rot[:, 1], rot[:, 2]
            elif "normal" in r:
                n = _unit(r["normal"], f"{what}.rectangle.normal")
                x, y = tangents(n)
            else:
                raise NlpInputError(f"{what}.rectangle: normal, rotation or placement missing")
        corners = [center + sx * length / 2 * x + sy * width / 2 * y for sx in (1, -1) for sy in (1, -1)]
        for p in corners:
            out += [(p, u) for u in pyramid(n, mu)]
    elif "points" in contact or "point" in contact:
        pts = contact["points"] if "points" in contact else [contact["point"]]
        pts = [np.asarray(p, dtype=float) for p in pts]
        if "placement" in contact:
            rot, t = _placement(contact["placement"], f"{what}.placement")
            pts = [rot @ p + t for p in pts]
            n = rot[:, 2]
        elif "normal" in contact:
            n = _unit(contact["normal"], f"{what}.normal")
        else:
            raise NlpInputError(f"{what}: normal or placement missing")
        for p in pts:
            out += [(p, u) for u in pyramid(n, mu)]
    else:
        raise NlpInputError(f"{what}: a rectangle, points or point")
    return out


# --------------------------------------------------------------------------
# The scenario, as far as the NLP needs it.

PARTS = {"init_pos": ("init", "c", 0), "init_vel": ("init", "dc", 1), "init_acc": ("init", "ddc", 2),
         "init_jerk": ("init", "dddc", 3), "end_pos": ("goal", "c", 0), "end_vel": ("goal", "dc", 1),
         "end_acc": ("goal", "ddc", 2), "end_jerk": ("goal", "dddc", 3)}


@dataclass
class PhaseModel:
    """One phase: its generators as a 6 x k matrix (force; moment about the
    origin), or given rows ``H w <= h``, or flight, or no constraint."""

    kind: str  # "contacts" | "rows" | "flight" | "free"
    generators: np.ndarray | None = None
    rows: tuple | None = None
    kinematics: tuple | None = None


@dataclass
class Model:
    """The problem the NLP poses: the scenario less its solver settings."""

    mass: float
    gravity: np.ndarray
    kind: str
    constraints: list
    durations: list  # candidate combinations
    phases: list
    init: dict
    goal: dict
    angular: bool = False
    max_velocity: float | None = None
    max_acceleration: float | None = None
    max_angular_momentum: float | None = None
    max_angular_rate: float | None = None
    region: tuple | None = None
    angular_weight: float = 1.0
    fixed: dict = field(default_factory=dict)  # (end, order) -> value


def model(scenario) -> Model:
    """Reads a scenario dict (the command's schema) into a :class:`Model`."""
    if not isinstance(scenario, dict):
        raise NlpInputError("scenario: a table (dict)")
    robot = scenario.get("robot", {})
    mass = float(robot.get("mass", 0.0))
    if not mass > 0:
        raise NlpInputError("robot.mass: positive")
    gravity = np.asarray(robot.get("gravity", [0.0, 0.0, -9.81]), dtype=float)
    p = scenario.get("problem", {})
    kind = p.get("kind", "transition")
    if kind not in ("transition", "zero_step", "one_step"):
        raise NlpInputError(f"problem.kind: transition, zero_step or one_step, found {kind!r}")
    constraints = list(p.get("constraints", ["init_pos"]))
    if kind != "transition":
        constraints += [c for c in ("end_vel", "end_acc") if c not in constraints]
    known = set(PARTS) | {"init_am", "end_am"}
    for c in constraints:
        if c not in known:
            raise NlpInputError(f"problem.constraints: no constraint {c!r}")
    if float(p.get("margin", 0.0)) != 0.0:
        raise NlpInputError("problem.margin: the NLP states feasibility only (margin 0)")
    durations = p.get("durations")
    if not durations:
        raise NlpInputError("problem.durations: at least one combination")
    phases_in = scenario.get("phase", [])
    if not phases_in:
        raise NlpInputError("phase: at least one")
    for i, d in enumerate(durations):
        if len(d) != len(phases_in) or not all(float(x) > 0 for x in d):
            raise NlpInputError(f"problem.durations[{i}]: one positive duration per phase")
    phases = []
    for i, ph in enumerate(phases_in):
        kin = ph.get("kinematics")
        kin = (np.asarray(kin["A"], float), np.asarray(kin["b"], float)) if kin else None
        if ph.get("flight"):
            phases.append(PhaseModel("flight", kinematics=kin))
        elif "cone" in ph:
            cone = ph["cone"]
            if cone == "unconstrained":
                phases.append(PhaseModel("free", kinematics=kin))
            else:
                phases.append(PhaseModel("rows", rows=(np.asarray(cone["H"], float), np.asarray(cone["h"], float)),
                                         kinematics=kin))
        else:
            gens = []
            for j, c in enumerate(ph.get("contacts", [])):
                gens += contact_generators(c, f"phase[{i}].contacts[{j}]")
            if not gens:
                raise NlpInputError(f"phase[{i}]: contacts, cone or flight")
            g = np.array([np.concatenate([u, np.cross(pt, u)]) for pt, u in gens]).T
            phases.append(PhaseModel("contacts", generators=g, kinematics=kin))
    init, goal = scenario.get("init", {}), scenario.get("goal", {})
    fixed = {}
    for c in constraints:
        if c in PARTS:
            side, key, order = PARTS[c]
            state = init if side == "init" else goal
            fixed[(0 if side == "init" else 1, order)] = np.asarray(state.get(key, [0.0, 0.0, 0.0]), float)
    if (0, 0) not in fixed:
        raise NlpInputError("problem.constraints: init_pos")
    angular = "init_am" in constraints
    cost = p.get("cost", "none")
    weight = 1.0
    if isinstance(cost, dict) and isinstance(cost.get("acceleration"), dict):
        weight = float(cost["acceleration"].get("angular_weight", 1.0))
    region = p.get("region")
    if region is not None:
        region = (np.asarray(region["min"], float), np.asarray(region["max"], float))
    return Model(mass=mass, gravity=gravity, kind=kind, constraints=constraints, durations=durations,
                 phases=phases, init=init, goal=goal, angular=angular,
                 max_velocity=p.get("max_velocity"), max_acceleration=p.get("max_acceleration"),
                 max_angular_momentum=p.get("max_angular_momentum"), max_angular_rate=p.get("max_angular_rate"),
                 region=region, angular_weight=weight, fixed=fixed)


# --------------------------------------------------------------------------
# The transcription.


def _hermite(left, right):
    """Monomial coefficients of the Hermite basis on [0, 1] matching the
    first ``left`` derivatives at 0 and ``right`` at 1 (degree
    ``left + right - 1``); column b is basis function b."""
    n = left + right
    rows = []
    for end, k in ((0.0, left), (1.0, right)):
        for r in range(k):
            row = [0.0] * n
            for j in range(r, n):
                row[j] = math.factorial(j) / math.factorial(j - r) * end ** (j - r)
            rows.append(row)
    return np.linalg.inv(np.array(rows))


_BASIS = {}

#: Derivatives free at each CoM knot (position, velocity, acceleration: a
#: C2 piecewise quintic), and the numbers a knot holds. A jerk fixed at an
#: end (``init_jerk``, ``end_jerk``) is one more condition on the interval
#: there, a sextic: a croc curve (degree at most 6) is then its own
#: interpolant on every interval, exactly.
DERIVS = 3
BLOCK = 3 * DERIVS


def com_size(n_knots):
    """The CoM's unknowns: the knots' values, then the jerks at the two ends
    (fixed by their bounds; unused where no constraint names them)."""
    return BLOCK * n_knots + 6


def hermite_weights(left, right, tau, h, r):
    """Weights of the end values (derivatives 0..left-1 at the left end,
    then 0..right-1 at the right, each in time units) for the r-th time
    derivative at ``tau`` in [0, 1] of an interval of length ``h``."""
    if (left, right) not in _BASIS:
        _BASIS[(left, right)] = _hermite(left, right)
    coef = _BASIS[(left, right)]
    n = left + right
    mono = np.array([math.factorial(j) / math.factorial(j - r) * tau ** (j - r) if j >= r else 0.0 for j in range(n)])
    w = mono @ coef / h**r
    scale = np.array([h**d for d in range(left)] + [h**d for d in range(right)])  # end derivatives in tau units
    return w * scale


@dataclass
class Grid:
    """The time grid: knots and collocation times, per phase."""

    durations: list
    knots: np.ndarray
    points: list  # (time, phase, interval, tau)


def grid(durations, step, min_intervals=4):
    """Each phase cut into ``max(min_intervals, ceil(duration / step))``
    equal intervals; collocation at every knot and every midpoint."""
    knots = [0.0]
    points = []
    t0 = 0.0
    interval = 0
    for phase, d in enumerate(durations):
        m = max(min_intervals, math.ceil(d / step - 1e-9))
        h = d / m
        for q in range(m):
            a = t0 + q * h
            knots.append(a + h)
            points.append((a, phase, interval, 0.0))
            points.append((a + h / 2, phase, interval, 0.5))
            if q == m - 1:
                points.append((a + h, phase, interval, 1.0))
            interval += 1
        t0 += d
    return Grid(list(durations), np.array(knots), points)


@dataclass
class Transcription:
    """The NLP for one duration combination, ready for IPOPT."""

    model: Model
    grid: Grid
    solver: object
    x_size: int
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    offsets: dict
    force_slices: list  # per collocation point: slice of its forces (or None)
    violation: object  # casadi Function x -> g, for checking a guess
    evaluators: dict  # "c", "dc", "ddc", "L", "dL": numeric matrices from knot values
    jerk_ends: tuple = (False, False)


def _eval_matrix(g: Grid, k, r, block, n_knots, taus=None, jerk_ends=None):
    """The linear map from the knot values (``block`` numbers a knot, k
    derivatives of 3 coordinates; with ``jerk_ends``, the CoM's, followed by
    the two end jerks) to the r-th derivative at each collocation point (or
    at ``taus``), (3 P) x columns."""
    pts = g.points if taus is None else taus
    cols = block * n_knots + (6 if jerk_ends is not None else 0)
    m = np.zeros((3 * len(pts), cols))
    last = n_knots - 2
    for i, (_, _, interval, tau) in enumerate(pts):
        h = g.knots[interval + 1] - g.knots[interval]
        left = k + int(bool(jerk_ends and jerk_ends[0] and interval == 0))
        right = k + int(bool(jerk_ends and jerk_ends[1] and interval == last))
        w = hermite_weights(left, right, tau, h, r)
        for side, count in ((0, left), (1, right)):
            knot = interval + side
            for d in range(count):
                weight = w[side * left + d]
                for axis in range(3):
                    col = block * knot + 3 * d + axis if d < k else block * n_knots + 3 * side + axis
                    m[3 * i + axis, col] = weight
    return m


def _sparse(m):
    """A numeric matrix as casadi's sparse DM: its structural zeros stay
    out of the expressions (a dense DM times symbols makes every entry a
    term, and IPOPT's derivatives dense)."""
    return ca.DM(csc_matrix(m))


def transcribe(mdl: Model, durations, step=0.05, options=None) -> Transcription:
    """Builds the NLP of ``mdl`` for one duration combination."""
    g = grid(durations, step)
    jerk_ends = ((0, 3) in mdl.fixed, (1, 3) in mdl.fixed)
    n_knots = len(g.knots)
    weight = mdl.mass * max(np.linalg.norm(mdl.gravity), 9.81)
    x = ca.SX.sym("knots", com_size(n_knots))
    E = {r: _eval_matrix(g, DERIVS, r, BLOCK, n_knots, jerk_ends=jerk_ends) for r in range(4)}
    dc = ca.reshape(ca.mtimes(_sparse(E[1]), x), 3, len(g.points))
    parts = [x]
    offsets = {"knots": 0}
    size = com_size(n_knots)
    evaluators = {"c": E[0], "dc": E[1], "ddc": E[2]}
    if mdl.angular:
        xl = ca.SX.sym("angular", 6 * n_knots)
        EL = {r: _eval_matrix(g, 2, r, 6, n_knots) for r in range(2)}
        L = ca.reshape(ca.mtimes(_sparse(EL[0]), xl), 3, len(g.points))
        dL = ca.reshape(ca.mtimes(_sparse(EL[1]), xl), 3, len(g.points))
        parts.append(xl)
        offsets["angular"] = size
        size += 6 * n_knots
        evaluators["L"], evaluators["dL"] = EL[0], EL[1]
    # The position and acceleration at each collocation time are unknowns of
    # their own, tied to the knots by linear equalities: the dynamics' only
    # non-linear term, c x (ddc - g), is then a product of six unknowns, and
    # IPOPT's Hessian stays as sparse as the physics (built from the knots
    # directly, every point's product would involve some thirty).
    n_points = len(g.points)
    cp = ca.SX.sym("c_at", 3 * n_points)
    ap = ca.SX.sym("ddc_at", 3 * n_points)
    parts += [cp, ap]
    offsets["points"] = size
    size += 6 * n_points
    cons = [ca.mtimes(_sparse(E[0]), x) - cp, (ca.mtimes(_sparse(E[2]), x) - ap) / 9.81]
    lbg = [0.0] * (6 * n_points)
    ubg = [0.0] * (6 * n_points)
    c = ca.reshape(cp, 3, n_points)
    ddc = ca.reshape(ap, 3, n_points)
    force_slices = []
    lam_parts = []
    gvec = ca.DM(mdl.gravity)
    for i, (_, phase, _, tau) in enumerate(g.points):
        # A point at a phase boundary: the knot ending one phase is also the
        # start of the next, whose own first point is listed there.
        ph = mdl.phases[phase]
        acc = ddc[:, i] - gvec
        torque = ca.cross(c[:, i], acc)
        if mdl.angular:
            torque = torque + dL[:, i] / mdl.mass
        wrench = ca.vertcat(acc, torque) * (mdl.mass / weight)
        if ph.kind == "contacts":
            k = ph.generators.shape[1]
            lam = ca.SX.sym(f"f{i}", k)
            force_slices.append(slice(size, size + k))
            size += k
            lam_parts.append(lam)
            cons.append(ca.mtimes(_sparse(ph.generators), lam) - wrench)
            lbg += [0.0] * 6
            ubg += [0.0] * 6
        else:
            force_slices.append(None)
            if ph.kind == "rows":
                H, h = ph.rows
                cons.append(ca.mtimes(ca.DM(H), wrench) - h / weight)
                lbg += [-np.inf] * len(h)
                ubg += [0.0] * len(h)
            elif ph.kind == "flight":
                # No contact: ddc = g (the moment c x (ddc - g) is then zero
                # too; stating it again would make the equalities dependent,
                # which IPOPT cannot take), and dL/dt = 0.
                cons.append(acc / 9.81)
                lbg += [0.0] * 3
                ubg += [0.0] * 3
                if mdl.angular:
                    cons.append(dL[:, i] / weight)
                    lbg += [0.0] * 3
                    ubg += [0.0] * 3
        if ph.kinematics is not None:
            A, b = ph.kinematics
            cons.append(ca.mtimes(ca.DM(A), c[:, i]) - b)
            lbg += [-np.inf] * len(b)
            ubg += [0.0] * len(b)
        if mdl.region is not None:
            cons.append(c[:, i])
            lbg += list(mdl.region[0])
            ubg += list(mdl.region[1])
        for bound, value in ((mdl.max_velocity, dc), (mdl.max_acceleration, ddc)):
            if bound is not None:
                cons.append(value[:, i])
                lbg += [-bound] * 3
                ubg += [bound] * 3
        if mdl.angular:
            for bound, value in ((mdl.max_angular_momentum, L), (mdl.max_angular_rate, dL)):
                if bound is not None:
                    cons.append(value[:, i])
                    lbg += [-bound] * 3
                    ubg += [bound] * 3
    # The last knot's phase boundary duplicates: each phase's boundary knot
    # appears in the list of the phase it ends (tau = 1 of its last interval)
    # and the next phase starts at tau = 0 of its first: both phases, as in
    # croc (docs/MATH.md section 1).
    X = ca.vertcat(*parts, *lam_parts)
    lbx = np.full(size, -np.inf)
    ubx = np.full(size, np.inf)
    for sl in force_slices:
        if sl is not None:
            lbx[sl] = 0.0
    for (end, order), value in mdl.fixed.items():
        knot = 0 if end == 0 else n_knots - 1
        at = BLOCK * knot + 3 * order if order < DERIVS else BLOCK * n_knots + 3 * end
        lbx[at:at + 3] = ubx[at:at + 3] = value
    for end in (0, 1):
        if not jerk_ends[end]:  # unused: held at zero
            at = BLOCK * n_knots + 3 * end
            lbx[at:at + 3] = ubx[at:at + 3] = 0.0
    if mdl.angular:
        l0 = np.asarray(mdl.init.get("L", [0.0] * 3), float)
        l1 = np.asarray(mdl.goal.get("L", [0.0] * 3), float) if "end_am" in mdl.constraints else np.zeros(3)
        a = offsets["angular"]
        lbx[a:a + 3] = ubx[a:a + 3] = l0
        e = a + 6 * (n_knots - 1)
        lbx[e:e + 3] = ubx[e:e + 3] = l1
    # The exact integral of |ddc|^2 (and of |dL/dt / m|^2): Gauss-Legendre
    # with six points an interval integrates the degree-10 square exactly.
    # Exact, not on the collocation times: a quadrature on those alone would
    # let the septic pieces swing freely between them at no cost.
    T = float(sum(durations))
    nodes, weights = np.polynomial.legendre.leggauss(6)
    gauss = [(None, None, interval, (1 + t) / 2) for interval in range(n_knots - 1) for t in nodes]
    wq = np.array([(g.knots[i + 1] - g.knots[i]) / 2 * w for i in range(n_knots - 1) for w in weights])
    obj = 0
    for order, scale in OBJECTIVE:
        q = ca.reshape(ca.mtimes(_sparse(_eval_matrix(g, DERIVS, order, BLOCK, n_knots, gauss, jerk_ends)), x),
                       3, len(gauss))
        obj += scale * ca.dot(ca.DM(wq), ca.sum1(q**2).T)
    if mdl.angular:
        dL_q = ca.reshape(ca.mtimes(_sparse(_eval_matrix(g, 2, 1, 6, n_knots, gauss)), xl), 3, len(gauss))
        obj += mdl.angular_weight * ca.dot(ca.DM(wq), ca.sum1((dL_q / mdl.mass) ** 2).T)
    obj = obj / (T * 9.81**2)
    if lam_parts:
        # A whisper on the forces: the generators of a phase are dependent
        # (many weights give one wrench), which leaves IPOPT's Hessian
        # singular in their directions.
        obj += 1e-8 * ca.sumsqr(ca.vertcat(*lam_parts))
    G = ca.vertcat(*cons)
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": 500,
            "ipopt.tol": 1e-7, "ipopt.constr_viol_tol": 1e-7}
    opts.update(options or {})
    solver = ca.nlpsol("croc_nlp", "ipopt", {"x": X, "f": obj, "g": G}, opts)
    return Transcription(model=mdl, grid=g, solver=solver, x_size=size, lbx=lbx, ubx=ubx,
                         lbg=np.array(lbg), ubg=np.array(ubg), offsets=offsets, force_slices=force_slices,
                         violation=ca.Function("g", [X], [G]), evaluators=evaluators, jerk_ends=jerk_ends)


# --------------------------------------------------------------------------
# Initial guesses.


def _bezier(points, s):
    """de Casteljau at normalised times ``s`` (array) on rows ``points``."""
    pts = np.asarray(points, float)
    out = []
    for si in np.atleast_1d(s):
        q = pts.copy()
        while len(q) > 1:
            q = (1 - si) * q[:-1] + si * q[1:]
        out.append(q[0])
    return np.array(out)


def _derivative(points, T):
    pts = np.asarray(points, float)
    n = len(pts) - 1
    if n == 0:
        return np.zeros((1, 3))
    return n * (pts[1:] - pts[:-1]) / T


def _fill_points(tr: Transcription, x):
    """The collocation times' position and acceleration unknowns in ``x``,
    from its knots."""
    k = com_size(len(tr.grid.knots))
    n = 3 * len(tr.grid.points)
    at = tr.offsets["points"]
    x[at:at + n] = tr.evaluators["c"] @ x[:k]
    x[at + n:at + 2 * n] = tr.evaluators["ddc"] @ x[:k]
    return x


def _forces_for(tr: Transcription, x, balance):
    """Fills each collocation point's forces in ``x``: ``balance(i, G)``
    gives its weights on the phase's generators ``G``."""
    for i, sl in enumerate(tr.force_slices):
        if sl is not None:
            ph = tr.model.phases[tr.grid.points[i][1]]
            x[sl] = balance(i, ph.generators)
    return x


def _required_wrenches(tr: Transcription, x):
    """Each collocation point's wrench ``m [ddc - g; c x (ddc - g)] (+ dL)``
    over the weight, at the knot values in ``x``."""
    mdl = tr.model
    weight = mdl.mass * max(np.linalg.norm(mdl.gravity), 9.81)
    k = com_size(len(tr.grid.knots))
    c = (tr.evaluators["c"] @ x[:k]).reshape(-1, 3)
    acc = (tr.evaluators["ddc"] @ x[:k]).reshape(-1, 3) - mdl.gravity
    torque = np.cross(c, acc)
    if mdl.angular:
        a = tr.offsets["angular"]
        dL = (tr.evaluators["dL"] @ x[a:a + 6 * len(tr.grid.knots)]).reshape(-1, 3)
        torque = torque + dL / mdl.mass
    return np.hstack([acc, torque]) * (mdl.mass / weight)


def naive_guess(tr: Transcription):
    """The paper's naive initial guess (section IV.D): the CoM on the
    straight line from the start to the goal (to the start itself when the
    end is free), at constant speed, and each phase's weight spread evenly
    over its generators (equal weights whose vertical sum is the weight)."""
    mdl = tr.model
    x = np.zeros(tr.x_size)
    c0 = mdl.fixed[(0, 0)]
    c1 = mdl.fixed.get((1, 0), c0)
    T = tr.grid.knots[-1]
    for k, t in enumerate(tr.grid.knots):
        x[BLOCK * k:BLOCK * k + 3] = c0 + (c1 - c0) * t / T
        x[BLOCK * k + 3:BLOCK * k + 6] = (c1 - c0) / T
    x = _fill_points(tr, np.clip(x, tr.lbx, tr.ubx))
    up = -mdl.gravity / max(np.linalg.norm(mdl.gravity), 1e-12)

    def even(_, G):
        lift = G[:3].T @ up
        return np.full(G.shape[1], 1.0 / max(lift.sum(), 1e-9))

    return _forces_for(tr, x, even)


def croc_guess(tr: Transcription, answer):
    """croc's answer (``croc solve --json``) as an initial guess: the curve's
    position, velocity, acceleration and jerk at every knot (exact: the
    curve is a point of the NLP's space), its angular momentum if any, and
    at each collocation point the forces recovered by non-negative least
    squares on the phase's generators."""
    mdl = tr.model
    curve = answer["curve"]
    T = float(curve["t_max"]) - float(curve["t_min"])
    if abs(T - tr.grid.knots[-1]) > 1e-9 * max(1.0, T):
        raise NlpInputError(f"answer.curve: spans {T} s, the durations {tr.grid.knots[-1]} s")
    pts = [np.asarray(curve["control_points"], float)]
    for _ in range(3):
        pts.append(_derivative(pts[-1], T))
    s = tr.grid.knots / T
    x = np.zeros(tr.x_size)
    for d in range(DERIVS):
        vals = _bezier(pts[d], s)
        for k in range(len(s)):
            x[BLOCK * k + 3 * d:BLOCK * k + 3 * d + 3] = vals[k]
    jerk = _bezier(pts[3], [0.0, 1.0])
    for end in (0, 1):
        if tr.jerk_ends[end]:
            at = BLOCK * len(s) + 3 * end
            x[at:at + 3] = jerk[end]
    if mdl.angular:
        am = np.asarray(answer["angular_momentum"]["control_points"], float)
        a = tr.offsets["angular"]
        vals = [_bezier(am, s), _bezier(_derivative(am, T), s)]
        for k in range(len(s)):
            x[a + 6 * k:a + 6 * k + 3] = vals[0][k]
            x[a + 6 * k + 3:a + 6 * k + 6] = vals[1][k]
    x = _fill_points(tr, x)
    w = _required_wrenches(tr, x)
    return _forces_for(tr, x, lambda i, G: nnls(G, w[i], maxiter=50 * G.shape[1])[0])


def violation(tr: Transcription, x):
    """The largest violation of the NLP's constraints and bounds at ``x``
    (constraints in the transcription's units: wrenches over the weight)."""
    gx = np.asarray(tr.violation(x)).ravel()
    v = max(np.max(tr.lbg - gx, initial=0.0), np.max(gx - tr.ubg, initial=0.0))
    return max(v, np.max(tr.lbx - x, initial=0.0), np.max(x - tr.ubx, initial=0.0))


# --------------------------------------------------------------------------
# Solving and checking.

#: The objective, (derivative order, weight) terms of the integral of the
#: squared derivative: the acceleration croc minimises, with a little jerk
#: (a time scale of 0.1 s) so that the pieces do not swing between
#: collocation times, and a little velocity so that a free end does not
#: drift (nothing else bounds it).
OBJECTIVE = ((2, 1.0), (3, 0.1), (1, 0.01))

SOLVED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass
class Result:
    """One IPOPT run."""

    status: str
    solved: bool
    iterations: int
    seconds: float
    x: np.ndarray
    guess_violation: float


def solve(tr: Transcription, x0) -> Result:
    """IPOPT from ``x0``; ``solved`` when it reports a (locally) optimal,
    hence feasible, point."""
    v0 = violation(tr, x0)
    started = time.perf_counter()
    out = tr.solver(x0=x0, lbx=tr.lbx, ubx=tr.ubx, lbg=tr.lbg, ubg=tr.ubg)
    seconds = time.perf_counter() - started
    stats = tr.solver.stats()
    status = stats.get("return_status", "unknown")
    return Result(status=status, solved=status in SOLVED, iterations=int(stats.get("iter_count", -1)),
                  seconds=seconds, x=np.asarray(out["x"]).ravel(), guess_violation=v0)


def dense_check(tr: Transcription, x, per_interval=8):
    """How far the NLP's trajectory is from feasible *between* its
    collocation times: at ``per_interval`` times inside each interval, the
    residual of the best non-negative forces (NNLS on the generators) over
    the weight, and the kinematic rows' and bounds' violation. The NLP
    constrains collocation times only; this says how much that leaves out."""
    mdl = tr.model
    g = tr.grid
    n_knots = len(g.knots)
    phase_of = {interval: phase for (_, phase, interval, _) in g.points}
    taus = []
    for interval in range(n_knots - 1):
        phase = phase_of[interval]
        for j in range(1, per_interval + 1):
            taus.append((None, phase, interval, j / (per_interval + 1)))
    k = com_size(n_knots)
    c, dc, ddc = ((_eval_matrix(g, DERIVS, r, BLOCK, n_knots, taus, tr.jerk_ends) @ x[:k]).reshape(-1, 3)
                  for r in range(3))
    acc = ddc - mdl.gravity
    torque = np.cross(c, acc)
    if mdl.angular:
        a = tr.offsets["angular"]
        dL = (_eval_matrix(g, 2, 1, 6, n_knots, taus) @ x[a:a + 6 * n_knots]).reshape(-1, 3)
        torque = torque + dL / mdl.mass
    weight = mdl.mass * max(np.linalg.norm(mdl.gravity), 9.81)
    w = np.hstack([acc, torque]) * (mdl.mass / weight)
    wrench, rest = 0.0, 0.0
    for i, (_, phase, _, _) in enumerate(taus):
        ph = mdl.phases[phase]
        if ph.kind == "contacts":
            wrench = max(wrench, nnls(ph.generators, w[i], maxiter=50 * ph.generators.shape[1])[1])
        elif ph.kind == "flight":
            wrench = max(wrench, np.abs(w[i]).max())
        elif ph.kind == "rows":
            H, h = ph.rows
            wrench = max(wrench, np.max(H @ w[i] - h / weight, initial=0.0))
        if ph.kinematics is not None:
            A, b = ph.kinematics
            rest = max(rest, np.max(A @ c[i] - b, initial=0.0))
        if mdl.region is not None:
            rest = max(rest, np.max(mdl.region[0] - c[i]), np.max(c[i] - mdl.region[1]))
        if mdl.max_velocity is not None:
            rest = max(rest, np.abs(dc[i]).max() - mdl.max_velocity)
        if mdl.max_acceleration is not None:
            rest = max(rest, np.abs(ddc[i]).max() - mdl.max_acceleration)
    return {"wrench": float(wrench), "other": float(max(rest, 0.0))}
