"""`hpp_bezier_com_traj`'s Python API, answered by croc.

A planner written against the reference implementation changes its
imports,

    from hpp_bezier_com_traj import ProblemData, ContactData, computeCOMTraj      # before
    from croc.compat.bezier_com_traj import ProblemData, ContactData, computeCOMTraj

and keeps its calls: the same classes, attributes, defaults, flags and
errors (RuntimeError where the reference raises one). Each call is handed
to croc as the problem the reference solves, not a similar one:

- `computeCOMTraj(pData, Ts, timeStep)`: a transition over
  `len(Ts)` phases with the reference's curve for `constraints_.flag_`
  (the degree that leaves one free control point; the same control points,
  docs/MATH.md section 4), the phases' cones as their `Equilibrium`
  computed them, each row tightened by `reduce_h_` as the reference
  tightens it (before the rows are normalised in the free point), its
  kinematic rows, and its acceleration bound: in the continuous
  formulation on the acceleration's control points whatever
  `constrainAcceleration_` says, and, as the reference forms those points,
  in the curve's normalised time (`maxAcceleration_ / T^2` in m/s^2); in
  the discretized one at the samples, in m/s^2, only when asked. The
  capture cubic (`INIT_POS | INIT_VEL | END_VEL`) has its wrench elevated
  by one degree, as the reference writes it. `timeStep > 0` is the reference's
  sampling (every phase's start, every `timeStep`, its end);
  otherwise the continuous formulation (every phase's control points).
- the cost is the reference's: its `ACCELERATION` is a *sum* of `|ddc|^2`
  over samples (7 a phase in the continuous formulation, the time steps in
  the discretized one), `DISTANCE_TRAVELED` is `|y - (c0 + c1) / 2|^2`.
  Both are isotropic in the free point `y` (`|y - y*|^2` up to a factor and
  a constant), so their minimiser over the feasible set is the point of
  that set nearest `y*`. This module computes `y*` from the reference's
  curve and gives croc that cost, `free_point = y*` (`|y - y*|^2`), for
  every set of constraints: the same minimiser as the reference's. The
  reported `cost` is the reference's number: its QP's objective
  `y^T H y / 2 + g^T y` (without the constant, hence often negative).
- `zeroStepCapturability(eq, c0, dc0, l0, useAngMomentum, T, timeStep)`:
  the reference's 0-step problem, its cubic `c0, c0 + T dc0 / 3, y, y`
  (at rest at the end, the acceleration free) with its wrench elevated by
  one degree (five control points), or sampled at `int(T / timeStep) + 1`
  evenly spaced times, minimising `|y - c0|`; the cost reported is that
  distance, as the reference reports it. Not croc's `zero_step`, which
  also stops the acceleration (another problem: it disagrees with the
  reference on some captures).

Not available (a NotImplementedError, which is a RuntimeError): the
angular-momentum 0-step (`useAngMomentum=True`), the flags with several
free variables (`TWO_FREE_VAR` ...), and the end-effector functions.
The remaining differences are listed in croc-py/README.md.
"""

from __future__ import annotations

import copy
import enum
import math
import operator
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

from .. import Scenario as _Scenario
from .. import Solution as _Solution
from .. import solve as _solve
from . import _curves
from .centroidal_dynamics import Equilibrium, _rows3, _vector3

__all__ = [
    "ConstraintFlag",
    "Constraints",
    "ContactData",
    "CostFunction",
    "GIWCRepresentation",
    "ProblemData",
    "ResultData",
    "ResultDataCOMTraj",
    "SolverType",
    "computeCOMTraj",
    "zeroStepCapturability",
    "SOLVER_QUADPROG",
    "ACCELERATION",
    "DISTANCE_TRAVELED",
    "TARGET_END_VELOCITY",
    "UNKNOWN_COST",
    "DOUBLE_DESCRIPTION",
    "FORCE",
    "UNKNOWN_REPRESENTATION",
    "INIT_POS",
    "INIT_VEL",
    "INIT_ACC",
    "INIT_JERK",
    "END_POS",
    "END_VEL",
    "END_ACC",
    "END_JERK",
    "ONE_FREE_VAR",
    "TWO_FREE_VAR",
    "THREE_FREE_VAR",
    "FOUR_FREE_VAR",
    "FIVE_FREE_VAR",
    "UNKNOWN",
]


class CostFunction(enum.IntEnum):
    """The reference's costs (`ProblemData.costFunction_`)."""

    ACCELERATION = 0x1
    DISTANCE_TRAVELED = 0x2
    TARGET_END_VELOCITY = 0x4
    UNKNOWN_COST = 0x8


class GIWCRepresentation(enum.IntEnum):
    """How the reference writes the dynamics: the cone's facets (double
    description) or the contact forces as unknowns. The feasible set is the
    same (the facets are exact); the reference applies `reduce_h_` only to
    the facets, so `FORCE` here means the untightened cone."""

    DOUBLE_DESCRIPTION = 0x1
    FORCE = 0x2
    UNKNOWN_REPRESENTATION = 0x4


class SolverType(enum.IntEnum):
    """The QP solver. croc has one; `SOLVER_QUADPROG` (the reference's
    default and the only one its wheel ships besides GLPK, which it builds
    without) is accepted."""

    SOLVER_QUADPROG = 0x1


class ConstraintFlag(enum.IntFlag):
    """Which boundary conditions the curve meets (`Constraints.flag_`),
    combined with `|`."""

    INIT_POS = 0x1
    INIT_VEL = 0x2
    INIT_ACC = 0x4
    END_POS = 0x8
    END_VEL = 0x10
    END_ACC = 0x20
    INIT_JERK = 0x40
    END_JERK = 0x80
    ONE_FREE_VAR = 0x0
    TWO_FREE_VAR = 0x100
    THREE_FREE_VAR = 0x200
    FOUR_FREE_VAR = 0x400
    FIVE_FREE_VAR = 0x800
    UNKNOWN = 0x1000


# The enums' values at module level, as boost.python's export_values() puts them.
SOLVER_QUADPROG = SolverType.SOLVER_QUADPROG
ACCELERATION = CostFunction.ACCELERATION
DISTANCE_TRAVELED = CostFunction.DISTANCE_TRAVELED
TARGET_END_VELOCITY = CostFunction.TARGET_END_VELOCITY
UNKNOWN_COST = CostFunction.UNKNOWN_COST
DOUBLE_DESCRIPTION = GIWCRepresentation.DOUBLE_DESCRIPTION
FORCE = GIWCRepresentation.FORCE
UNKNOWN_REPRESENTATION = GIWCRepresentation.UNKNOWN_REPRESENTATION
INIT_POS = ConstraintFlag.INIT_POS
INIT_VEL = ConstraintFlag.INIT_VEL
INIT_ACC = ConstraintFlag.INIT_ACC
INIT_JERK = ConstraintFlag.INIT_JERK
END_POS = ConstraintFlag.END_POS
END_VEL = ConstraintFlag.END_VEL
END_ACC = ConstraintFlag.END_ACC
END_JERK = ConstraintFlag.END_JERK
ONE_FREE_VAR = ConstraintFlag.ONE_FREE_VAR
TWO_FREE_VAR = ConstraintFlag.TWO_FREE_VAR
THREE_FREE_VAR = ConstraintFlag.THREE_FREE_VAR
FOUR_FREE_VAR = ConstraintFlag.FOUR_FREE_VAR
FIVE_FREE_VAR = ConstraintFlag.FIVE_FREE_VAR
UNKNOWN = ConstraintFlag.UNKNOWN

_F = ConstraintFlag
# The reference's curves with one free control point, by their flags, and
# croc's names for the same constraints (croc picks the same degree and
# control points: docs/MATH.md section 4).
_VARIANTS: Dict[int, List[str]] = {
    int(_F.INIT_POS | _F.INIT_VEL | _F.END_POS): ["init_pos", "init_vel", "end_pos"],
    int(_F.INIT_POS | _F.INIT_VEL | _F.END_VEL): ["init_pos", "init_vel", "end_vel"],
    int(_F.INIT_POS | _F.INIT_VEL | _F.END_VEL | _F.END_POS): ["init_pos", "init_vel", "end_vel", "end_pos"],
    int(_F.INIT_POS | _F.INIT_VEL | _F.INIT_ACC): ["init_pos", "init_vel", "init_acc"],
    int(_F.INIT_POS | _F.INIT_VEL | _F.INIT_ACC | _F.END_POS): ["init_pos", "init_vel", "init_acc", "end_pos"],
    int(_F.INIT_POS | _F.INIT_VEL | _F.INIT_ACC | _F.END_VEL | _F.END_POS): [
        "init_pos",
        "init_vel",
        "init_acc",
        "end_vel",
        "end_pos",
    ],
    int(_F.INIT_POS | _F.INIT_VEL | _F.INIT_ACC | _F.END_ACC | _F.END_VEL | _F.END_POS): [
        "init_pos",
        "init_vel",
        "init_acc",
        "end_acc",
        "end_vel",
        "end_pos",
    ],
}
_INIT = [("c", "c0_", "init_pos"), ("dc", "dc0_", "init_vel"), ("ddc", "ddc0_", "init_acc")]
_GOAL = [("c", "c1_", "end_pos"), ("dc", "dc1_", "end_vel"), ("ddc", "ddc1_", "end_acc")]
# The reference's jerk-constrained curve (degree 8): croc generates no
# variant with both jerks.
_JERKS = int(_F.INIT_POS | _F.INIT_VEL | _F.INIT_ACC | _F.INIT_JERK | _F.END_JERK | _F.END_ACC | _F.END_VEL | _F.END_POS)
_CAPTURE = int(_F.INIT_POS | _F.INIT_VEL | _F.END_VEL)
_SEVERAL_FREE = int(_F.TWO_FREE_VAR | _F.THREE_FREE_VAR | _F.FOUR_FREE_VAR | _F.FIVE_FREE_VAR)

# The reference's sampling of its acceleration cost in the continuous
# formulation (a fixed 7 points a phase).
_COST_SAMPLES_PER_PHASE = 7


# --- the data classes ------------------------------------------------------


class Constraints:
    """The boundary flags and bounds of a problem (the reference's
    defaults: `INIT_POS | INIT_VEL | END_VEL | END_POS`, no acceleration
    constraint asked for, a 10 m/s^2 bound, rows tightened by 1e-3)."""

    def __init__(self) -> None:
        self._flag = int(_F.INIT_POS | _F.INIT_VEL | _F.END_VEL | _F.END_POS)
        self._constrain_acceleration = False
        self._max_acceleration = 10.0
        self._reduce_h = 1e-3

    @property
    def flag_(self) -> int:
        """The `ConstraintFlag`s, or-ed (an int, as the reference returns it)."""
        return self._flag

    @flag_.setter
    def flag_(self, value: int) -> None:
        self._flag = _int(value, "flag_")

    @property
    def constrainAcceleration_(self) -> bool:  # noqa: N802 (the reference's names)
        """Bound the acceleration at the samples (discretized formulation
        only: the continuous one always bounds it, as the reference does)."""
        return self._constrain_acceleration

    @constrainAcceleration_.setter
    def constrainAcceleration_(self, value: bool) -> None:  # noqa: N802
        self._constrain_acceleration = bool(value)

    @property
    def maxAcceleration_(self) -> float:  # noqa: N802
        """The componentwise acceleration bound, m/s^2."""
        return self._max_acceleration

    @maxAcceleration_.setter
    def maxAcceleration_(self, value: float) -> None:  # noqa: N802
        self._max_acceleration = _float(value, "maxAcceleration_")

    @property
    def reduce_h_(self) -> float:
        """Subtracted from every normalised cone row's right-hand side
        (a robustness margin in the reference's units, not metres)."""
        return self._reduce_h

    @reduce_h_.setter
    def reduce_h_(self, value: float) -> None:
        self._reduce_h = _float(value, "reduce_h_")

    def __repr__(self) -> str:
        return (
            f"Constraints(flag_={ConstraintFlag(self._flag)!r}, constrainAcceleration_={self._constrain_acceleration}, "
            f"maxAcceleration_={self._max_acceleration}, reduce_h_={self._reduce_h})"
        )


class ContactData:
    """One contact phase: its `Equilibrium` (the stance, held by
    reference: changing it changes this phase until the phase is added to
    a `ProblemData`, which copies it) and optional kinematic rows
    `Kin c <= kin` and angular-momentum rows."""

    def __init__(self, contactPhase: Equilibrium) -> None:  # noqa: N803
        self._phase: Optional[Equilibrium] = _equilibrium(contactPhase)
        self._kin: Optional[Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]] = None
        self._ang: Optional[Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]] = None

    @property
    def contactPhase_(self) -> Equilibrium:  # noqa: N802
        """The phase's `Equilibrium` (the object itself)."""
        if self._phase is None:
            raise RuntimeError("attribute not defined yet for ContactData")
        return self._phase

    @contactPhase_.setter
    def contactPhase_(self, value: Equilibrium) -> None:  # noqa: N802
        self._phase = _equilibrium(value)

    @property
    def Kin_(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:  # noqa: N802
        """`(Kin, kin)`; RuntimeError when none were set (the reference's error)."""
        if self._kin is None:
            raise RuntimeError("attribute not defined yet for ContactData")
        return self._kin[0].copy(), self._kin[1].copy()

    @property
    def Ang_(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:  # noqa: N802
        """`(Ang, ang)`; RuntimeError when none were set."""
        if self._ang is None:
            raise RuntimeError("attribute not defined yet for ContactData")
        return self._ang[0].copy(), self._ang[1].copy()

    def setKinematicConstraints(self, Kin: Any, kin: Any) -> None:  # noqa: N802, N803
        """Kinematic rows `Kin c <= kin` on the CoM during this phase: `Kin`
        (k, 3), `kin` k numbers; RuntimeError when the sizes differ."""
        self._kin = _rows_and_rhs(Kin, kin, "Kinematic")

    def setAngularConstraints(self, Ang: Any, ang: Any) -> None:  # noqa: N802, N803
        """Angular-momentum rows (used by the reference's angular-momentum
        0-step only, which croc.compat does not provide: kept, not used)."""
        self._ang = _rows_and_rhs(Ang, ang, "Angular")

    def __copy__(self) -> "ContactData":
        other = ContactData.__new__(ContactData)
        other._phase = copy.copy(self._phase)
        other._kin = self._kin
        other._ang = self._ang
        return other


class ProblemData:
    """A transition problem: the boundary state (`c0_`, `dc0_`, `ddc0_`,
    `c1_`, `dc1_`, `ddc1_`, zero by default), the phases (`addContact`,
    `clearContacts`), the `constraints_` (a `Constraints`, returned by
    reference), the cost (`ACCELERATION` by default) and the cone's
    representation."""

    def __init__(self) -> None:
        self._state = {k: np.zeros(3) for k in ("c0_", "dc0_", "ddc0_", "c1_", "dc1_", "ddc1_")}
        self._use_angular_momentum = False
        self._cost = CostFunction.ACCELERATION
        self._representation = GIWCRepresentation.DOUBLE_DESCRIPTION
        self._constraints = Constraints()
        self._contacts: List[ContactData] = []

    def _get(self, key: str) -> npt.NDArray[np.float64]:
        return self._state[key].copy()

    def _set(self, key: str, value: Any) -> None:
        self._state[key] = _vector3(value, key)

    c0_ = property(lambda self: self._get("c0_"), lambda self, v: self._set("c0_", v), doc="Initial CoM position.")
    dc0_ = property(lambda self: self._get("dc0_"), lambda self, v: self._set("dc0_", v), doc="Initial velocity.")
    ddc0_ = property(
        lambda self: self._get("ddc0_"), lambda self, v: self._set("ddc0_", v), doc="Initial acceleration."
    )
    c1_ = property(lambda self: self._get("c1_"), lambda self, v: self._set("c1_", v), doc="Final CoM position.")
    dc1_ = property(lambda self: self._get("dc1_"), lambda self, v: self._set("dc1_", v), doc="Final velocity.")
    ddc1_ = property(
        lambda self: self._get("ddc1_"), lambda self, v: self._set("ddc1_", v), doc="Final acceleration."
    )

    @property
    def useAngularMomentum_(self) -> bool:  # noqa: N802
        """Kept, not used by `computeCOMTraj` (nor by the reference's)."""
        return self._use_angular_momentum

    @useAngularMomentum_.setter
    def useAngularMomentum_(self, value: bool) -> None:  # noqa: N802
        self._use_angular_momentum = bool(value)

    @property
    def costFunction_(self) -> CostFunction:  # noqa: N802
        """The cost (`CostFunction`)."""
        return self._cost

    @costFunction_.setter
    def costFunction_(self, value: CostFunction) -> None:  # noqa: N802
        try:
            self._cost = CostFunction(operator.index(value))
        except (TypeError, ValueError) as e:
            raise TypeError(f"costFunction_: expected a CostFunction, found {value!r}") from e

    @property
    def GIWCrepresentation_(self) -> GIWCRepresentation:  # noqa: N802
        """The cone's representation (`GIWCRepresentation`)."""
        return self._representation

    @GIWCrepresentation_.setter
    def GIWCrepresentation_(self, value: GIWCRepresentation) -> None:  # noqa: N802
        try:
            self._representation = GIWCRepresentation(operator.index(value))
        except (TypeError, ValueError) as e:
            raise TypeError(f"GIWCrepresentation_: expected a GIWCRepresentation, found {value!r}") from e

    @property
    def constraints_(self) -> Constraints:
        """The problem's `Constraints` (this object's own: changing it
        changes the problem)."""
        return self._constraints

    @constraints_.setter
    def constraints_(self, value: Constraints) -> None:
        if not isinstance(value, Constraints):
            raise TypeError(f"constraints_: expected a Constraints, found {type(value).__name__}")
        self._constraints = copy.copy(value)

    def addContact(self, contact: ContactData) -> None:  # noqa: N802
        """Appends a phase: a copy of `contact` and of its `Equilibrium`."""
        if not isinstance(contact, ContactData):
            raise TypeError(f"addContact: expected a ContactData, found {type(contact).__name__}")
        self._contacts.append(copy.copy(contact))

    def clearContacts(self) -> None:  # noqa: N802
        """Removes every phase."""
        self._contacts.clear()


class ResultData:
    """A solver's answer: `success`, `cost` and `x` (RuntimeError when
    read from a failed answer, as in the reference)."""

    def __init__(self) -> None:
        self._success = False
        self._cost = -1.0
        self._x = np.zeros(0)

    @property
    def success(self) -> bool:
        """Whether a solution was found."""
        return self._success

    @property
    def cost(self) -> float:
        """The reported cost (-1 when there is none)."""
        return self._cost

    @property
    def x(self) -> npt.NDArray[np.float64]:
        """The free control point (a 3-vector)."""
        if self._x.size == 0:
            raise RuntimeError("attributes not accessible for false resData")
        return self._x.copy()


class ResultDataCOMTraj(ResultData):
    """A trajectory answer: besides `success`, `cost` and `x`, the CoM curve
    `c_of_t` and the angular momentum's rate `dL_of_t` (zero here, as in
    the reference without angular momentum), Bezier curves on [0, T]
    (ndcurves' when it is installed; 0 on [0, 1] for a failed answer)."""

    def __init__(self) -> None:
        super().__init__()
        self._c_of_t: Any = None
        self._dL_of_t: Any = None
        #: croc's own answer behind this one (None for a failed build).
        self.solution: Optional[_Solution] = None

    @property
    def c_of_t(self) -> Any:
        """The CoM's Bezier curve."""
        if self._c_of_t is None:
            self._c_of_t = _curves.zero()
        return self._c_of_t

    @property
    def dL_of_t(self) -> Any:  # noqa: N802
        """The angular momentum's rate (zero)."""
        if self._dL_of_t is None:
            self._dL_of_t = _curves.zero()
        return self._dL_of_t

    def __repr__(self) -> str:
        return f"ResultDataCOMTraj(success={self._success}, cost={self._cost})"


# --- the reference's curve, for its cost --------------------------------


def _control_points(flags: int, T: float, s: Dict[str, npt.NDArray[np.float64]]) -> npt.NDArray[np.float64]:
    """The reference's control points for `flags` as rows `[alpha, b]` (4
    numbers: `P_i = alpha y + b`), from the boundary state (jerks 0: the
    Python ProblemData has none)."""
    f = ConstraintFlag(flags)
    init = [ConstraintFlag.INIT_POS in f, ConstraintFlag.INIT_VEL in f, ConstraintFlag.INIT_ACC in f]
    init.append(ConstraintFlag.INIT_JERK in f)
    end = [ConstraintFlag.END_VEL in f, ConstraintFlag.END_ACC in f, ConstraintFlag.END_JERK in f]
    end_pos = ConstraintFlag.END_POS in f
    n = sum(init) + sum(end) + int(end_pos)
    P: List[Any] = [None] * (n + 1)

    def point(alpha: float, b: Any) -> npt.NDArray[np.float64]:
        return np.concatenate([[alpha], np.asarray(b, dtype=float)])

    zero = np.zeros(3)
    P[0] = point(0.0, s["c0_"])
    if init[1]:
        P[1] = P[0] + point(0.0, T * s["dc0_"] / n)
    if init[2]:
        P[2] = 2 * P[1] - P[0] + point(0.0, T**2 * s["ddc0_"] / (n * (n - 1)))
    if init[3]:
        P[3] = 3 * P[2] - 3 * P[1] + P[0]
    P[n] = point(0.0, s["c1_"]) if end_pos else point(1.0, zero)
    if end[0]:
        P[n - 1] = P[n] - point(0.0, T * s["dc1_"] / n)
    if end[1]:
        P[n - 2] = 2 * P[n - 1] - P[n] + point(0.0, T**2 * s["ddc1_"] / (n * (n - 1)))
    if end[2]:
        P[n - 3] = 3 * P[n - 2] - 3 * P[n - 1] + P[n]
    for i, p in enumerate(P):
        if p is None:
            P[i] = point(1.0, zero)
    return np.array(P)


def _bernstein(n: int, s: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The degree-n Bernstein basis at the fractions s, (len(s), n + 1)."""
    i = np.arange(n + 1)
    comb = np.array([math.comb(n, k) for k in i], dtype=float)
    return comb * s[:, None] ** i * (1.0 - s[:, None]) ** (n - i)


def _acceleration_at(P: npt.NDArray[np.float64], T: float, times: List[float]) -> npt.NDArray[np.float64]:
    """`ddc(t) = beta y + d` at the times, as rows `[beta, d]`."""
    n = len(P) - 1
    if n < 2:
        return np.zeros((len(times), 4))
    D = n * (n - 1) * (P[2:] - 2 * P[1:-1] + P[:-2]) / T**2
    return _bernstein(n - 2, np.minimum(np.asarray(times) / T, 1.0)) @ D


def _cost_samples_continuous(Ts: npt.NDArray[np.float64]) -> List[float]:
    """The reference's cost samples in the continuous formulation: 0, then
    7 evenly spaced a phase, the last replaced by the total duration."""
    times = [0.0]
    t = 0.0
    for d in Ts:
        step = d / _COST_SAMPLES_PER_PHASE
        for _ in range(_COST_SAMPLES_PER_PHASE):
            t += step
            times.append(t)
    times[-1] = float(np.sum(Ts))
    return times


def _cost_samples_discretized(Ts: npt.NDArray[np.float64], dt: float) -> List[float]:
    """The reference's time steps (and cost samples) in the discretized
    formulation: each phase's start, every dt, its end (the boundary twice)."""
    times = []
    current = 0.0
    for d in Ts:
        t = current
        current += d
        while t < current:
            times.append(t)
            t += dt
        times.append(current)
    return times


def _quadratic(
    pd: ProblemData, P: npt.NDArray[np.float64], Ts: npt.NDArray[np.float64], time_step: float
) -> Tuple[float, npt.NDArray[np.float64]]:
    """The reference's cost on y as `(h, g)`: objective `h |y|^2 / 2 + g . y`."""
    s = pd._state
    if pd._cost == CostFunction.DISTANCE_TRAVELED:
        return 1.0, -(s["c0_"] + s["c1_"]) / 2.0
    T = float(np.sum(Ts))
    times = _cost_samples_discretized(Ts, time_step) if time_step > 0 else _cost_samples_continuous(Ts)
    a = _acceleration_at(P, T, times)
    beta, d = a[:, 0], a[:, 1:]
    return float(beta @ beta), beta @ d


def _croc_cost(h: float, g: npt.NDArray[np.float64], own: str) -> Any:
    """A croc cost whose minimiser over the feasible set is that of
    `h |y|^2 / 2 + g . y`: `|y - y*|^2`, centred on `y* = -g / h`. `own`
    is croc's cost when the reference's does not depend on `y` (`h = 0`:
    a curve of degree below 2 has no acceleration)."""
    if h <= 0.0:
        return own
    return {"free_point": (-g / h).tolist()}


# --- the calls -------------------------------------------------------------


def computeCOMTraj(  # noqa: N802 (the reference's name)
    pData: ProblemData,  # noqa: N803
    Ts: Any,  # noqa: N803
    timeStep: float = -1.0,  # noqa: N803
    solver: SolverType = SolverType.SOLVER_QUADPROG,
) -> ResultDataCOMTraj:
    """The CoM trajectory through `pData`'s phases, of durations `Ts`
    (one per phase; RuntimeError otherwise): discretized with `timeStep`
    when it is positive, continuous otherwise. See the module's docstring
    for how the problem is handed to croc."""
    if not isinstance(pData, ProblemData):
        raise TypeError(f"computeCOMTraj: expected a ProblemData, found {type(pData).__name__}")
    durations = np.atleast_1d(np.asarray(Ts, dtype=float))
    if durations.ndim != 1:
        raise TypeError(f"Ts: expected one duration per phase (a vector), found shape {durations.shape}")
    time_step = _float(timeStep, "timeStep")
    if operator.index(solver) != SolverType.SOLVER_QUADPROG:
        raise RuntimeError("Unknown solver type in solver-asbtract")
    if len(durations) != len(pData._contacts):
        raise RuntimeError("Time phase vector has different size than the number of contact phases")
    constraints = pData._constraints
    flags = constraints._flag
    names = _constraint_names(flags, pData)
    cost = pData._cost
    if cost == CostFunction.TARGET_END_VELOCITY:
        # The reference tests `flag_ && END_VEL`: every nonzero flag is
        # refused (croc's own API has this cost: problem.cost.end_velocity).
        raise RuntimeError("Can't use computeCostEndVelocity as cost function when end velocity is a contraint")
    if cost not in (CostFunction.ACCELERATION, CostFunction.DISTANCE_TRAVELED):
        raise RuntimeError("Unknown cost function")
    T = float(np.sum(durations))
    P = _control_points(flags, T, pData._state)
    h, g = _quadratic(pData, P, durations, time_step)
    own = "acceleration" if cost == CostFunction.ACCELERATION else "distance"

    discretized = time_step > 0
    # The reference tightens the facets (double description) only.
    tighten = constraints._reduce_h if (discretized or pData._representation == DOUBLE_DESCRIPTION) else 0.0
    mass = pData._contacts[0].contactPhase_._mass if pData._contacts else 1.0
    phases = [_phase(c, i, max(tighten, 0.0), mass) for i, c in enumerate(pData._contacts)]
    problem: Dict[str, Any] = {
        "kind": "transition",
        "constraints": names,
        "cost": _croc_cost(h, g, own),
        "durations": [durations.tolist()],
    }
    if discretized:
        problem["formulation"] = {"discretized": {"time_step": time_step}}
        if constraints._constrain_acceleration:
            problem["max_acceleration"] = constraints._max_acceleration
    else:
        if flags == _CAPTURE:
            # The reference writes this cubic's wrench with five control
            # points (its degree 3 elevated by one, as in its 0-step).
            problem["formulation"] = {"continuous": {"elevation": 1}}
        # Always, as the reference does in its continuous formulation, and
        # on the acceleration's control points as it forms them: in the
        # curve's normalised time (d2c/ds2, s = t / T, ndcurves' derivative
        # waypoints without their 1 / T^2), so the bound in m/s^2 is
        # maxAcceleration_ / T^2.
        problem["max_acceleration"] = constraints._max_acceleration / T**2
    s = pData._state
    scenario = {
        "schema": 1,
        "robot": {"mass": mass},
        "problem": problem,
        # croc refuses a state field no constraint reads.
        "init": {k: s[f] for k, f, c in _INIT if c in names},
        "goal": {k: s[f] for k, f, c in _GOAL if c in names},
        "phase": phases,
    }
    result = _answer(scenario, T)
    if result._success:
        x = result._x
        result._cost = float(0.5 * h * (x @ x) + g @ x)
    return result


def zeroStepCapturability(  # noqa: N802
    eq: Equilibrium,
    c0: Any,
    dc0: Any,
    l0: Any,
    useAngMomentum: bool,  # noqa: N803
    timeDuration: float,  # noqa: N803
    timeStep: float,  # noqa: N803
    Kin: Any = None,  # noqa: N803
    kin: Any = None,
) -> ResultDataCOMTraj:
    """Can the robot, standing on `eq` with its CoM at `c0` moving at
    `dc0`, come to rest within `timeDuration` without stepping? The
    reference's problem (see the module's docstring); `timeStep > 0`
    samples the wrench at `int(T / timeStep) + 1` times, otherwise its
    control points (elevated by one degree). With `Kin`, `kin`: kinematic
    rows `Kin c <= kin` (croc applies them to every control point of the
    curve, the reference to the free one only: the same unless `c0` or
    `c0 + T dc0 / 3` violates them)."""
    eq = _equilibrium(eq)
    c0v, dc0v, _ = _vector3(c0, "c0"), _vector3(dc0, "dc0"), _vector3(l0, "l0")
    duration = _float(timeDuration, "timeDuration")
    time_step = _float(timeStep, "timeStep")
    if useAngMomentum:
        raise NotImplementedError(
            "zeroStepCapturability with useAngMomentum=True: croc.compat has no counterpart of the "
            "reference's angular-momentum 0-step; croc's own `init_am` variants model it differently"
        )
    cone = eq._cone_as_lists()
    if cone is None:
        raise RuntimeError(f"{eq.getName()}: no contacts set with EQUILIBRIUM_ALGORITHM_PP")
    steps = int(duration / time_step) if time_step > 0 else -1
    formulation: Any = (
        {"discretized": {"points_per_phase": steps + 1}} if steps > 0 else {"continuous": {"elevation": 1}}
    )
    phase: Dict[str, Any] = {"cone": {"H": cone[0], "h": cone[1]}}
    if Kin is not None or kin is not None:
        if Kin is None or kin is None:
            raise TypeError("zeroStepCapturability: Kin and kin go together")
        K, k = _rows_and_rhs(Kin, kin, "Kinematic")
        phase["kinematics"] = {"A": K, "b": k}
    scenario = {
        "schema": 1,
        "robot": {"mass": eq._mass},
        "problem": {
            "kind": "transition",
            "constraints": ["init_pos", "init_vel", "end_vel"],
            # |y - c0|^2 (the end point is free): the reference's cost.
            "cost": "distance",
            "formulation": formulation,
            "durations": [[duration]],
        },
        "init": {"c": c0v, "dc": dc0v},
        "goal": {"dc": [0.0, 0.0, 0.0]},
        "phase": [phase],
    }
    result = _answer(scenario, duration)
    if result._success:
        result._cost = float(np.linalg.norm(c0v - result._x))
    return result


# --- helpers ----------------------------------------------------------------


def _answer(scenario: Dict[str, Any], T: float) -> ResultDataCOMTraj:
    """Solves the scenario; a feasible answer fills the result."""
    solution = _solve(_Scenario.from_dict(scenario))
    result = ResultDataCOMTraj()
    result.solution = solution
    if solution.feasible and solution.free_point is not None:
        result._success = True
        result._x = np.asarray(solution.free_point, dtype=float).copy()
        result._c_of_t = _curves.bezier(solution.control_points, 0.0, T)
        result._dL_of_t = _curves.zero(T)
    return result


def _constraint_names(flags: int, pd: ProblemData) -> List[str]:
    if flags & _SEVERAL_FREE:
        raise NotImplementedError(
            f"flag_ {ConstraintFlag(flags)!r}: croc's curves have one free control point (ONE_FREE_VAR)"
        )
    if flags == _JERKS:
        raise NotImplementedError(f"flag_ {ConstraintFlag(flags)!r}: croc has no curve constraining both jerks")
    names = _VARIANTS.get(flags)
    if names is None:
        raise RuntimeError("Current constraints set are not implemented")
    if flags == _CAPTURE and np.linalg.norm(pd._state["dc1_"]) != 0.0:
        raise RuntimeError("Capturability not implemented for spped different than 0")
    return names


def _phase(contact: ContactData, i: int, tighten: float, mass: float) -> Dict[str, Any]:
    """A croc phase from a ContactData: the cone as rows `H w <= h` on the
    contact wrench, `h` lowered by `mass * reduce_h_` (the reference
    subtracts `reduce_h_` from rows that bound the wrench per unit mass;
    croc's rows bound the wrench itself), and the kinematic rows."""
    eq = contact.contactPhase_
    cone = eq._contact_cone()
    if cone is None:
        raise RuntimeError(f"phase {i} ({eq.getName()}): no contacts set with EQUILIBRIUM_ALGORITHM_PP")
    H, h = eq._cone_as_lists(mass * tighten)  # type: ignore[misc]
    phase: Dict[str, Any] = {"cone": {"H": H, "h": h}}
    if contact._kin is not None:
        phase["kinematics"] = {"A": contact._kin[0], "b": contact._kin[1]}
    return phase


def _equilibrium(value: Any) -> Equilibrium:
    if not isinstance(value, Equilibrium):
        raise TypeError(f"expected an Equilibrium (croc.compat.centroidal_dynamics), found {type(value).__name__}")
    return value


def _rows_and_rhs(A: Any, b: Any, what: str) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    rows = _rows3(A, f"{what} matrix")
    rhs = np.asarray(b, dtype=float).reshape(-1)
    if len(rhs) != len(rows):
        raise RuntimeError("attribute not defined yet for ContactData")
    return rows, rhs


def _float(value: Any, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: expected a number, found {value!r}") from e
    return v


def _int(value: Any, name: str) -> int:
    try:
        return operator.index(value)
    except TypeError as e:
        raise TypeError(f"{name}: expected an int, found {value!r}") from e
