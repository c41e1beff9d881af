"""`hpp_centroidal_dynamics`'s Python API, answered by croc.

A planner written against the reference implementation changes one line,

    from hpp_centroidal_dynamics import Equilibrium, EquilibriumAlgorithm   # before
    from croc.compat.centroidal_dynamics import Equilibrium, EquilibriumAlgorithm

and keeps its calls. `Equilibrium` holds one stance: its mass, and, after
`setNewContacts`, its contact points' friction pyramids. With
`EQUILIBRIUM_ALGORITHM_PP` (the algorithm `hpp_bezier_com_traj` needs) the
contact wrench cone is computed by croc's kernel (`croc.cone`, the double
description the reference gets from cdd, equal facets), so it is the cone
croc's own solves use.

Conventions kept from the reference: points and normals are rows ((k, 3)
arrays), the pyramid has four generators with the reference's tangents
(`docs/MATH.md` section 3), gravity is fixed at (0, 0, -9.81), and
`getPolytopeInequalities` returns the rows `H w_gi <= h` on the
*gravito-inertial* wrench (the opposite of the contact wrench croc's
`cone` bounds), normalised.

What differs is listed in croc-py/README.md ("Coming from the reference's
Python API"): only four generators per contact, `computeEquilibriumRobustness`
solved by an exact simplex here (the reference uses qpOASES or CLP).
"""

from __future__ import annotations

import enum
import math
import operator
from typing import Any, Tuple

import numpy as np
import numpy.typing as npt

from .. import cone as _cone

__all__ = [
    "Equilibrium",
    "EquilibriumAlgorithm",
    "LP_status",
    "SolverLP",
    "SOLVER_LP_QPOASES",
    "SOLVER_LP_CLP",
    "EQUILIBRIUM_ALGORITHM_LP",
    "EQUILIBRIUM_ALGORITHM_LP2",
    "EQUILIBRIUM_ALGORITHM_DLP",
    "EQUILIBRIUM_ALGORITHM_PP",
    "EQUILIBRIUM_ALGORITHM_IP",
    "EQUILIBRIUM_ALGORITHM_DIP",
    "LP_STATUS_UNKNOWN",
    "LP_STATUS_OPTIMAL",
    "LP_STATUS_INFEASIBLE",
    "LP_STATUS_UNBOUNDED",
    "LP_STATUS_MAX_ITER_REACHED",
    "LP_STATUS_ERROR",
]


class SolverLP(enum.IntEnum):
    """The LP solver the reference would use (qpOASES, or CLP when it was
    built with it, as its 9.0.2 wheel is). Accepted and remembered; croc's
    robustness LP is its own simplex, so it changes nothing."""

    SOLVER_LP_QPOASES = 0
    SOLVER_LP_CLP = 1


class EquilibriumAlgorithm(enum.IntEnum):
    """How an `Equilibrium` represents its stance. `PP` (polytope
    projection: the cone's facets) is what trajectory problems need; the
    LP variants keep only the generators (for the robustness LP); `IP`
    and `DIP` are not implemented by the reference either."""

    EQUILIBRIUM_ALGORITHM_LP = 0
    EQUILIBRIUM_ALGORITHM_LP2 = 1
    EQUILIBRIUM_ALGORITHM_DLP = 2
    EQUILIBRIUM_ALGORITHM_PP = 3
    EQUILIBRIUM_ALGORITHM_IP = 4
    EQUILIBRIUM_ALGORITHM_DIP = 5


class LP_status(enum.IntEnum):  # noqa: N801 (the reference's name)
    """An LP's outcome, the reference's codes."""

    LP_STATUS_UNKNOWN = -1
    LP_STATUS_OPTIMAL = 0
    LP_STATUS_INFEASIBLE = 1
    LP_STATUS_UNBOUNDED = 2
    LP_STATUS_MAX_ITER_REACHED = 3
    LP_STATUS_ERROR = 4


# The reference's boost.python enums also export their values at module
# level (`hpp_centroidal_dynamics.EQUILIBRIUM_ALGORITHM_PP`).
SOLVER_LP_QPOASES = SolverLP.SOLVER_LP_QPOASES
SOLVER_LP_CLP = SolverLP.SOLVER_LP_CLP
EQUILIBRIUM_ALGORITHM_LP = EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_LP
EQUILIBRIUM_ALGORITHM_LP2 = EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_LP2
EQUILIBRIUM_ALGORITHM_DLP = EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_DLP
EQUILIBRIUM_ALGORITHM_PP = EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP
EQUILIBRIUM_ALGORITHM_IP = EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_IP
EQUILIBRIUM_ALGORITHM_DIP = EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_DIP
LP_STATUS_UNKNOWN = LP_status.LP_STATUS_UNKNOWN
LP_STATUS_OPTIMAL = LP_status.LP_STATUS_OPTIMAL
LP_STATUS_INFEASIBLE = LP_status.LP_STATUS_INFEASIBLE
LP_STATUS_UNBOUNDED = LP_status.LP_STATUS_UNBOUNDED
LP_STATUS_MAX_ITER_REACHED = LP_status.LP_STATUS_MAX_ITER_REACHED
LP_STATUS_ERROR = LP_status.LP_STATUS_ERROR

#: hpp-centroidal-dynamics fixes gravity.
GRAVITY = np.array([0.0, 0.0, -9.81])

# How far from unit length a normal may be (the reference's tolerance).
_NORMAL_TOLERANCE = 1e-4


def _vector3(value: Any, name: str) -> npt.NDArray[np.float64]:
    """A 3-vector as a float array; the reference's converter (eigenpy)
    refuses anything else with a TypeError (boost.python's ArgumentError)."""
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: expected 3 numbers, found {value!r}") from e
    if v.size != 3 or v.ndim > 2 or (v.ndim == 2 and 1 not in v.shape):
        raise TypeError(f"{name}: expected 3 numbers (shape (3,)), found shape {v.shape}")
    return v.reshape(3).copy()


def _rows3(value: Any, name: str) -> npt.NDArray[np.float64]:
    """A (k, 3) array of points or normals, one a row (the reference's
    layout). A (3, k) array with k != 3 is named as the wrong layout
    rather than read as something else."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: expected a (k, 3) array, one point a row") from e
    if a.ndim == 1 and a.size == 3:
        a = a.reshape(1, 3)
    if a.ndim != 2 or a.shape[1] != 3:
        hint = " (points are rows: transpose it)" if a.ndim == 2 and a.shape[0] == 3 else ""
        raise TypeError(f"{name}: expected a (k, 3) array, one point a row; found shape {a.shape}{hint}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: not finite")
    return a.copy()


def tangents(n: npt.NDArray[np.float64]) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The friction tangents of a unit normal, croc's and the reference's
    convention (docs/MATH.md section 3): t1 = n x e_y, or n x e_x when n
    is along e_y; t2 = n x t1; both normalised."""
    t1 = np.cross(n, [0.0, 1.0, 0.0])
    if np.linalg.norm(t1) < 1e-5:
        t1 = np.cross(n, [1.0, 0.0, 0.0])
    t2 = np.cross(n, t1)
    return t1 / np.linalg.norm(t1), t2 / np.linalg.norm(t2)


def gravito_inertial_generators(
    points: npt.NDArray[np.float64], normals: npt.NDArray[np.float64], mu: float
) -> Tuple[npt.NDArray[np.float64], float]:
    """The (6, 4 k) generators of the gravito-inertial wrench, as the
    reference builds them (`-[u; p x u]` for each pyramid edge `u`, four a
    contact, in its order), and the coefficient converting the robustness
    b0 to e_max (the distance from the sum of one pyramid's edges to its
    first edge)."""
    if len(points) == 0:
        return np.zeros((6, 0)), 0.0
    columns = []
    edges = np.zeros((4, 3))
    for p, n in zip(points, normals):
        t1, t2 = tangents(n)
        theta = math.pi / 4 + np.arange(4) * math.pi / 2
        edges = n + mu * np.outer(np.sin(theta), t1) + mu * np.outer(np.cos(theta), t2)
        edges /= np.linalg.norm(edges, axis=1, keepdims=True)
        columns.append(np.hstack([-edges, -np.cross(p, edges)]))
    coefficient = float(np.linalg.norm(np.cross(edges.sum(axis=0), edges[0])))
    return np.vstack(columns).T.copy(), coefficient


def _croc_contacts(points: npt.NDArray[np.float64], normals: npt.NDArray[np.float64], mu: float) -> list:
    """The contacts in croc's form, points sharing a normal in one entry
    (croc reads them faster, and the cone is the same)."""
    groups: dict = {}
    for p, n in zip(points.tolist(), normals.tolist()):
        groups.setdefault(tuple(n), []).append(p)
    return [{"points": ps, "normal": list(n), "mu": mu} for n, ps in groups.items()]


class Equilibrium:
    """One stance (the reference's `centroidal_dynamics::Equilibrium`):
    a name, a mass and, after `setNewContacts`, the contacts' cone.

    Equilibrium(name, mass, generatorsPerContact, solver_type=SOLVER_LP_QPOASES,
                useWarmStart=True, max_num_cdd_trials=0, canonicalize_cdd_matrix=False)

    `generatorsPerContact` must be 4: croc's friction pyramid is the
    four-sided one (the reference's default and the only one its
    trajectory library was written for). The cdd options are accepted and
    kept; croc's double description is exact enough not to need retries."""

    def __init__(
        self,
        name: str,
        mass: float,
        generatorsPerContact: int,  # noqa: N803 (the reference's names)
        solver_type: SolverLP = SolverLP.SOLVER_LP_QPOASES,
        useWarmStart: bool = True,  # noqa: N803
        max_num_cdd_trials: int = 0,
        canonicalize_cdd_matrix: bool = False,
    ) -> None:
        if not isinstance(name, str):
            raise TypeError(f"name: expected a str, found {type(name).__name__}")
        try:
            mass = float(mass)
            generators = operator.index(generatorsPerContact)
            solver = SolverLP(operator.index(solver_type))
            max_trials = operator.index(max_num_cdd_trials)
        except (TypeError, ValueError) as e:
            raise TypeError(f"Equilibrium(name, mass, generatorsPerContact, ...): {e}") from e
        if not (math.isfinite(mass) and mass > 0.0):
            raise ValueError(f"mass: must be positive and finite, found {mass}")
        if generators != 4:
            # The reference raises 0..2 to 3 and accepts any count; croc's
            # cones are built on the four-sided pyramid only.
            raise NotImplementedError(
                f"generatorsPerContact: croc's friction pyramid has 4 generators, found {generators}"
            )
        self._name = name
        self._mass = mass
        self._generators_per_contact = generators
        self._solver = solver
        self._warm_start = bool(useWarmStart)
        self._max_trials = max_trials
        self._canonicalize = bool(canonicalize_cdd_matrix)
        self._algorithm = EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP
        # Set by setNewContacts.
        self._points = np.zeros((0, 3))
        self._normals = np.zeros((0, 3))
        self._mu = 0.0
        # The cone as croc bounds the contact wrench: H w_contact <= h,
        # rows normalised (PP only).
        self._H: npt.NDArray[np.float64] | None = None
        self._h: npt.NDArray[np.float64] | None = None
        self._G: npt.NDArray[np.float64] | None = None
        self._b0_to_emax = 0.0
        self._cone_lists: Any = None

    # The reference's small accessors.

    def useWarmStart(self) -> bool:  # noqa: N802
        """Whether the LP solver warm-starts (kept, not used: croc's LP is
        a simplex from scratch)."""
        return self._warm_start

    def setUseWarmStart(self, useWarmStart: bool) -> None:  # noqa: N802, N803
        """Sets the warm-start flag `useWarmStart()` returns."""
        self._warm_start = bool(useWarmStart)

    def getName(self) -> str:  # noqa: N802
        """The name given at construction."""
        return self._name

    def getAlgorithm(self) -> EquilibriumAlgorithm:  # noqa: N802
        """The algorithm of the last `setNewContacts` (PP before any)."""
        return self._algorithm

    def __repr__(self) -> str:
        return (
            f"Equilibrium({self._name!r}, mass={self._mass}, contacts={len(self._points)}, "
            f"algorithm={self._algorithm.name})"
        )

    def __copy__(self) -> "Equilibrium":
        # `ContactData`s added to a `ProblemData` hold a copy (the
        # reference copies the C++ object): changing the stance afterwards
        # does not change the problem.
        other = Equilibrium.__new__(Equilibrium)
        other.__dict__.update(self.__dict__)
        return other

    def setNewContacts(  # noqa: N802
        self,
        contactPoints: Any,  # noqa: N803
        contactNormals: Any,  # noqa: N803
        frictionCoefficient: float,  # noqa: N803
        alg: EquilibriumAlgorithm,
    ) -> bool:
        """Sets the stance: contact points and their unit normals as (k, 3)
        arrays (one contact a row), one friction coefficient, and the
        algorithm. Returns False, as the reference does, when a normal is
        not of unit length (within 1e-4) or the algorithm is IP or DIP
        (not implemented there either); with PP, computes the cone (croc's
        double description of the pyramids' generators)."""
        points = _rows3(contactPoints, "contactPoints")
        normals = _rows3(contactNormals, "contactNormals")
        if len(points) != len(normals):
            raise ValueError(
                f"contactPoints has {len(points)} rows and contactNormals {len(normals)}: one normal per point"
            )
        try:
            mu = float(frictionCoefficient)
            algorithm = EquilibriumAlgorithm(operator.index(alg))
        except (TypeError, ValueError) as e:
            raise TypeError(f"setNewContacts(points, normals, mu, alg): {e}") from e
        if algorithm in (
            EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_IP,
            EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_DIP,
        ):
            return False
        self._algorithm = algorithm
        if np.any(np.abs(np.linalg.norm(normals, axis=1) - 1.0) > _NORMAL_TOLERANCE):
            return False
        self._points, self._normals, self._mu = points, normals, mu
        # The generators are for the robustness LP only: built when it asks.
        self._G = None
        self._H = self._h = None
        self._cone_lists = None
        if algorithm == EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP:
            if len(points) == 0:
                return False
            H, h, _ = _cone(_croc_contacts(points, normals, mu))
            self._H, self._h = np.asarray(H, dtype=float), np.asarray(h, dtype=float)
        return True

    def _generators(self) -> Tuple[npt.NDArray[np.float64], float]:
        if self._G is None:
            self._G, self._b0_to_emax = gravito_inertial_generators(self._points, self._normals, self._mu)
        return self._G, self._b0_to_emax

    def getPolytopeInequalities(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:  # noqa: N802
        """The cone as `(H, h)` with `H w <= h` on the gravito-inertial
        wrench `w = -(contact wrench)`, rows normalised (the reference's
        sign; `h` is 0 for contact points). Without PP contacts, the
        reference's placeholder: a 6 x 6 zero matrix and a zero vector."""
        if self._H is None or self._h is None:
            return np.zeros((6, 6)), np.zeros(6)
        return -self._H.copy(), self._h.copy()

    def _contact_cone(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]] | None:
        """The cone on the contact wrench (croc's sign), or None without
        PP contacts: what bezier_com_traj hands to croc."""
        if self._H is None or self._h is None:
            return None
        return self._H, self._h

    def _cone_as_lists(self, lowered: float = 0.0) -> Tuple[list, list] | None:
        """`_contact_cone` as lists, its right-hand sides lowered by
        `lowered`, converted once per value (croc reads lists a little
        faster than arrays, and a stance serves many solves)."""
        if self._H is None or self._h is None:
            return None
        if self._cone_lists is None:
            self._cone_lists = (self._H.tolist(), {})
        H, rhs = self._cone_lists
        if lowered not in rhs:
            if len(rhs) > 8:
                rhs.clear()
            rhs[lowered] = (self._h - lowered).tolist()
        return H, rhs[lowered]

    def computeEquilibriumRobustness(  # noqa: N802
        self, com: Any, acc: Any = None
    ) -> Tuple[LP_status, float]:
        """`(status, robustness)`: how far inside the friction pyramids the
        contact forces can stay while holding the CoM at `com` with
        acceleration `acc` (0 by default), as the reference's LP, LP2 and
        DLP algorithms define it: the largest `b0` with `G (b + b0) = D c
        + d`, `b >= 0` (the generators' smallest coefficient), converted to
        a force (`e_max`). Negative when the stance cannot hold the CoM.
        With PP the reference does not implement it: `(LP_STATUS_ERROR, nan)`."""
        c = _vector3(com, "com")
        a = np.zeros(3) if acc is None else _vector3(acc, "acc")
        G, b0_to_emax = self._generators()
        if G.shape[1] == 0:
            return LP_status.LP_STATUS_INFEASIBLE, math.nan
        if self._algorithm not in (
            EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_LP,
            EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_LP2,
            EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_DLP,
        ):
            return LP_status.LP_STATUS_ERROR, math.nan
        # The gravito-inertial wrench to produce: m (g - acc) and its moment.
        f = self._mass * (GRAVITY - a)
        target = np.concatenate([f, np.cross(c, f)])
        status, b0 = _max_uniform_coefficient(G, target)
        if status != LP_status.LP_STATUS_OPTIMAL:
            return status, math.nan
        return status, b0 * b0_to_emax

    def checkRobustEquilibrium(self, com: Any) -> Tuple[LP_status, bool]:  # noqa: N802
        """`(status, equilibrium)`: whether the CoM at rest at `com` is in
        static equilibrium, by the cone's facets (PP only, as in the
        reference; otherwise `(LP_STATUS_ERROR, False)`)."""
        c = _vector3(com, "com")
        if len(self._points) == 0:
            return LP_status.LP_STATUS_OPTIMAL, False
        if self._H is None or self._h is None:
            return LP_status.LP_STATUS_ERROR, False
        f = self._mass * (-GRAVITY)  # the contact wrench holding the CoM at rest
        w = np.concatenate([f, np.cross(c, f)])
        return LP_status.LP_STATUS_OPTIMAL, bool(np.all(self._H @ w - self._h <= 0.0))


def _max_uniform_coefficient(G: npt.NDArray[np.float64], w: npt.NDArray[np.float64]) -> Tuple[LP_status, float]:
    """max b0 subject to G (b + b0 1) = w, b >= 0 (the reference's LP2),
    by a dense two-phase simplex with Bland's rule (six equality rows,
    a few dozen columns: exact pivoting, no tolerance tuning needed
    beyond 1e-9 on the reduced costs)."""
    m = G.shape[1]
    s = G @ np.ones(m)
    # Variables: b (m), b0+ , b0- ; all >= 0.
    A = np.hstack([G, s[:, None], -s[:, None]])
    rhs = w.astype(float).copy()
    neg = rhs < 0
    A[neg] *= -1
    rhs[neg] *= -1
    rows, cols = A.shape
    cost = np.zeros(cols)
    cost[m] = -1.0
    cost[m + 1] = 1.0
    # Phase 1: artificials.
    tableau = np.hstack([A, np.eye(rows), rhs[:, None]])
    basis = list(range(cols, cols + rows))
    phase1 = np.concatenate([np.zeros(cols), np.ones(rows)])
    status = _simplex(tableau, basis, phase1, cols + rows)
    if status != LP_status.LP_STATUS_OPTIMAL:
        return status, math.nan
    if tableau[:, -1] @ phase1[basis] > 1e-9 * max(1.0, float(np.abs(w).max())):
        return LP_status.LP_STATUS_INFEASIBLE, math.nan
    # Drive artificials out of the basis where possible, then phase 2.
    for r, var in enumerate(basis):
        if var >= cols:
            pivots = [j for j in range(cols) if abs(tableau[r, j]) > 1e-12]
            if pivots:
                _pivot(tableau, basis, r, pivots[0])
    keep = [r for r, var in enumerate(basis) if var < cols]
    tableau = np.hstack([tableau[keep][:, :cols], tableau[keep][:, -1:]])
    basis = [basis[r] for r in keep]
    status = _simplex(tableau, basis, cost, cols)
    if status != LP_status.LP_STATUS_OPTIMAL:
        return status, math.nan
    x = np.zeros(cols)
    x[basis] = tableau[:, -1]
    return LP_status.LP_STATUS_OPTIMAL, float(x[m] - x[m + 1])


def _pivot(tableau: npt.NDArray[np.float64], basis: list, r: int, j: int) -> None:
    tableau[r] /= tableau[r, j]
    for i in range(len(tableau)):
        if i != r and tableau[i, j] != 0.0:
            tableau[i] -= tableau[i, j] * tableau[r]
    basis[r] = j


def _simplex(tableau: npt.NDArray[np.float64], basis: list, cost: npt.NDArray[np.float64], n: int) -> LP_status:
    """Minimises cost . x over the tableau's first n columns, in place."""
    for _ in range(50 * (n + len(basis))):
        reduced = cost[:n] - cost[basis] @ tableau[:, :n]
        entering = next((j for j in range(n) if reduced[j] < -1e-9), None)
        if entering is None:
            return LP_status.LP_STATUS_OPTIMAL
        column = tableau[:, entering]
        ratios = [
            (tableau[i, -1] / column[i], basis[i], i) for i in range(len(basis)) if column[i] > 1e-12
        ]
        if not ratios:
            return LP_status.LP_STATUS_UNBOUNDED
        _, _, r = min(ratios)
        _pivot(tableau, basis, r, entering)
    return LP_status.LP_STATUS_MAX_ITER_REACHED
