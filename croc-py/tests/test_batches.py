"""Batches as arrays (`croc.Solutions`), sweeps (`Scenario.sweep`) and
streaming (`croc.solve_iter`, `callback=`), each against the scalar API:
`croc.solve` of the same scenario, built with `replace`."""

import pathlib
import pickle
import threading

try:  # Python 3.11+
    import tomllib
except ModuleNotFoundError:  # 3.9 and 3.10
    import tomli as tomllib

import numpy as np
import pytest

import croc

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "croc-cli" / "scenarios"


def load(name):
    return croc.Scenario.load(SCENARIOS / name)


def nan_if_none(v):
    return np.nan if v is None else v


def assert_rows_are_the_scalar_apis(batch, answers):
    """Every array of `batch` against each answer's own getters."""
    n = len(answers)
    assert batch.feasible.shape == (n,) and batch.feasible.dtype == np.bool_
    assert batch.status_codes.shape == (n,) and batch.status_codes.dtype == np.int8
    assert batch.free_points.shape == (n, 3)
    for i, a in enumerate(answers):
        if isinstance(a, croc.ScenarioError):
            assert batch.status_codes[i] == -1 and not batch.feasible[i]
            assert np.isnan(batch.free_points[i]).all()
            assert np.isnan(batch.costs[i]) and np.isnan(batch.margins[i])
            continue
        assert batch.feasible[i] == a.feasible
        assert croc.Solutions.STATUSES[batch.status_codes[i]] == a.status
        expected = np.full(3, np.nan) if a.free_point is None else a.free_point
        np.testing.assert_array_equal(batch.free_points[i], expected)
        np.testing.assert_array_equal(batch.costs[i], nan_if_none(a.cost))
        np.testing.assert_array_equal(batch.margins[i], nan_if_none(a.margin))


def mixed_batch():
    """Feasible, infeasible and a margin-reporting scenario, several kinds."""
    capture = load("zero_step_capturable.toml")
    return [
        croc.Scenario(),
        capture,
        load("zero_step_too_fast.toml"),
        load("one_step_margin.toml"),
        capture.replace(init={"dc": [3.0, 0.0, 0.0]}),
        load("inclined_platform.toml"),
    ]


def test_the_statuses_are_the_status_literal_in_order():
    import typing

    assert croc.Solutions.STATUSES == typing.get_args(croc.Status)


def test_a_batchs_arrays_are_its_answers_values():
    scenarios = mixed_batch()
    batch = croc.solve_all(scenarios)
    answers = [croc.solve(s) for s in scenarios]
    assert isinstance(batch, croc.Solutions) and len(batch) == len(scenarios)
    # Both verdicts are in it, and a margin.
    assert batch.feasible.any() and not batch.feasible.all()
    assert np.isfinite(batch.margins).any()
    assert_rows_are_the_scalar_apis(batch, answers)
    # Iterating gives the Solutions, equal to the scalar answers.
    assert list(batch) == answers
    assert batch == answers and batch == croc.solve_all(scenarios, threads=1)
    assert batch != answers[::-1] and batch != "not a batch"
    assert [a.to_json() for a in batch] == [a.to_json() for a in answers]


def test_the_arrays_are_shared_and_read_only():
    batch = croc.solve_all([croc.Scenario()] * 3)
    assert batch.free_points is not None
    # The same buffer each time: a view, not a copy per read.
    assert np.shares_memory(batch.free_points, batch.free_points)
    assert batch.costs.ctypes.data == batch.costs.ctypes.data
    with pytest.raises(ValueError, match="read-only"):
        batch.costs[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        batch.free_points[0, 0] = 1.0


def test_a_batch_is_indexed_as_a_sequence_and_as_an_array():
    scenarios = mixed_batch()
    batch = croc.solve_all(scenarios)
    answers = [croc.solve(s) for s in scenarios]
    assert batch[0] == answers[0] and batch[-1] == answers[-1]
    with pytest.raises(IndexError, match="index 6: the batch has 6"):
        batch[6]
    with pytest.raises(IndexError):
        batch[-7]
    # A slice, an index array and a mask give result sets of those items,
    # their arrays the rows of the whole's.
    for key in (slice(1, None, 2), [4, 0], np.array([2, 2]), batch.feasible):
        part = batch[key]
        positions = np.arange(len(batch))[key]
        assert isinstance(part, croc.Solutions)
        assert list(part) == [answers[i] for i in positions]
        np.testing.assert_array_equal(part.free_points, batch.free_points[positions])
        np.testing.assert_array_equal(part.status_codes, batch.status_codes[positions])
    assert batch[batch.feasible].feasible.all()
    with pytest.raises(IndexError):
        batch["feasible"]


def test_a_batch_pickles_and_is_made_from_its_items():
    scenarios = mixed_batch()
    batch = croc.solve_all(scenarios)
    again = pickle.loads(pickle.dumps(batch))
    assert isinstance(again, croc.Solutions) and again == batch
    # Rebuilt from answers read back from JSON (no kernel answer behind
    # them): the same arrays.
    for made in (again, croc.Solutions(list(batch))):
        for name in ("feasible", "status_codes", "free_points", "costs", "margins"):
            np.testing.assert_array_equal(getattr(made, name), getattr(batch, name))
    with pytest.raises(TypeError, match=r"items\[1\]: a int is neither"):
        croc.Solutions([batch[0], 3])
    empty = croc.solve_all([])
    assert len(empty) == 0 and empty.free_points.shape == (0, 3)


def unsolvable():
    """A scenario that reads but cannot be solved: more rows than fit."""
    table = load("zero_step_capturable.toml").to_dict()
    table["problem"].update(durations=[[100.0]], formulation={"discretized": {"time_step": 1e-3}})
    return croc.Scenario.from_dict(table)


def test_errors_returned_in_a_batch_are_rows_of_their_own():
    good = croc.Scenario()
    bad = unsolvable()
    with pytest.raises(croc.ScenarioError):
        croc.solve(bad)
    batch = croc.solve_all([good, bad, good], errors="return")
    assert isinstance(batch[1], croc.ScenarioError)
    assert batch.status_codes.tolist()[1] == -1
    assert_rows_are_the_scalar_apis(batch, list(batch))
    assert "1 error(s)" in repr(batch)


def velocities(n):
    return np.column_stack([np.linspace(0.0, 3.0, n), np.linspace(0.0, 0.4, n), np.zeros(n)])


def test_a_sweep_over_the_initial_velocity_is_the_scalar_solves():
    capture = load("zero_step_capturable.toml")
    dcs = velocities(60)
    cold = capture.sweep(init={"dc": dcs}, warm_start=False)
    assert len(cold) == 60
    batch = cold.solve()
    answers = [croc.solve(capture.replace(init={"dc": row})) for row in dcs]
    # Both verdicts, and exactly the cold scalar answers.
    assert batch.feasible.any() and not batch.feasible.all()
    assert [a.to_json() for a in batch] == [a.to_json() for a in answers]
    assert_rows_are_the_scalar_apis(batch, answers)
    # Warm-started (the default): the same verdicts, free points to rounding.
    warm = capture.sweep(init={"dc": dcs}).solve()
    np.testing.assert_array_equal(warm.feasible, batch.feasible)
    np.testing.assert_array_equal(warm.status_codes, batch.status_codes)
    np.testing.assert_allclose(warm.free_points, batch.free_points, atol=1e-9)
    np.testing.assert_allclose(warm.costs, batch.costs, rtol=1e-9)
    # The same through solve_all, on any number of threads.
    np.testing.assert_array_equal(croc.solve_all(cold, threads=1).free_points, batch.free_points)


def test_a_sweeps_items_are_the_scenarios_replace_makes():
    capture = load("zero_step_capturable.toml")
    dcs = velocities(5)
    sweep = capture.sweep(init={"dc": dcs, "c": dcs * 0.01 + [0.0, 0.0, 0.8]})
    for i in (0, 3, -1):
        expected = capture.replace(
            init={"dc": dcs[i].tolist(), "c": (dcs[i] * 0.01 + [0.0, 0.0, 0.8]).tolist()},
            problem={"warm_start": True},
        )
        assert sweep[i] == expected
        assert croc.solve(sweep[i]) == croc.solve(expected)
    with pytest.raises(IndexError):
        sweep[5]
    assert repr(sweep).startswith("Sweep(5 item(s) of Scenario(") and "init.dc, init.c" in repr(sweep)


def test_a_sweep_over_goals_and_durations():
    step = croc.Scenario()
    n = 24
    goals = np.column_stack([np.linspace(0.05, 0.45, n), np.zeros(n), np.full(n, 0.8)])
    durations = np.column_stack([np.linspace(0.2, 0.5, n)] * 3)
    sweep = step.sweep(goal={"c": goals}, durations=durations, warm_start=False)
    batch = sweep.solve()
    answers = [
        croc.solve(step.replace(goal={"c": g}, problem={"durations": [d]})) for g, d in zip(goals, durations)
    ]
    assert batch.feasible.any() and not batch.feasible.all()
    assert [a.to_json() for a in batch] == [a.to_json() for a in answers]
    # K candidates an item, searched as the scenario searches them.
    candidates = np.stack([durations, durations * 1.5], axis=1)
    searched = step.sweep(durations=candidates, warm_start=False).solve()
    expected = [croc.solve(step.replace(problem={"durations": c})) for c in candidates]
    assert [a.to_json() for a in searched] == [a.to_json() for a in expected]


def test_a_bad_sweep_names_its_field():
    capture = load("zero_step_capturable.toml")
    step = croc.Scenario()
    dcs = velocities(4)
    # A part the constraints do not use, as `replace` says it.
    with pytest.raises(croc.ScenarioError) as e:
        capture.sweep(init={"ddc": dcs})
    assert e.value.field == "init.ddc"
    # A goal for a capture.
    with pytest.raises(croc.ScenarioError) as e:
        capture.sweep(goal={"c": dcs})
    assert e.value.field == "goal"
    for bad in (dcs.T, dcs[:, :2], dcs[0]):
        with pytest.raises(croc.ScenarioError, match=r"an \(N, 3\) array, one row per item") as e:
            capture.sweep(init={"dc": bad})
        assert e.value.field == "init.dc"
    with pytest.raises(croc.ScenarioError) as e:
        capture.sweep(init={"velocity": dcs})
    assert e.value.field == "init.velocity"
    nan = dcs.copy()
    nan[2, 1] = np.nan
    with pytest.raises(croc.ScenarioError, match="not a finite number") as e:
        capture.sweep(init={"dc": nan})
    assert e.value.field == "init.dc[2]"
    with pytest.raises(ValueError, match="every swept array has one row per item"):
        step.sweep(goal={"c": dcs}, durations=np.full((3, 3), 0.3))
    with pytest.raises(croc.ScenarioError, match=r"\(N, 3\) array \(one combination an item\)") as e:
        step.sweep(durations=np.full((4, 2), 0.3))
    assert e.value.field == "problem.durations"
    # Item 2's numbers, out of the kernel's range: named with the item.
    durations = np.full((4, 3), 0.3)
    durations[2, 1] = -1.0
    with pytest.raises(croc.ScenarioError) as e:
        step.sweep(durations=durations)
    assert e.value.field.startswith("sweep[2].problem.durations"), e.value.field
    with pytest.raises(ValueError, match="nothing to sweep"):
        step.sweep()


def test_solve_iter_gives_every_answer_once_as_it_comes():
    capture = load("zero_step_capturable.toml")
    scenarios = [capture.replace(init={"dc": row}) for row in velocities(40)]
    batch = croc.solve_all(scenarios)
    stream = croc.solve_iter(scenarios, threads=2)
    assert len(stream) == 40 and iter(stream) is stream
    seen = {}
    for i, answer in stream:
        assert i not in seen
        seen[i] = answer
    assert sorted(seen) == list(range(40))
    assert [seen[i] for i in range(40)] == list(batch)
    assert list(stream) == []  # spent
    # A sweep streams too; leaving the loop early stops the rest.
    sweep = capture.sweep(init={"dc": velocities(2000)})
    for k, (i, answer) in enumerate(croc.solve_iter(sweep)):
        cold = croc.solve(sweep[i].replace(problem={"warm_start": False}))
        assert answer.status == cold.status
        if cold.feasible:
            np.testing.assert_allclose(answer.free_point, cold.free_point, atol=1e-9)
        if k == 5:
            break
    assert list(croc.solve_iter([])) == []
    # Errors in their place, or raised.
    bad = unsolvable()
    got = dict(croc.solve_iter([croc.Scenario(), bad], errors="return"))
    assert isinstance(got[1], croc.ScenarioError) and got[0].feasible
    with pytest.raises(croc.ScenarioError, match=r"scenarios\[1\]"):
        list(croc.solve_iter([croc.Scenario(), bad]))


def test_a_callback_sees_each_answer_and_can_stop_the_batch():
    capture = load("zero_step_capturable.toml")
    sweep = capture.sweep(init={"dc": velocities(300)})
    calls = []
    batch = croc.solve_all(sweep, callback=lambda i, a: calls.append((i, a)))
    assert sorted(i for i, _ in calls) == list(range(300))
    assert all(batch[i] == a for i, a in calls)
    # On the caller's thread, between waits.
    threads = set()
    sweep.solve(callback=lambda i, a: threads.add(threading.get_ident()))
    assert threads == {threading.get_ident()}

    class Enough(Exception):
        pass

    def stop(i, a):
        if len(calls) > 310:
            raise Enough
        calls.append(i)

    with pytest.raises(Enough):
        croc.solve_all(sweep, callback=stop)
    # One item (solved on this thread) calls back too.
    one = []
    croc.solve_all([croc.Scenario()], callback=lambda i, a: one.append(i))
    assert one == [0]
