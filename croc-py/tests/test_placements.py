"""Contacts given by their placements (SE3: a 4x4 homogeneous matrix, a
rotation and a translation, a pinocchio `SE3`) against the same contacts
given by centres and normals, and point layouts that cannot be told apart."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest

import croc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def rotation(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll): its columns are the frame's axes."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def quaternion(r):
    """[x, y, z, w] of a rotation matrix (w > 0 branch; the test's are small)."""
    w = np.sqrt(1.0 + np.trace(r)) / 2
    return [(r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w), w]


def homogeneous(r, t):
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, t
    return m


R = rotation(0.1, -0.2, 0.7)
T = np.array([0.1, -0.05, 0.02])
SIZE = {"length": 0.22, "width": 0.13}


def corners(contact):
    """The contact's corners as croc places them (phase 0 of a capture)."""
    s = croc.Scenario.load(ROOT / "croc-cli" / "scenarios" / "zero_step_capturable.toml")
    return s.replace(phase=[{"contacts": [contact]}]).contacts(0)[0]


@pytest.mark.parametrize(
    "form",
    [
        {"placement": homogeneous(R, T)},
        {"placement": homogeneous(R, T).tolist()},
        {"placement": {"rotation": R, "translation": T}},
        {"placement": {"rotation": quaternion(R), "translation": T}},
        {"center": T, "rotation": R},
    ],
    ids=["4x4 array", "4x4 list", "rotation + translation", "quaternion + translation", "center + 3x3 rotation"],
)
def test_a_rectangle_placed_any_way_is_the_one_its_frame_says(form):
    got = corners({"rectangle": {**form, **SIZE}, "mu": 0.5})
    # The frame's (+-length/2, +-width/2, 0), in the world.
    local = np.array([[sx * 0.11, sy * 0.065, 0.0] for sx, sy in [(1, 1), (-1, 1), (-1, -1), (1, -1)]])
    expected = local @ R.T + T
    for e in expected:
        assert min(np.linalg.norm(got - e, axis=1)) < 1e-12
    # The cone: that of the rectangle by centre and quaternion, to rounding.
    reference = croc.cone([{"rectangle": {"center": T, "rotation": quaternion(R), **SIZE}, "mu": 0.5}])
    placed = croc.cone([{"rectangle": {**form, **SIZE}, "mu": 0.5}])
    for a, b in zip(placed, reference):
        np.testing.assert_allclose(a, b, atol=1e-12)


def test_points_in_a_placements_frame_are_moved_into_the_world():
    local = [[0.1, 0.05, 0.0], [-0.1, 0.05, 0.0], [0.0, -0.05, 0.0]]
    placed = croc.cone([{"points": local, "placement": homogeneous(R, T), "mu": 0.6}])
    world = (np.array(local) @ R.T + T).tolist()
    given = croc.cone([{"points": world, "normal": R[:, 2], "mu": 0.6}])
    for a, b in zip(placed, given):
        np.testing.assert_allclose(a, b, atol=1e-12)
    with pytest.raises(croc.ScenarioError) as e:
        croc.cone([{"points": local, "placement": homogeneous(R, T), "normal": [0, 0, 1], "mu": 0.6}])
    assert e.value.field == "contacts[0].normal" and "a placement sets the normal" in str(e.value)


def test_a_bad_placement_names_its_field_and_says_what_is_expected():
    def refused(rectangle, field, says):
        with pytest.raises(croc.ScenarioError) as e:
            croc.cone([{"rectangle": {**rectangle, **SIZE}, "mu": 0.5}])
        assert e.value.field == field, str(e.value)
        assert says in str(e.value)

    at = "contacts[0].rectangle"
    refused({"placement": np.eye(3)}, f"{at}.placement", "a 4x4 homogeneous matrix")
    refused({"placement": homogeneous(2 * R, T)}, f"{at}.placement", "not a rotation matrix")
    skewed = homogeneous(R, T)
    skewed[3] = [0.0, 0.0, 0.1, 1.0]
    refused({"placement": skewed}, f"{at}.placement", "the last row of a homogeneous matrix is [0, 0, 0, 1]")
    mirrored = R.copy()
    mirrored[:, 2] *= -1  # a left-handed frame: the normal would point into the ground
    refused({"center": T, "rotation": mirrored}, f"{at}.rotation", "right-handed")
    refused({"center": T, "rotation": R[:2]}, f"{at}.rotation", "3x3 rotation matrix")
    refused({"center": T, "rotation": [0, 0, 1]}, f"{at}.rotation", "found 3 number(s)")
    refused({"placement": homogeneous(R, T), "center": T}, f"{at}.placement", "leave out `center`")
    refused({"placement": {"rotation": R}}, f"{at}.placement.translation", "missing field `translation`")
    refused({"normal": [0, 0, 1]}, f"{at}.center", "missing field `center` (or give a `placement`)")
    with pytest.raises(croc.ScenarioError) as e:
        croc.cone([{"rectangle": {"center": T, "normal": [0, 0, 1], **SIZE}, "placement": homogeneous(R, T), "mu": 0.5}])
    assert e.value.field == "contacts[0].placement"


def test_point_arrays_whose_layout_is_ambiguous_are_refused():
    three = np.array([[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [-0.1, -0.1, 0.0]])
    with pytest.raises(croc.ScenarioError) as e:
        croc.cone([{"points": three, "normal": [0, 0, 1], "mu": 0.5}])
    assert e.value.field == "contacts[0].points"
    assert "(3, 3) array is ambiguous" in str(e.value) and "(n, 3), one point per row" in str(e.value)
    # Columns, the reference's habit: told to transpose.
    columns = np.array([[0.1, 0.0, -0.1, 0.0], [0.0, 0.1, -0.1, 0.05], [0.0] * 4])
    with pytest.raises(croc.ScenarioError, match=r"a \(3, 4\) array: points are rows.*array\.T") as e:
        croc.cone([{"points": columns, "normal": [0, 0, 1], "mu": 0.5}])
    # Rows are fine as an (n, 3) array, and three points as a list.
    H, _, _ = croc.cone([{"points": columns.T, "normal": [0, 0, 1], "mu": 0.5}])
    assert H.shape[0] > 0
    croc.cone([{"points": three.tolist(), "normal": [0, 0, 1], "mu": 0.5}])
    # In a scenario too, named by its field.
    s = croc.Scenario().to_dict()
    s["phase"][0]["contacts"] = [{"points": three, "normal": [0, 0, 1], "mu": 0.5}]
    with pytest.raises(croc.ScenarioError) as e:
        croc.Scenario.from_dict(s)
    assert e.value.field == "phase[0].contacts[0].points"


def test_a_placed_scenario_is_written_out_as_the_command_reads_it(tmp_path):
    # to_json of a dict holding arrays and a placement is a scenario the
    # command solves to the same answer.
    s = croc.Scenario().to_dict()
    for phase in s["phase"]:
        for c in phase["contacts"]:
            r = c["rectangle"]
            r["placement"] = homogeneous(np.eye(3), r.pop("center"))
            del r["normal"]
    placed = croc.Scenario.from_dict(s)
    assert placed.solve() == croc.Scenario().solve()
    path = tmp_path / "placed.json"
    path.write_text(placed.to_json())
    assert croc.Scenario.load(path) == placed


def test_a_pinocchio_se3_is_a_placement():
    pin = pytest.importorskip("pinocchio")
    m = pin.SE3(R, T)
    placed = croc.cone([{"rectangle": {"placement": m, **SIZE}, "mu": 0.5}])
    given = croc.cone([{"rectangle": {"placement": homogeneous(R, T), **SIZE}, "mu": 0.5}])
    for a, b in zip(placed, given):
        np.testing.assert_allclose(a, b, atol=1e-12)
    # pinocchio's quaternion is [x, y, z, w], croc's order.
    q = pin.Quaternion(R).coeffs()
    by_quaternion = croc.cone([{"rectangle": {"center": T, "rotation": q, **SIZE}, "mu": 0.5}])
    for a, b in zip(by_quaternion, given):
        np.testing.assert_allclose(a, b, atol=1e-12)
    # Points in an SE3's frame.
    local = [[0.1, 0.05, 0.0], [-0.1, 0.05, 0.0], [0.0, -0.05, 0.0]]
    assert np.allclose(
        croc.cone([{"points": local, "placement": m, "mu": 0.5}])[0],
        croc.cone([{"points": local, "placement": homogeneous(R, T), "mu": 0.5}])[0],
    )


def test_the_talos_example_runs():
    pytest.importorskip("pinocchio")
    pytest.importorskip("example_robot_data")
    run = subprocess.run(
        [sys.executable, str(ROOT / "croc-py" / "examples" / "talos.py"), "/dev/null"],
        capture_output=True,
        text=True,
        env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"},
    )
    assert run.returncode == 0, run.stderr
    assert "walking step: feasible" in run.stdout and "at 0.5 m/s: infeasible" in run.stdout
