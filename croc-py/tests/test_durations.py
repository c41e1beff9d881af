"""`croc.cover_durations` (the command's `croc durations --cover`): every
count against plain solves of each combination (`croc.solve_all`, every row
formed, no warm start), the cover's claims against those solves, the
command's JSON, progress and stopping, and the errors."""

import itertools
import json
import pathlib
import subprocess

import numpy as np
import pytest

import croc

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "croc-cli" / "scenarios"
STEPS = ["walking_step.toml", "inclined_platform.toml", "quick_step.toml", "gap_crossing.toml"]
GRID = (0.2, 1.0, 0.2)
VALUES = [0.2, 0.4, 0.6, 0.8, 1.0]


def steps():
    return [croc.Scenario.load(SCENARIOS / name) for name in STEPS]


def plain_verdicts(scenario):
    """Whether each combination of the grid is feasible, by a solve of each
    alone (the last phase's duration changing fastest)."""
    combos = [list(c) for c in itertools.product(VALUES, repeat=3)]
    alone = [scenario.replace(problem={"durations": [c], "search": "first"}) for c in combos]
    return combos, np.asarray(croc.solve_all(alone).feasible)


def test_every_count_and_every_pick_is_what_plain_solves_say():
    scenarios = steps()
    cover = croc.cover_durations(scenarios, grid=GRID)
    assert cover.grid == GRID and cover.combinations == 125
    verdicts = [plain_verdicts(s) for s in scenarios]
    combos = verdicts[0][0]
    counts = [int(v.sum()) for _, v in verdicts]
    assert list(cover.feasible_counts) == counts
    assert cover.feasible_for_none == [i for i, n in enumerate(counts) if n == 0]
    assert cover.coverable == sum(n > 0 for n in counts)
    # Each pick covers what it claims, and together they cover every
    # coverable scenario.
    covered = set()
    for k, durations in enumerate(cover.durations):
        column = combos.index(list(durations))
        newly = {i for i, (_, v) in enumerate(verdicts) if v[column]} - covered
        assert len(newly) == cover.newly[k]
        covered |= newly
        assert len(covered) == cover.covered[k]
    assert len(covered) == cover.coverable
    assert len(cover) == len(cover.durations) >= 1


def test_the_cover_is_the_commands(croc_bin):
    out = subprocess.run(
        [croc_bin, "durations", "--cover", *[str(SCENARIOS / n) for n in STEPS],
         "--grid", "0.2:1.0:0.2", "--json", "--threads", "2"],
        check=True, capture_output=True, text=True,
    ).stdout
    command = json.loads(out)
    cover = croc.cover_durations(steps(), grid=GRID, threads=1)
    assert command["durations"] == [list(d) for d in cover.durations]
    assert [c["feasible"] for c in command["scenarios"]] == list(cover.feasible_counts)
    assert command["coverable"] == cover.coverable


def test_progress_is_called_and_a_raise_stops_the_cover():
    seen = []
    croc.cover_durations(steps(), grid=GRID, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (4, 4)
    assert all(total == 4 for _, total in seen)

    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop

    with pytest.raises(Stop):
        croc.cover_durations(steps() * 4, grid=GRID, threads=1, progress=stop)


def test_bad_input_is_named():
    one_phase = croc.Scenario.load(SCENARIOS / "zero_step_capturable.toml")
    with pytest.raises(croc.ScenarioError, match=r"scenarios\[1\].*phases"):
        croc.cover_durations([steps()[0], one_phase], grid=GRID)
    with pytest.raises(ValueError, match="grid: .*below"):
        croc.cover_durations(steps(), grid=(1.0, 0.5, 0.1))
    with pytest.raises(ValueError, match="most"):
        croc.cover_durations(steps(), grid=GRID, most=0)
    with pytest.raises(TypeError):
        croc.cover_durations([1, 2], grid=GRID)


def test_steps_names_the_shipped_cover():
    s = steps()[0].replace(problem={"durations": "steps"})
    assert s.durations == [list(d) for d in croc.STEP_DURATIONS]
    assert all(len(d) == 3 for d in croc.STEP_DURATIONS)
    with pytest.raises(croc.ScenarioError, match="three phases"):
        croc.Scenario.load(SCENARIOS / "zero_step_capturable.toml").replace(
            problem={"durations": "steps"}
        )
    with pytest.raises(croc.ScenarioError, match=r"problem\.durations.*unknown list"):
        steps()[0].replace(problem={"durations": "fast"})
