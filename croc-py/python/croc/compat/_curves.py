"""The results' curves: ndcurves' `bezier` when ndcurves is installed (as
the reference returns), else `Bezier`, a small stand-in with the same
calls (evaluation, `derivate`, `compute_derivate`, `min`, `max`, `dim`,
`degree`, `waypoints`), so that code written against ndcurves runs
without it."""

from __future__ import annotations

import importlib
import math
from typing import Any

import numpy as np
import numpy.typing as npt

_ndcurves: Any = None
_looked = False


def ndcurves_module() -> Any:
    """ndcurves, or None when it is not installed (looked up once)."""
    global _ndcurves, _looked
    if not _looked:
        try:
            _ndcurves = importlib.import_module("ndcurves")
        except ImportError:
            _ndcurves = None
        _looked = True
    return _ndcurves


class Bezier:
    """A Bezier curve of points in R^dim on [t_min, t_max], read as ndcurves
    reads it: `waypoints` are columns, `curve(t)` is a (dim,) array, and
    evaluating outside the interval raises ValueError."""

    def __init__(self, waypoints: Any, t_min: float = 0.0, t_max: float = 1.0, mult_t: float = 1.0) -> None:
        w = np.asarray(waypoints, dtype=float)
        if w.ndim != 2 or w.shape[1] < 1:
            raise ValueError(f"waypoints: a (dim, n + 1) array, one point a column; found shape {w.shape}")
        if not (t_max > t_min):
            raise ValueError(f"the interval [{t_min}, {t_max}] is empty")
        self._w = w.copy()
        self._t_min = float(t_min)
        self._t_max = float(t_max)
        self._mult_t = float(mult_t)
        self.degree = w.shape[1] - 1
        self.nbWaypoints = w.shape[1]

    def __call__(self, t: float) -> npt.NDArray[np.float64]:
        s = self._fraction(t)
        n = self.degree
        weights = np.array([math.comb(n, i) * s**i * (1.0 - s) ** (n - i) for i in range(n + 1)])
        return self._mult_t * (self._w @ weights)

    def _fraction(self, t: float) -> float:
        t = float(t)
        span = self._t_max - self._t_min
        if t < self._t_min - 1e-10 * span or t > self._t_max + 1e-10 * span:
            raise ValueError(f"can't evaluate bezier curve, time t = {t} is out of range [{self._t_min}, {self._t_max}]")
        return min(max((t - self._t_min) / span, 0.0), 1.0)

    def compute_derivate(self, order: int) -> "Bezier":
        """The derivative of the given order, itself a Bezier curve."""
        w = self._w
        span = self._t_max - self._t_min
        for _ in range(int(order)):
            n = w.shape[1] - 1
            if n == 0:
                w = np.zeros((w.shape[0], 1))
                break
            w = n * (w[:, 1:] - w[:, :-1]) / span
        return Bezier(w, self._t_min, self._t_max, self._mult_t)

    def derivate(self, t: float, order: int) -> npt.NDArray[np.float64]:
        """The derivative of the given order at t."""
        return self.compute_derivate(order)(t)

    def min(self) -> float:
        return self._t_min

    def max(self) -> float:
        return self._t_max

    def dim(self) -> int:
        return int(self._w.shape[0])

    def waypoints(self) -> npt.NDArray[np.float64]:
        """The control points as columns, (dim, n + 1)."""
        return self._mult_t * self._w.copy()

    def waypointAtIndex(self, index: int) -> npt.NDArray[np.float64]:  # noqa: N802 (ndcurves' name)
        return self._mult_t * self._w[:, index].copy()

    def __repr__(self) -> str:
        return f"Bezier(degree {self.degree}, dim {self.dim()}, on [{self._t_min}, {self._t_max}])"


def bezier(points_as_rows: Any, t_min: float, t_max: float) -> Any:
    """A 3-D Bezier curve from control points given as rows: an
    `ndcurves.bezier` when ndcurves is installed, else a `Bezier`."""
    columns = np.ascontiguousarray(np.asarray(points_as_rows, dtype=float).T)
    nd = ndcurves_module()
    if nd is not None:
        return nd.bezier(columns, float(t_min), float(t_max))
    return Bezier(columns, t_min, t_max)


def zero(t_max: float = 1.0) -> Any:
    """The reference's `bezier_t::zero(3, T)`: the constant 0 on [0, T]."""
    return bezier(np.zeros((1, 3)), 0.0, t_max)
