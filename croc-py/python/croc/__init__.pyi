"""CROC from Python: is there a dynamically feasible centre-of-mass motion
between two contact states? Scenarios follow the `croc` command's schema
(see the repository's README); every answer carries its certificate."""

from os import PathLike
from typing import Any, Iterable, Literal, Sequence, final, overload

import numpy as np
import numpy.typing as npt

__all__ = ["Scenario", "ScenarioError", "Solution", "Status", "cone", "solve", "solve_all"]
__version__: str

Status = Literal["feasible", "infeasible", "iteration_limit", "numerical_error", "undecided"]
"""How a solve ended: feasible and infeasible are verdicts (a curve, a
certificate); the other three are not (an iteration budget spent, a
numerical breakdown, an adaptive budget spent with the candidate feasible
at the samples only)."""

class ScenarioError(ValueError):
    """A scenario (or contact list) the command would reject."""

    field: str
    """The field at fault, named as `croc solve` names it (`robot.mass`,
    `phase[1].contacts[0].mu`, or `file:line:column` for syntax)."""

@final
class Scenario:
    """A validated scenario."""

    def __new__(cls, **tables: Any) -> Scenario:
        """From keyword arguments, one per top-level table (`schema`,
        `robot`, `problem`, `init`, `goal`, `phase`, ...); with none, the
        shipped flat-ground walking step."""
    @staticmethod
    def load(path: str | PathLike[str]) -> Scenario:
        """A scenario file: JSON with a `.json` extension, else TOML."""
    @staticmethod
    def from_toml(text: str, source: str = "<toml>") -> Scenario: ...
    @staticmethod
    def from_json(text: str, source: str = "<json>") -> Scenario: ...
    @staticmethod
    def from_dict(scenario: dict[str, Any]) -> Scenario:
        """The JSON form of the schema as a dict; numpy arrays are accepted
        wherever a list of numbers is."""
    @property
    def kind(self) -> str:
        """`"transition"`, `"zero_step"` or `"one_step"`."""
    @property
    def variant(self) -> str:
        """The curve variant its constraints select."""
    @property
    def phases(self) -> int: ...
    @property
    def durations(self) -> list[list[float]]:
        """The candidate duration combinations, in search order."""
    @property
    def mass(self) -> float: ...
    def solve(self) -> Solution: ...
    def contacts(self, phase: int) -> list[npt.NDArray[np.float64]]:
        """The contacts of phase `phase` as `(k, 3)` arrays: a rectangle's
        corners in order around it, or a contact's points; empty in flight
        or for a cone given by its rows. `IndexError` past the last phase."""
    def to_dict(self) -> dict[str, Any]:
        """The scenario as it was given, in the JSON form of the schema
        (`Scenario.from_dict` reads it back)."""
    def to_json(self) -> str:
        """The same as JSON text (`Scenario.from_json` reads it back)."""
    def replace(self, **tables: Any) -> Scenario:
        """The same scenario with some tables changed, as a JSON merge patch
        (RFC 7396): a dict merges into the table it names key by key, any
        other value replaces it, `None` removes it
        (`s.replace(init={"dc": [0.3, 0, 0]})` keeps `init.c`). Validated as
        a new scenario; errors name the field."""
    def __eq__(self, other: object) -> bool:
        """Whether both validate to the same problem. Scenarios pickle
        (as their JSON), and a copy is the scenario itself."""
    def __copy__(self) -> Scenario: ...
    def __deepcopy__(self, memo: Any) -> Scenario: ...
    def __reduce__(self) -> tuple[Any, tuple[str, str]]: ...

@final
class Solution:
    """The answer to a scenario: the values of `croc solve --json`."""

    @property
    def status(self) -> Status:
        """`"feasible"`, `"infeasible"`, `"iteration_limit"`, `"numerical_error"`
        or `"undecided"` (see `Status`)."""
    @property
    def feasible(self) -> bool: ...
    @property
    def durations(self) -> npt.NDArray[np.float64]:
        """Durations of the answer (s), one per phase."""
    @property
    def winner(self) -> int | None:
        """Index of the winning duration combination."""
    @property
    def free_point(self) -> npt.NDArray[np.float64] | None:
        """The free control point `y` (m), when feasible."""
    @property
    def cost(self) -> float | None:
        """m^2/s^3 for the acceleration integral, m^2 for distances."""
    @property
    def margin(self) -> float | None:
        """How far (m) `y` can move before a contact constraint breaks
        (exactly 0 on the boundary)."""
    @property
    def warnings(self) -> list[str]:
        """What a feasible answer should not say silently (a CoM more than a
        metre below the lowest contact); empty otherwise."""
    @property
    def certificate(self) -> dict[str, Any] | None:
        """For an infeasible answer: `terms` (row, weight, phase, kind,
        point, index), `residual`, `gap` and `reach` (metres from the
        cost's unconstrained optimum within which no free point satisfies
        the rows; None where none does anywhere)."""
    @property
    def refinement(self) -> dict[str, Any] | None:
        """For `refine = "adaptive"`: `rounds`, `pieces`, `sufficient_rows`,
        `necessary_rows` and, when the status is "undecided", `candidate`
        (the free point feasible at the samples), `candidate_curve` and
        `candidate_angular_momentum`."""
    @property
    def angular_momentum(self) -> npt.NDArray[np.float64] | None:
        """With `init_am`: the control points of the angular momentum about
        the CoM, `(3, 3)` in kg m^2/s (`L(0)`, the solved middle point,
        `L(T)`); None otherwise or unless feasible."""
    @property
    def control_points(self) -> npt.NDArray[np.float64]:
        """The whole curve's control points, `(n + 1, 3)` (empty unless feasible)."""
    @property
    def duration(self) -> float:
        """The curve runs on `[0, duration]` (s)."""
    @property
    def phases(self) -> list[dict[str, Any]]:
        """Each phase's piece: `t_min`, `t_max`, `control_points`."""
    @property
    def rows(self) -> int | None: ...
    @property
    def deferred_rows(self) -> int | None:
        """With ``rows_on_demand``: the contact rows checked at the answer and never formed; otherwise 0."""
    @property
    def iterations(self) -> int | None: ...
    @property
    def max_violation(self) -> float | None: ...
    @overload
    def curve(self, t: float) -> npt.NDArray[np.float64]:
        """`c(t)` (m): a 3-vector for one time, `(n, 3)` for a 1-D
        array-like of times (a list, any float array). Raises `ValueError`
        outside `[0, duration]` or when there is no curve."""
    @overload
    def curve(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    @overload
    def dcurve(self, t: float) -> npt.NDArray[np.float64]:
        """`dc/dt` (m/s), as `curve`."""
    @overload
    def dcurve(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    @overload
    def ddcurve(self, t: float) -> npt.NDArray[np.float64]:
        """`d2c/dt2` (m/s^2), as `curve`."""
    @overload
    def ddcurve(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    @overload
    def angular(self, t: float) -> npt.NDArray[np.float64]:
        """The angular momentum about the CoM `L(t)` (kg m^2/s), for a
        variant with angular momentum (else `ValueError`); times as for
        `curve`."""
    @overload
    def angular(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    @overload
    def dangular(self, t: float) -> npt.NDArray[np.float64]:
        """Its rate `dL/dt (t)` (kg m^2/s^2), the reference's `dL_of_t`."""
    @overload
    def dangular(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    def to_ndcurves(self, per_phase: bool = False) -> Any:
        """The curve as an `ndcurves.bezier` on `[0, duration]`, or with
        `per_phase=True` an `ndcurves.piecewise` of one piece per phase
        (needs ndcurves). ndcurves reads points as columns; this transposes
        (`ndcurves.bezier(control_points, ...)` would build a curve of
        `n + 1` dimensions)."""
    def to_json(self) -> str:
        """The answer exactly as `croc solve --json` prints it."""
    @staticmethod
    def from_json(text: str) -> Solution:
        """An answer from `to_json`'s (or `croc solve --json`'s) text;
        `ValueError` for text that is not one."""
    def __eq__(self, other: object) -> bool:
        """Whether every value of both answers is the same. Answers
        pickle (as their JSON), and a copy is the answer itself."""
    def __copy__(self) -> Solution: ...
    def __deepcopy__(self, memo: Any) -> Solution: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...

def solve(scenario: Scenario) -> Solution:
    """Solves one scenario: its cones, its duration search, the kernel."""

@overload
def solve_all(
    scenarios: Iterable[Scenario],
    threads: int | None = None,
    errors: Literal["raise"] = "raise",
) -> list[Solution]:
    """Solves many on `threads` workers (every core by default; 1 to 1024,
    else `ValueError`), without the GIL; answers in order. The workers
    stay between calls, so a small batch costs about its solves. Raises
    `ScenarioError` naming `scenarios[i]` for one that cannot be solved,
    or, with `errors="return"`, puts that error in its place. Ctrl-C stops
    the batch."""
@overload
def solve_all(
    scenarios: Iterable[Scenario],
    threads: int | None = None,
    *,
    errors: Literal["return"],
) -> list[Solution | ScenarioError]: ...

def cone(
    contacts: Sequence[dict[str, Any]],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """A stance's contact wrench cone, from a phase's `contacts` list:
    `(H, h, generators)` with `H w_full <= h` (rows normalised) and the
    generators `[u; p x u]` as the columns of a `(6, k)` array."""
