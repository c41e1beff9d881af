"""The Python package against the `croc` command and against independent
computations (finite differences, the cone's own generators)."""

import json
import os
import pathlib
import subprocess
import sys

try:  # Python 3.11+
    import tomllib
except ModuleNotFoundError:  # 3.9 and 3.10: the same parser, as a package
    import tomli as tomllib

import numpy as np
import pytest

import croc

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "croc-cli" / "scenarios").glob("*.toml"))


def cli(croc_bin, *args):
    return subprocess.run([croc_bin, *args], capture_output=True, text=True, cwd=ROOT)


def test_the_shipped_scenarios_are_here():
    assert len(SCENARIOS) >= 11


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_shipped_scenario_answers_as_the_command_does(croc_bin, path):
    expected = json.loads(cli(croc_bin, "solve", "--json", str(path)).stdout)
    answer = croc.solve(croc.Scenario.load(path))
    # Read first what an answer holds without its JSON (which is built
    # when first asked for): the status and the curve.
    assert answer.status == expected["status"]
    assert answer.feasible == (expected["status"] == "feasible")
    np.testing.assert_array_equal(
        answer.control_points.reshape(-1, 3),
        np.array(expected["curve"]["control_points"] if answer.feasible else []).reshape(-1, 3),
    )
    # The same object, byte for byte (the command's JSON has no timing).
    assert json.loads(answer.to_json()) == expected
    assert list(answer.durations) == expected["durations"]
    assert answer.warnings == expected["warnings"]
    if answer.feasible:
        np.testing.assert_array_equal(answer.free_point, expected["free_point"])
        np.testing.assert_array_equal(
            answer.control_points, expected["curve"]["control_points"]
        )
        assert answer.cost == expected["cost"]
        assert answer.margin == expected["margin"]
        assert len(answer.phases) == len(expected["phases"])
        assert answer.certificate is None
    else:
        assert answer.free_point is None
        assert answer.control_points.shape == (0, 3)
        assert answer.certificate == expected["certificate"]
        with pytest.raises(ValueError, match="no curve"):
            answer.curve(0.0)


def test_a_scenario_is_the_same_from_a_file_toml_json_a_dict_and_keywords():
    path = ROOT / "croc-cli" / "scenarios" / "walking_step.toml"
    table = tomllib.loads(path.read_text())
    reference = croc.solve(croc.Scenario.load(path)).to_json()
    for scenario in [
        croc.Scenario.from_toml(path.read_text()),
        croc.Scenario.from_json(json.dumps(table)),
        croc.Scenario.from_dict(table),
        croc.Scenario(**table),
        croc.Scenario(),  # the shipped walking step
    ]:
        assert croc.solve(scenario).to_json() == reference
        assert scenario.kind == "transition"
        assert scenario.phases == 3
        assert scenario.variant == "c0_dc0_ddc0_ddc1_dc1_c1"


def test_numpy_values_round_trip():
    path = ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml"
    table = tomllib.loads(path.read_text())
    with_arrays = json.loads(json.dumps(table))
    with_arrays["init"]["c"] = np.array(table["init"]["c"])
    with_arrays["init"]["dc"] = np.asarray(table["init"]["dc"], dtype=np.float64)
    with_arrays["robot"]["mass"] = np.float64(table["robot"]["mass"])
    a = croc.solve(croc.Scenario.from_dict(with_arrays))
    b = croc.solve(croc.Scenario.load(path))
    assert a.to_json() == b.to_json()
    assert a.free_point.dtype == np.float64 and a.free_point.shape == (3,)
    assert a.control_points.dtype == np.float64
    assert a.control_points.shape == (len(a.control_points), 3)
    # The answer's own arrays round-trip into a new scenario's values.
    again = json.loads(json.dumps(table))
    again["init"]["c"] = a.curve(0.0)
    assert croc.solve(croc.Scenario.from_dict(again)).to_json() == b.to_json()


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda t: t["robot"].update(mass=-1.0), "robot.mass"),
        (lambda t: t["problem"].update(durations=[[0.3, -0.3, 0.3]]), "problem.durations[0][1]"),
        (lambda t: t["phase"][1]["contacts"][0].update(mu=0.0), "phase[1].contacts[0].mu"),
        (lambda t: t["problem"].update(cost="fastest"), "problem.cost"),
    ],
)
def test_a_bad_field_raises_scenario_error_naming_it_as_the_command_does(
    croc_bin, tmp_path, edit, field
):
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "walking_step.toml").read_text())
    edit(table)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(table))
    run = cli(croc_bin, "solve", str(bad))
    assert run.returncode == 2 and run.stdout == ""
    with pytest.raises(croc.ScenarioError) as from_file:
        croc.Scenario.load(bad)
    assert isinstance(from_file.value, ValueError)
    assert from_file.value.field == field
    assert run.stderr.strip() == f"croc: {from_file.value}"
    with pytest.raises(croc.ScenarioError) as from_dict:
        croc.Scenario.from_dict(table)
    assert from_dict.value.field == field
    assert str(from_dict.value) == str(from_file.value)


def test_nan_inf_and_missing_tables_are_named_by_their_field():
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "walking_step.toml").read_text())
    nan = json.loads(json.dumps(table))
    nan["phase"][1]["contacts"][0]["mu"] = float("nan")
    with pytest.raises(croc.ScenarioError) as e:
        croc.Scenario.from_dict(nan)
    assert e.value.field == "phase[1].contacts[0].mu"
    assert "not a finite number" in str(e.value)
    inf = json.loads(json.dumps(table))
    inf["init"]["c"] = np.array([0.0, np.inf, 0.8])
    with pytest.raises(croc.ScenarioError) as e:
        croc.Scenario.from_dict(inf)
    assert e.value.field == "init.c[1]"
    # (`schema` is not among them: a dict may leave it out, test_api.py.)
    for missing, field in [("robot", "robot"), ("problem", "problem")]:
        table_without = {k: v for k, v in table.items() if k != missing}
        with pytest.raises(croc.ScenarioError) as e:
            croc.Scenario.from_dict(table_without)
        assert e.value.field == field, str(e.value)
    with pytest.raises(croc.ScenarioError) as e:
        croc.cone([{"points": [[0.0, 0.0, float("nan")]], "normal": [0, 0, 1], "mu": 0.5}])
    assert e.value.field == "contacts[0].points[0][2]"


def test_a_batch_takes_any_iterable_of_scenarios():
    scenarios = [capture(v) for v in (0.1, 0.2, 0.3)]
    answers = croc.solve_all(s for s in scenarios)
    assert [a.to_json() for a in answers] == [croc.solve(s).to_json() for s in scenarios]
    with pytest.raises(TypeError, match=r"scenarios\[1\]: a int is not a croc.Scenario"):
        croc.solve_all([scenarios[0], 3])


def test_values_json_cannot_hold_are_a_type_error():
    with pytest.raises(TypeError, match="not a scenario value"):
        croc.Scenario.from_dict({"schema": 1, "robot": {"mass": object()}})


def test_the_curve_and_its_derivatives_agree_with_finite_differences():
    answer = croc.solve(croc.Scenario())
    assert answer.feasible
    T = answer.duration
    t = np.linspace(0.01, T - 0.01, 101)
    h = 1e-5
    c, dc, ddc = answer.curve(t), answer.dcurve(t), answer.ddcurve(t)
    assert c.shape == dc.shape == ddc.shape == (101, 3)
    np.testing.assert_allclose(dc, (answer.curve(t + h) - answer.curve(t - h)) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(ddc, (answer.dcurve(t + h) - answer.dcurve(t - h)) / (2 * h), atol=1e-5)
    # The boundary conditions of the walking step: start and end at rest.
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "walking_step.toml").read_text())
    np.testing.assert_allclose(answer.curve(0.0), table["init"]["c"], atol=1e-12)
    np.testing.assert_allclose(answer.curve(T), table["goal"]["c"], atol=1e-12)
    np.testing.assert_allclose(answer.dcurve(0.0), [0, 0, 0], atol=1e-12)
    # Each phase's piece is the curve on its span.
    for piece in answer.phases:
        points = piece["control_points"]
        np.testing.assert_allclose(points[0], answer.curve(piece["t_min"]), atol=1e-12)
        np.testing.assert_allclose(points[-1], answer.curve(piece["t_max"]), atol=1e-12)
    with pytest.raises(ValueError, match="outside"):
        answer.curve(T + 0.1)
    with pytest.raises(ValueError, match="outside"):
        answer.ddcurve(np.array([0.0, -0.5]))


def test_the_cone_contains_its_generators_and_has_the_fixture_facets():
    def foot(center):
        return {
            "rectangle": {"center": center, "normal": [0.0, 0.0, 1.0], "length": 0.2172, "width": 0.138},
            "mu": 0.5,
        }

    H, h, G = croc.cone([foot([0.3, 0.1, 0.0]), foot([0.0, -0.1, 0.0])])
    assert H.shape == (38, 6) and h.shape == (38,) and G.shape == (6, 32)
    np.testing.assert_allclose(np.linalg.norm(H, axis=1), 1.0, atol=1e-12)
    assert (H @ G <= 1e-9).all()
    # Each generator is tight on some facet (the cone is no larger than needed).
    assert (np.abs(H @ G).min(axis=0) <= 1e-9).all()
    H1, _, G1 = croc.cone([foot([0.0, 0.0, 0.0])])
    assert H1.shape == (16, 6) and G1.shape == (6, 16)
    # A zero normal, in a contact that is otherwise well formed (this test
    # once passed on a schema error instead).
    with pytest.raises(croc.ScenarioError) as bad:
        croc.cone([{"point": [0, 0, 0], "normal": [0, 0, 0], "mu": 0.5}])
    assert bad.value.field == "contacts[0].normal"
    assert str(bad.value) == "contacts[0].normal: zero vector"


def capture(speed):
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml").read_text())
    table["init"]["dc"] = [float(speed), 0.0, 0.0]
    return croc.Scenario.from_dict(table)


def test_a_batch_of_a_thousand_answers_as_one_by_one_on_any_number_of_threads():
    speeds = np.linspace(0.0, 3.0, 1000)
    scenarios = [capture(v) for v in speeds]
    answers = croc.solve_all(scenarios)
    assert len(answers) == 1000
    statuses = [a.status for a in answers]
    # Slow captures succeed, fast ones do not: both kinds are in the batch.
    assert statuses[0] == "feasible" and statuses[-1] == "infeasible"
    one_thread = croc.solve_all(scenarios, threads=1)
    assert [a.to_json() for a in one_thread] == [a.to_json() for a in answers]
    for i in range(0, 1000, 97):
        assert croc.solve(scenarios[i]).to_json() == answers[i].to_json()
    # A thread count that is none says so (0 once meant 1, -1 overflowed).
    for bad in (0, -1, 10**6):
        with pytest.raises(ValueError, match="threads: from 1 to 1024"):
            croc.solve_all(scenarios[:2], threads=bad)


def test_every_public_name_has_a_docstring_at_run_time():
    missing = []
    for name in croc.__all__:
        obj = getattr(croc, name)
        if name != "Status" and not (obj.__doc__ or "").strip():
            missing.append(name)
        if isinstance(obj, type) and not issubclass(obj, Exception):
            for attr in dir(obj):
                if not attr.startswith("_") and not (getattr(obj, attr).__doc__ or "").strip():
                    missing.append(f"{name}.{attr}")
    assert missing == []


def test_help_says_what_the_module_is():
    assert croc.__doc__.startswith("CROC: is there a dynamically feasible")


def walking_steps_moved(setting, value, count=40):
    # The walking step, its goal moved 1 cm at a time, with one problem
    # setting given: the batch a planner's sweep solves.
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "walking_step.toml").read_text())
    def moved(k):
        t = json.loads(json.dumps(table))
        t["goal"]["c"][0] = 0.05 + 0.01 * k
        t["problem"][setting] = value
        return croc.Scenario.from_dict(t)
    return croc.solve_all([moved(k) for k in range(count)])


def test_a_warm_started_sweep_answers_as_a_cold_one():
    # Each problem of a worker starts from the rows active at the one before.
    cold = walking_steps_moved("warm_start", False)
    warm = walking_steps_moved("warm_start", True)
    assert [a.status for a in warm] == [a.status for a in cold]
    assert any(a.feasible for a in cold) and not all(a.feasible for a in cold)
    for a, b in zip(cold, warm):
        if a.feasible:
            np.testing.assert_allclose(b.free_point, a.free_point, atol=1e-9)


def test_rows_on_demand_answer_as_every_row_does():
    # The contact rows formed on demand: the same verdicts and free points,
    # fewer rows held, no margin.
    full = walking_steps_moved("rows_on_demand", False)
    lazy = walking_steps_moved("rows_on_demand", True)
    assert [a.status for a in lazy] == [a.status for a in full]
    for a, b in zip(full, lazy):
        assert a.deferred_rows == 0
        assert b.deferred_rows > 0 and b.rows < a.rows
        if a.feasible:
            np.testing.assert_allclose(b.free_point, a.free_point, atol=1e-9)
            assert a.margin is not None and b.margin is None


def test_a_batch_names_the_scenario_that_cannot_be_solved():
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml").read_text())
    good = croc.Scenario.from_dict(table)
    # Every number valid, but a millisecond step over 100 s needs more rows
    # than the workspace holds: found when it runs.
    table["problem"].update(durations=[[100.0]], formulation={"discretized": {"time_step": 1e-3}})
    bad = croc.Scenario.from_dict(table)
    with pytest.raises(croc.ScenarioError) as e:
        croc.solve_all([good, good, bad])
    assert e.value.field == "scenarios[2].problem.durations[0]"


def test_contacts_the_cone_cannot_take_are_found_on_reading():
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml").read_text())
    # Coinciding corners: each number valid, but no cone; the kernel's
    # contact rules are asked when the scenario is read.
    table["phase"][0]["contacts"][0]["rectangle"].update(length=1e-12, width=1e-12)
    with pytest.raises(croc.ScenarioError) as e:
        croc.Scenario.from_dict(table)
    assert e.value.field == "phase[0].contacts[0]"
    assert "two contact points at the same place" in str(e.value)


def test_a_batch_can_return_each_error_in_its_place():
    table = tomllib.loads((ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml").read_text())
    good = croc.Scenario.from_dict(table)
    table["problem"].update(durations=[[100.0]], formulation={"discretized": {"time_step": 1e-3}})
    bad = croc.Scenario.from_dict(table)
    answers = croc.solve_all([good, bad, good, bad], errors="return")
    assert [type(a).__name__ for a in answers] == ["Solution", "ScenarioError"] * 2
    assert answers[0].to_json() == croc.solve(good).to_json()
    assert answers[1].field == "scenarios[1].problem.durations[0]"
    assert answers[3].field == "scenarios[3].problem.durations[0]"
    # One item is solved on the calling thread: the same answers, the same errors.
    (alone,) = croc.solve_all([bad], errors="return")
    assert type(alone).__name__ == "ScenarioError" and alone.field == "scenarios[0].problem.durations[0]"
    with pytest.raises(croc.ScenarioError) as e:
        croc.solve_all([bad])
    assert e.value.field == alone.field
    assert croc.solve_all([good])[0] == croc.solve(good)
    with pytest.raises(ValueError, match='errors: "raise" or "return"'):
        croc.solve_all([good], errors="ignore")


def test_solves_from_several_threads_answer_as_one_thread_does():
    from concurrent.futures import ThreadPoolExecutor

    scenarios = [capture(v) for v in np.linspace(0.0, 2.0, 200)]
    alone = [croc.solve(s).to_json() for s in scenarios]
    with ThreadPoolExecutor(max_workers=4) as pool:
        together = list(pool.map(lambda s: croc.solve(s).to_json(), scenarios))
    assert together == alone
    # Batches from several threads at once share the workers.
    with ThreadPoolExecutor(max_workers=3) as pool:
        batches = list(pool.map(lambda k: croc.solve_all(scenarios[k::3]), range(3)))
    for k, batch in enumerate(batches):
        assert [a.to_json() for a in batch] == alone[k::3]


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork here")
def test_a_forked_child_solves_batches_on_workers_of_its_own(tmp_path):
    # The parent's workers are threads the child does not have: the child
    # starts its own, and answers as the parent does.
    scenarios = [capture(v) for v in (0.1, 0.5, 3.0)]
    expected = [a.to_json() for a in croc.solve_all(scenarios)]
    out = tmp_path / "child.json"
    script = (
        "import json, os, sys, croc\n"
        "sys.path.insert(0, %r)\n"
        "import test_croc\n"
        "scenarios = [test_croc.capture(v) for v in (0.1, 0.5, 3.0)]\n"
        "croc.solve_all(scenarios)\n"
        "pid = os.fork()\n"
        "if pid == 0:\n"
        "    answers = [a.to_json() for a in croc.solve_all(scenarios)]\n"
        "    open(%r, 'w').write(json.dumps(answers))\n"
        "    os._exit(0)\n"
        "_, status = os.waitpid(pid, 0)\n"
        "sys.exit(os.waitstatus_to_exitcode(status))\n"
    ) % (str(pathlib.Path(__file__).parent), str(out))
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert json.loads(out.read_text()) == expected


def test_scenarios_and_answers_pickle_copy_and_compare(croc_bin):
    import copy
    import pickle

    path = ROOT / "croc-cli" / "scenarios" / "walking_step.toml"
    s = croc.Scenario.load(path)
    table = tomllib.loads(path.read_text())
    # As given: the TOML's own tables, as a dict and as JSON.
    assert s.to_dict() == table
    assert json.loads(s.to_json()) == table
    assert croc.Scenario.from_dict(s.to_dict()) == s
    assert croc.Scenario.from_json(s.to_json()) == s
    assert capture(0.1) != capture(0.2) and capture(0.1) == capture(0.1)
    a = croc.solve(s)
    for obj in (s, a):
        again = pickle.loads(pickle.dumps(obj))
        assert again == obj and type(again) is type(obj)
        assert copy.copy(obj) is obj and copy.deepcopy(obj) is obj
    assert repr(pickle.loads(pickle.dumps(s))) == repr(s)
    b = pickle.loads(pickle.dumps(a))
    t = np.linspace(0.0, a.duration, 7)
    assert np.array_equal(b.curve(t), a.curve(t)) and b.to_json() == a.to_json()
    # An answer read back from the command's own JSON.
    out = cli(croc_bin, "solve", str(path), "--json")
    assert croc.Solution.from_json(out.stdout) == a
    infeasible = croc.solve(capture(3.0))
    assert croc.Solution.from_json(infeasible.to_json()) == infeasible
    assert croc.Solution.from_json(infeasible.to_json()).duration == infeasible.duration
    for bad in ("[]", "{}", "not json"):
        with pytest.raises(ValueError, match="not the JSON of an answer"):
            croc.Solution.from_json(bad)


def test_a_variant_of_a_scenario_changes_only_what_it_names():
    path = ROOT / "croc-cli" / "scenarios" / "walking_step.toml"
    s = croc.Scenario.load(path)
    table = tomllib.loads(path.read_text())
    faster = s.replace(init={"dc": np.array([0.3, 0.0, 0.0])}, problem={"durations": [[0.5, 0.5, 0.5]]})
    table["init"]["dc"] = [0.3, 0.0, 0.0]
    table["problem"]["durations"] = [[0.5, 0.5, 0.5]]
    assert faster == croc.Scenario.from_dict(table) and faster.to_dict() == table
    assert croc.solve(faster) == croc.solve(croc.Scenario.from_dict(table))
    assert s.replace() == s and s.to_dict() == tomllib.loads(path.read_text())
    # None removes a key (margin back to its default, 0).
    assert s.replace(problem={"margin": None}).to_dict()["problem"].get("margin") is None
    # Errors name the field, as from_dict's do.
    with pytest.raises(croc.ScenarioError) as e:
        s.replace(robot={"mass": -1.0})
    assert e.value.field == "robot.mass"
    with pytest.raises(croc.ScenarioError) as e:
        s.replace(init={"c": [0.0, float("nan"), 0.8]})
    assert e.value.field == "init.c[1]"


def test_the_curve_goes_to_ndcurves_as_three_dimensional_beziers():
    ndcurves = pytest.importorskip("ndcurves")
    a = croc.solve(croc.Scenario())
    whole, pieces = a.to_ndcurves(), a.to_ndcurves(per_phase=True)
    # Points are ndcurves' columns: a 3-D curve, not a (degree + 1)-D one.
    assert whole.dim() == 3 and whole.degree == len(a.control_points) - 1
    assert isinstance(pieces, ndcurves.piecewise) and pieces.num_curves() == len(a.phases)
    assert (whole.min(), whole.max()) == (0.0, a.duration)
    for t in np.linspace(0.0, a.duration, 23):
        assert np.allclose(whole(t), a.curve(t), atol=1e-12)
        assert np.allclose(pieces(t), a.curve(t), atol=1e-12)
        assert np.allclose(whole.derivate(t, 1), a.dcurve(t), atol=1e-9)
        assert np.allclose(whole.derivate(t, 2), a.ddcurve(t), atol=1e-8)
    with pytest.raises(ValueError, match="no curve: the answer is infeasible"):
        croc.solve(capture(3.0)).to_ndcurves()


def test_the_angular_momentum_and_its_rate_are_curves_of_time():
    a = croc.solve(croc.Scenario.load(ROOT / "croc-cli" / "scenarios" / "zero_step_angular_momentum.toml"))
    l0, z, l1 = a.angular_momentum
    assert np.array_equal(a.angular(0.0), l0) and np.allclose(a.angular(a.duration), l1)
    t = np.linspace(0.0, a.duration, 101)
    L, dL = a.angular(t), a.dangular(t)
    assert L.shape == dL.shape == (101, 3)
    # A quadratic Bezier curve: its middle value, and its rate by differences.
    assert np.allclose(a.angular(a.duration / 2), (l0 + 2 * z + l1) / 4)
    h = 1e-6
    inner = t[1:-1]
    assert np.allclose((a.angular(inner + h) - a.angular(inner - h)) / (2 * h), a.dangular(inner), atol=1e-5)
    with pytest.raises(ValueError, match="no angular momentum"):
        croc.solve(croc.Scenario()).angular(0.1)


def test_a_phase_gives_its_contacts_corners():
    s = croc.Scenario()  # the walking step: both feet, the left one, both
    feet = s.contacts(0)
    assert len(feet) == 2 and len(s.contacts(1)) == 1 and all(f.shape == (4, 3) for f in feet)
    left = feet[0]
    # The rectangle's corners, in order: its centre and its sizes.
    table = s.to_dict()["phase"][0]["contacts"][0]["rectangle"]
    assert np.allclose(left.mean(axis=0), table["center"])
    sides = sorted(np.linalg.norm(np.roll(left, -1, axis=0) - left, axis=1))
    assert np.allclose(sides, sorted([table["width"]] * 2 + [table["length"]] * 2))
    flight = croc.Scenario.load(ROOT / "croc-cli" / "scenarios" / "flight_arc.toml")
    assert any(flight.contacts(i) == [] for i in range(flight.phases))
    with pytest.raises(IndexError, match="phase 3: the scenario has 3 phase"):
        s.contacts(3)


def test_scenarios_go_to_other_processes():
    import multiprocessing

    scenarios = [capture(v) for v in (0.1, 0.5, 3.0)]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        answers = pool.map(croc.solve, scenarios)
    assert answers == [croc.solve(s) for s in scenarios]


def test_a_batch_stops_on_ctrl_c(tmp_path):
    # A batch far longer than the wait, interrupted: KeyboardInterrupt
    # well before it could have ended.
    script = tmp_path / "interrupted.py"
    script.write_text(
        "import signal, threading, time, croc\n"
        "# Python's own Ctrl-C handler, as in a terminal: a shell starts a\n"
        "# background job with SIGINT ignored, and Python then keeps it so.\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "s = croc.Scenario.load(%r)\n"
        "timer = threading.Timer(0.5, lambda: signal.raise_signal(signal.SIGINT))\n"
        "def first_answer(i, answer):\n"
        "    # The interrupt timed from the batch's first answer, not from\n"
        "    # before the batch is read (on a loaded machine that takes a while).\n"
        "    global start\n"
        "    if not timer.is_alive() and start is None:\n"
        "        start = time.monotonic()\n"
        "        timer.start()\n"
        "start = None\n"
        "try:\n"
        "    croc.solve_all([s] * 2_000_000, callback=first_answer)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted after %%.1f s' %% (time.monotonic() - start))\n"
        % str(ROOT / "croc-cli" / "scenarios" / "walking_step.toml")
    )
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert out.stdout.startswith("interrupted after"), out.stdout + out.stderr
    assert float(out.stdout.split()[2]) < 10.0, out.stdout


def test_the_readme_python_examples_run():
    # The README's example, and those of croc-py/README.md that read the
    # checkout's scenarios (the others name a file of the reader's).
    outputs = []
    for readme, every in ((ROOT / "README.md", True), (ROOT / "croc-py" / "README.md", False)):
        blocks = readme.read_text().split("```python\n")[1:]
        assert blocks, f"{readme} has no Python example"
        for block in blocks:
            code = block.split("```", 1)[0]
            if not every and "croc-cli/scenarios" not in code:
                continue
            run = subprocess.run(
                [sys.executable, "-c", code],
                capture_output=True, text=True, cwd=ROOT,
            )
            assert run.returncode == 0, run.stderr
            outputs.append(run.stdout)
    assert any("robot.mass | robot.mass: must be positive" in out for out in outputs), outputs


def test_jerk_states_and_refined_formulations_pass_through_as_the_command_reads_them(croc_bin, tmp_path):
    path = ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml"
    table = tomllib.loads(path.read_text())
    table["problem"]["constraints"] = ["init_pos", "init_vel", "init_acc", "init_jerk"]
    table["init"]["dddc"] = np.array([-0.5, 0.2, 0.0])
    table["problem"]["formulation"] = {"continuous": {"refine": "adaptive", "max_rounds": 4}}
    s = croc.solve(croc.Scenario.from_dict(table))
    assert s.feasible
    assert croc.Scenario.from_dict(table).variant == "c0_dc0_ddc0_dddc0_dc1_ddc1"
    # The jerk at the start is the one asked for: 6 5 4 / T^3 times the
    # third difference of the first control points.
    p, total = s.control_points, s.durations.sum()
    jerk = 120.0 / total**3 * (p[3] - 3 * p[2] + 3 * p[1] - p[0])
    assert np.allclose(jerk, [-0.5, 0.2, 0.0], atol=1e-9)
    assert s.refinement == {
        "rounds": 1,
        "pieces": 1,
        "sufficient_rows": s.rows,
        "necessary_rows": 0,
        "candidate": None,
        "candidate_curve": None,
        "candidate_angular_momentum": None,
    }
    # The same answer as the command's.
    table["init"]["dddc"] = [-0.5, 0.2, 0.0]
    scenario = tmp_path / "jerk_adaptive.json"
    scenario.write_text(json.dumps(table))
    out = cli(croc_bin, "solve", str(scenario), "--json")
    assert json.loads(out.stdout) == json.loads(s.to_json())


def test_the_angular_momentum_comes_back_as_an_array(croc_bin):
    path = ROOT / "croc-cli" / "scenarios" / "zero_step_angular_momentum.toml"
    s = croc.solve(croc.Scenario.load(path))
    assert s.feasible
    l = s.angular_momentum
    assert l.shape == (3, 3) and l.dtype == np.float64
    assert np.array_equal(l[0], np.zeros(3)) and np.array_equal(l[2], np.zeros(3))
    out = cli(croc_bin, "solve", str(path), "--json")
    assert np.array_equal(l, np.array(json.loads(out.stdout)["angular_momentum"]["control_points"]))
    # Without angular momentum there is none.
    other = croc.solve(croc.Scenario.load(ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml"))
    assert other.angular_momentum is None


def test_the_repr_reads_as_python_writes_numbers():
    answer = croc.solve(croc.Scenario())
    assert repr(answer) == f"Solution(feasible, durations [0.3, 0.3, 0.3], cost {answer.cost!r})"


def test_times_come_as_any_1d_array_like_and_status_is_a_literal():
    import typing

    answer = croc.solve(croc.Scenario())
    expected = answer.curve(np.array([0.1, 0.2]))
    for times in ([0.1, 0.2], (0.1, 0.2)):
        np.testing.assert_array_equal(answer.curve(times), expected)
    # float32 times are the float32 values, widened.
    np.testing.assert_array_equal(
        answer.dcurve(np.array([0.25], dtype=np.float32)), answer.dcurve([float(np.float32(0.25))])
    )
    with pytest.raises(ValueError, match="1-D array-like of times"):
        answer.curve([[0.1, 0.2]])
    assert typing.get_args(croc.Status) == (
        "feasible", "infeasible", "iteration_limit", "numerical_error", "undecided"
    )
    assert answer.status in typing.get_args(croc.Status)
    assert sorted(croc.__all__) == sorted(
        [
            "DurationCover",
            "STEP_DURATIONS",
            "Scenario",
            "ScenarioError",
            "ScenarioFileNotFoundError",
            "Solution",
            "Solutions",
            "SolveIter",
            "Status",
            "Sweep",
            "cone",
            "cover_durations",
            "solve",
            "solve_all",
            "solve_iter",
        ]
    )
