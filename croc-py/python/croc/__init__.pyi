"""CROC from Python: is there a dynamically feasible centre-of-mass motion
between two contact states? Scenarios follow the `croc` command's schema
(see the repository's README); every answer carries its certificate."""

from os import PathLike
from typing import Any, Callable, ClassVar, Generic, Iterable, Iterator, Literal, Mapping, Sequence, TypeVar, final, overload

import numpy as np
import numpy.typing as npt

__all__ = ["DurationCover", "STEP_DURATIONS", "Scenario", "ScenarioError", "ScenarioFileNotFoundError", "Solution", "Solutions", "SolveIter", "Status", "Sweep", "cone", "cover_durations", "solve", "solve_all", "solve_iter"]
__version__: str

Status = Literal["feasible", "infeasible", "iteration_limit", "numerical_error", "undecided"]
"""How a solve ended: feasible and infeasible are verdicts (a curve, a
certificate); the other three are not (an iteration budget spent, a
numerical breakdown, an adaptive budget spent with the candidate feasible
at the samples only)."""

class ScenarioError(ValueError):
    """A scenario (or contact list) the command would reject: `field` names the
    field exactly as `croc solve` does, the message says what is wrong."""

    field: str
    """The field at fault, named as `croc solve` names it (`robot.mass`,
    `phase[1].contacts[0].mu`, or `file:line:column` for syntax)."""

class ScenarioFileNotFoundError(FileNotFoundError, ScenarioError):
    """A scenario file that does not exist: a `ScenarioError` (its `field` is
    the path) and a `FileNotFoundError` (`errno`, `strerror`, `filename`)."""

@final
class Scenario:
    """A validated scenario. `Scenario(**tables)` takes one keyword argument
    per top-level table of the schema (`schema`, `robot`, `problem`, `init`,
    `goal`, `phase`, ...; `schema` may be left out), validated as `from_dict`;
    with none, it is the shipped flat-ground walking step. Two are equal when
    both validate to the same problem, however written. A scenario cannot
    change: it pickles as its JSON, and a copy is itself."""

    def __new__(cls, **tables: Any) -> Scenario:
        """From keyword arguments, one per top-level table (`schema`,
        `robot`, `problem`, `init`, `goal`, `phase`, ...); with none, the
        shipped flat-ground walking step."""
    @staticmethod
    def load(path: str | PathLike[str]) -> Scenario:
        """A scenario file: JSON with a `.json` extension, else TOML. A path
        that does not exist raises `ScenarioFileNotFoundError` (a
        `FileNotFoundError` and a `ScenarioError`)."""
    @staticmethod
    def from_toml(text: str, source: str = "<toml>") -> Scenario:
        """A scenario from TOML text; `source` names it in errors
        (`source:line:column` for syntax) and in `repr`."""
    @staticmethod
    def from_json(text: str, source: str = "<json>") -> Scenario:
        """A scenario from JSON text; `source` names it in errors
        (`source:line:column` for syntax) and in `repr`."""
    @staticmethod
    def from_dict(scenario: dict[str, Any]) -> Scenario:
        """The JSON form of the schema as a dict; numpy arrays are accepted
        wherever a list of numbers is. `schema` may be left out: it is then the
        one version this package reads, 1 (`to_dict` has it written)."""
    @property
    def kind(self) -> str:
        """The question: `"transition"`, `"zero_step"` or `"one_step"`."""
    @property
    def variant(self) -> str:
        """The curve variant its constraints select
        (`"c0_dc0_ddc0_ddc1_dc1_c1"`)."""
    @property
    def phases(self) -> int:
        """Number of phases."""
    @property
    def durations(self) -> list[list[float]]:
        """The candidate duration combinations, in search order."""
    @property
    def mass(self) -> float:
        """The robot's mass `robot.mass` (kg)."""
    def solve(self) -> Solution:
        """Solves it: its cones, its duration search, the kernel (as
        `croc.solve(self)`)."""
    def contacts(self, phase: int) -> list[npt.NDArray[np.float64]]:
        """The contacts of phase `phase`, each as its corners (a rectangle's,
        in order around it) or its points: a list of `(k, 3)` arrays, empty for
        a phase in flight or given by its cone's rows. `IndexError` past the
        last phase."""
    def to_dict(self) -> dict[str, Any]:
        """The scenario as it was given, in the JSON form of the schema, as a
        dict (`Scenario.from_dict(s.to_dict())` is the same scenario)."""
    def to_json(self) -> str:
        """The scenario as JSON text in the schema (`Scenario.from_json` reads
        it back)."""
    def sweep(
        self,
        *,
        init: Mapping[str, npt.ArrayLike] | None = None,
        goal: Mapping[str, npt.ArrayLike] | None = None,
        durations: npt.ArrayLike | None = None,
        warm_start: bool = True,
    ) -> Sweep:
        """The scenario solved over arrays, one item a row: `init` and `goal`
        map state parts (`c`, `dc`, `ddc`, `dddc`, `L`) to `(N, 3)` arrays,
        `durations` is `(N, phases)` (one combination an item) or `(N, K,
        phases)` (K candidates an item); what is not swept is the scenario's.
        With `warm_start` (the default) each item starts from the rows active
        at the answer to the one its worker solved before, its neighbour: the
        same verdicts, and free points to rounding, as cold starts. Returns a
        `Sweep` (its `solve()` answers it); errors name the field,
        `sweep[i].init.dc` for item `i`'s numbers."""
    def replace(self, **tables: Any) -> Scenario:
        """The same scenario with some of its tables changed, as a JSON merge
        patch (RFC 7396) changes a document: a dict merges into the table it
        names, key by key, any other value replaces it, and `None` removes it.
        `s.replace(init={"dc": [0.3, 0, 0]})` keeps `init.c`;
        `s.replace(problem={"durations": [[0.5]]})` the rest of `problem`.
        Validated as a new scenario (the parts unchanged are not converted
        again), errors naming the field."""
    def __eq__(self, other: object, /) -> bool:
        """Whether both validate to the same problem. Scenarios pickle
        (as their JSON), and a copy is the scenario itself."""
    def __copy__(self) -> Scenario:
        """A scenario cannot change: a copy is itself."""
    def __deepcopy__(self, memo: Any) -> Scenario: ...
    def __reduce__(self) -> tuple[Any, tuple[str, str]]:
        """Pickled as its JSON text and its source."""

@final
class Solution:
    """The answer to a scenario: the values of `croc solve --json`. Two are
    equal when every value of both is the same. An answer cannot change: it
    pickles as its JSON, and a copy is itself."""

    @property
    def status(self) -> Status:
        """How the solve ended: `"feasible"`, `"infeasible"`,
        `"iteration_limit"`, `"numerical_error"` or `"undecided"` (see
        `Status`)."""
    @property
    def feasible(self) -> bool:
        """Whether a feasible curve was found."""
    @property
    def durations(self) -> npt.NDArray[np.float64]:
        """The durations of the answer (s), one per phase."""
    @property
    def winner(self) -> int | None:
        """Index of the winning duration combination, or None."""
    @property
    def free_point(self) -> npt.NDArray[np.float64] | None:
        """The free control point `y` (m), or None unless feasible."""
    @property
    def cost(self) -> float | None:
        """The cost at the answer (its unit is the cost's: m^2/s^3 for the
        acceleration integral, m^2 for distances), or None."""
    @property
    def margin(self) -> float | None:
        """How far (m) the free point can move before a contact constraint
        breaks (exactly 0 on the boundary), or None."""
    @property
    def warnings(self) -> list[str]:
        """What a feasible answer should not say silently (a CoM more than a
        metre below the lowest contact), as sentences; empty otherwise."""
    @property
    def certificate(self) -> dict[str, Any] | None:
        """For an infeasible answer, the Farkas certificate as a dict (`terms`:
        rows with weight, phase, kind, point and index; `residual`; `gap`;
        `reach`, the distance in metres from the cost's unconstrained optimum
        within which no free point satisfies the rows, None where none does
        anywhere), else None."""
    @property
    def refinement(self) -> dict[str, Any] | None:
        """For the adaptive formulation, how it went (a dict: `rounds`,
        `pieces`, `sufficient_rows`, `necessary_rows`, and when undecided
        `candidate`, the free point feasible at the samples, with
        `candidate_curve` and `candidate_angular_momentum`), else None."""
    @property
    def angular_momentum(self) -> npt.NDArray[np.float64] | None:
        """With angular momentum (constraints `init_am`, `end_am`): the control
        points of `L(t)` about the CoM, a `(3, 3)` array in kg m^2/s (`L(0)`,
        the solved middle point, `L(T)`); `None` otherwise or unless
        feasible."""
    @property
    def control_points(self) -> npt.NDArray[np.float64]:
        """The whole curve's control points, an `(n + 1, 3)` array (empty
        unless feasible)."""
    @property
    def duration(self) -> float:
        """The curve's span `T` (s): it runs on `[0, T]`."""
    @property
    def phases(self) -> list[dict[str, Any]]:
        """Each phase's piece: dicts with `t_min`, `t_max` and `control_points`
        (an `(n + 1, 3)` array on the phase's own span)."""
    @property
    def rows(self) -> int | None:
        """Rows the kernel assembled."""
    @property
    def deferred_rows(self) -> int | None:
        """With `rows_on_demand`: the contact rows checked at the answer and
        never formed (each satisfied there to the tolerance); otherwise 0."""
    @property
    def iterations(self) -> int | None:
        """Iterations of the QP (and of the margin's LP, with that cost)."""
    @property
    def max_violation(self) -> float | None:
        """The largest violation of a row at the answer (m, in the rows'
        normalised units; within the tolerance when feasible)."""
    @overload
    def curve(self, t: float) -> npt.NDArray[np.float64]:
        """The CoM `c(t)` (m): a 3-vector for one time, an `(n, 3)` array for a
        1-D array-like of times (a list, any float array). Raises `ValueError`
        outside `[0, duration]` or when there is no curve."""
    @overload
    def curve(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    @overload
    def dcurve(self, t: float) -> npt.NDArray[np.float64]:
        """Its velocity `dc/dt (t)` (m/s), times as for `curve`."""
    @overload
    def dcurve(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    @overload
    def ddcurve(self, t: float) -> npt.NDArray[np.float64]:
        """Its acceleration `d2c/dt2 (t)` (m/s^2), times as for `curve`."""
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
        """Its rate `dL/dt (t)` (kg m^2/s^2): the torque about the CoM the
        contacts add (the reference's `dL_of_t`); times as for `curve`."""
    @overload
    def dangular(self, t: Sequence[float] | npt.NDArray[np.floating[Any]]) -> npt.NDArray[np.float64]: ...
    def to_ndcurves(self, per_phase: bool = False) -> Any:
        """The curve as ndcurves objects (needs `pip install ndcurves`): an
        `ndcurves.bezier` on `[0, duration]`, or with `per_phase=True` an
        `ndcurves.piecewise` of one Bezier piece per phase. ndcurves takes
        points as the *columns* of a `(3, n + 1)` array: passing
        `control_points` (rows are points) would build an `(n + 1)`-dimensional
        curve; this does the transposition."""
    def to_json(self) -> str:
        """The answer exactly as `croc solve --json` prints it."""
    @staticmethod
    def from_json(text: str) -> Solution:
        """An answer from the text `to_json` (or `croc solve --json`) gives;
        `ValueError` for text that is not one."""
    def __eq__(self, other: object, /) -> bool:
        """Whether every value of both answers is the same. Answers
        pickle (as their JSON), and a copy is the answer itself."""
    def __copy__(self) -> Solution:
        """An answer cannot change: a copy is itself."""
    def __deepcopy__(self, memo: Any) -> Solution: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]:
        """Pickled as its JSON text."""

def solve(scenario: Scenario) -> Solution:
    """Solves one scenario: its cones, its duration search, the kernel."""

_Item = TypeVar("_Item", Solution, Solution | ScenarioError, covariant=True)
_Callback = Callable[[int, Any], object]

@final
class Solutions(Generic[_Item]):
    """The answers to a batch, in order, with their values as read-only numpy
    arrays. A sequence of its items (`len`, indexing, iteration, `list()`): a
    `Solution` each, or with `errors="return"` a `ScenarioError` where an item
    could not be solved. `feasible` (N,) bool, `status_codes` (N,) int8
    (indices into `Solutions.STATUSES`, -1 for an error), `free_points` (N, 3),
    `costs` (N,) and `margins` (N,), NaN where the answer has none; the arrays
    are made once and shared (reading one copies nothing). Indexing by an int
    gives an item; by a slice, an index array or a boolean mask
    (`batch[batch.feasible]`) a `Solutions` of those items. Equal to another
    `Solutions`, or a list, of equal items in order; pickles as its items.
    `Solutions(items)` makes one from Solutions and ScenarioErrors."""

    STATUSES: ClassVar[tuple[str, str, str, str, str]]
    def __new__(cls, items: Iterable[Solution | ScenarioError]) -> Solutions[Any]: ...
    @property
    def feasible(self) -> npt.NDArray[np.bool_]:
        """Whether each answer is feasible, (N,) bool."""
    @property
    def status_codes(self) -> npt.NDArray[np.int8]:
        """Each answer's status as its index in `Solutions.STATUSES`, (N,)
        int8; -1 for an item that is an error."""
    @property
    def free_points(self) -> npt.NDArray[np.float64]:
        """Each answer's free control point `y` (m), (N, 3); NaN unless
        feasible."""
    @property
    def costs(self) -> npt.NDArray[np.float64]:
        """Each answer's cost (in the cost's unit), (N,); NaN unless
        feasible."""
    @property
    def margins(self) -> npt.NDArray[np.float64]:
        """Each answer's margin (m), (N,); NaN where it has none."""
    def __len__(self) -> int: ...
    @overload
    def __getitem__(self, key: int, /) -> _Item: ...
    @overload
    def __getitem__(
        self, key: slice | Sequence[int] | npt.NDArray[np.integer[Any]] | npt.NDArray[np.bool_], /
    ) -> Solutions[_Item]: ...
    def __iter__(self) -> Iterator[_Item]: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __reduce__(self) -> tuple[Any, tuple[list[Any]]]:
        """Pickled as its items."""

@final
class SolveIter(Generic[_Item]):
    """A batch's answers as they come: each `next()` gives `(i, answer)` for
    the next item solved, in the order the workers finish them (not the items'
    order); `len()` is the batch's size, so that `tqdm(croc.solve_iter(batch))`
    knows its total. The workers solve ahead while the caller handles an
    answer. Dropping it (leaving the loop) stops the batch; Ctrl-C raises from
    `next()`."""

    def __iter__(self) -> SolveIter[_Item]: ...
    def __next__(self) -> tuple[int, _Item]: ...
    def __len__(self) -> int: ...

@final
class Sweep:
    """One scenario solved over arrays of starts, goals or durations (from
    `Scenario.sweep`): item `i` is the scenario with row `i` of each array in
    place (`init.dc = init["dc"][i]`, ...). Its items are built from the
    scenario already read, each one's numbers checked as a scenario's are
    (errors name `sweep[i]` and the field); only the first is validated as a
    whole document, which it shares with the rest. `solve()` answers it (a
    `Solutions`), `croc.solve_all` and `croc.solve_iter` take it as a batch;
    workers take runs of neighbouring items, so that with warm starts each item
    starts from the rows active at its neighbour's answer. `sweep[i]` is item
    `i` as a `Scenario`, `len(sweep)` their number."""

    def __len__(self) -> int: ...
    def __getitem__(self, i: int, /) -> Scenario: ...
    @overload
    def solve(
        self,
        threads: int | None = None,
        errors: Literal["raise"] = "raise",
        callback: _Callback | None = None,
    ) -> Solutions[Solution]:
        """Solves every item on `threads` workers (as `croc.solve_all`)."""
    @overload
    def solve(
        self,
        threads: int | None = None,
        *,
        errors: Literal["return"],
        callback: _Callback | None = None,
    ) -> Solutions[Solution | ScenarioError]: ...

@overload
def solve_all(
    scenarios: Iterable[Scenario] | Sweep,
    threads: int | None = None,
    errors: Literal["raise"] = "raise",
    callback: _Callback | None = None,
) -> Solutions[Solution]:
    """Solves many scenarios on `threads` workers (every core by default; 1 to
    1024, else `ValueError`), without the GIL; the answers in order, as a
    `Solutions` (a sequence of them, with their statuses, free points, costs
    and margins as numpy arrays). `scenarios` is any iterable of scenarios, or
    a `Sweep`. The workers and their runners are kept between calls, so a small
    batch costs about its solves. A scenario that cannot be solved (a bad cone)
    raises `ScenarioError` naming it (`scenarios[i]...`), or with
    `errors="return"` takes that error's place. `callback(i, answer)`, when
    given, is called for each answer as it arrives (in the order the workers
    finish: a progress bar's update); if it raises, the batch stops. Ctrl-C
    (any signal whose handler raises) stops the batch within a tenth of a
    second."""
@overload
def solve_all(
    scenarios: Iterable[Scenario] | Sweep,
    threads: int | None = None,
    *,
    errors: Literal["return"],
    callback: _Callback | None = None,
) -> Solutions[Solution | ScenarioError]: ...
@overload
def solve_iter(
    scenarios: Iterable[Scenario] | Sweep,
    threads: int | None = None,
    errors: Literal["raise"] = "raise",
) -> SolveIter[Solution]:
    """The answers to many scenarios as they come: an iterator of `(i,
    answer)`, `i` the item's index, in the order the workers finish (not the
    items'), with `len()` the batch's size, so that
    `tqdm(croc.solve_iter(batch))` shows its progress. Takes what `solve_all`
    takes; the workers solve ahead while the loop runs, and leaving the loop
    (dropping the iterator) stops them. With `errors="return"` an item that
    cannot be solved gives its `ScenarioError` as its answer."""
@overload
def solve_iter(
    scenarios: Iterable[Scenario] | Sweep,
    threads: int | None = None,
    *,
    errors: Literal["return"],
) -> SolveIter[Solution | ScenarioError]: ...

def cone(
    contacts: Sequence[dict[str, Any]],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The contact wrench cone of a stance, given as the `contacts` list of a
    scenario phase (dicts such as `{"rectangle": {...}, "mu": 0.5}`): `(H, h,
    generators)` with `H w_full <= h` (rows normalised, `h = 0`) and the
    friction-pyramid generators `[u; p x u]` as columns of a 6 x k array."""

STEP_DURATIONS: tuple[tuple[float, float, float], ...]
"""The duration combinations (seconds, one per phase) that covered every
random walking and platform step of tests/results/DURATIONS.md, most
covering first: a scenario's `durations = "steps"` (three phases)."""

@final
class DurationCover:
    """The greedy cover of a family of scenarios by duration combinations:
    `durations[k]` is the `k`th combination taken (one duration per phase,
    seconds), `newly[k]` the scenarios it covers that the ones before do not,
    `covered[k]` the scenarios the first `k + 1` cover; `coverable` the
    scenarios some combination of the grid makes feasible. Pass `durations`
    as a scenario's candidates (`search = "first"`)."""
    @property
    def durations(self) -> list[tuple[float, ...]]:
        """The combinations taken, most covering first."""
    @property
    def newly(self) -> list[int]:
        """Scenarios each combination covers that the ones before do not."""
    @property
    def covered(self) -> list[int]:
        """Scenarios the combinations up to each one cover."""
    @property
    def coverable(self) -> int:
        """Scenarios feasible for some combination of the grid."""
    @property
    def feasible_counts(self) -> npt.NDArray[np.int64]:
        """Feasible combinations of each scenario, in the order given."""
    @property
    def feasible_for_none(self) -> list[int]:
        """Indices of the scenarios no combination of the grid makes feasible."""
    @property
    def grid(self) -> tuple[float, float, float]:
        """The grid, `(min, max, step)` in seconds."""
    @property
    def combinations(self) -> int:
        """Combinations solved for each scenario."""
    def __len__(self) -> int:
        """The combinations taken."""

def cover_durations(
    scenarios: Iterable[Scenario] | Sweep,
    grid: tuple[float, float, float] | None = None,
    most: int = 20,
    threads: int | None = None,
    progress: Callable[[int, int], object] | None = None,
) -> DurationCover:
    """The durations worth trying for a family of scenarios (all of one phase
    count): each solved for every combination of the grid `(min, max, step)`
    (seconds, both ends included; `None`: the paper's 0.2 to 2 s by 50 ms),
    then the greedy set cover of every scenario some combination
    makes feasible, at most `most` combinations: a `DurationCover`. The solves
    run on `threads` workers without the GIL; `progress(done, total)` is
    called as scenarios finish (if it raises, the cover stops); Ctrl-C stops it
    within a tenth of a second past the scenarios under way. As `croc
    durations --cover DIR` (docs/COMMAND.md)."""
