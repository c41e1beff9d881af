"""croc.compat, the reference implementation's Python API on croc: the
reference's own binding test, and the mapping of each call to the croc
problem it stands for, checked against croc's own API and independent
computations (no reference installed: CI does not have it; the side by
side is tests/benches/reference/compat.py)."""

import math
import pathlib
import runpy
import sys

import numpy as np
import pytest

import croc
from croc.compat import _curves
from croc.compat import bezier_com_traj as bct
from croc.compat import centroidal_dynamics as hcd

HERE = pathlib.Path(__file__).resolve().parent
BINDING_TESTS = HERE / "reference" / "binding_tests.py"
PP = hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP
UP = np.array([0.0, 0.0, 1.0])


def corners(center, length=0.2172, width=0.138):
    hx, hy = length / 2, width / 2
    return np.array([np.asarray(center, float) + [sx * hx, sy * hy, 0.0] for sx in (1, -1) for sy in (1, -1)])


def stance(feet, mu=0.5, mass=50.0, name="stance"):
    eq = hcd.Equilibrium(name, mass, 4)
    points = np.vstack([corners(f) for f in feet])
    assert eq.setNewContacts(points, np.tile(UP, (len(points), 1)), mu, PP)
    return eq


@pytest.fixture
def without_ndcurves(monkeypatch):
    """ndcurves hidden: the results' curves are the stand-in Bezier."""
    monkeypatch.setitem(sys.modules, "ndcurves", None)
    monkeypatch.setattr(_curves, "_looked", False)
    monkeypatch.setattr(_curves, "_ndcurves", None)
    yield
    _curves._looked = False


# --- the reference's own test -------------------------------------------------


def test_the_reference_binding_test_passes_on_croc_compat(capsys):
    pytest.importorskip("ndcurves")
    runpy.run_path(str(BINDING_TESTS), run_name="__main__")
    assert "all tests passed" in capsys.readouterr().out


def test_the_reference_binding_test_changes_only_its_imports():
    text = BINDING_TESTS.read_text()
    body = text[text.index("import ndcurves") :]
    assert "hpp_bezier_com_traj" not in body and "hpp_centroidal_dynamics" not in body
    assert body.count("from croc.compat.bezier_com_traj import (") == 1
    assert body.count("from croc.compat.centroidal_dynamics import ") == 1
    assert "BSD 2-Clause License" in text


def test_the_reference_binding_test_without_ndcurves(without_ndcurves, tmp_path, capsys):
    """The same script on the stand-in curves (where ndcurves is not
    installed): its `import ndcurves` line removed, nothing else."""
    text = BINDING_TESTS.read_text()
    script = tmp_path / "binding_tests_without_ndcurves.py"
    script.write_text(text.replace("import ndcurves  # noqa - necessary to register ndcurves::bezier_curve\n", "", 1))
    runpy.run_path(str(script), run_name="__main__")
    assert "all tests passed" in capsys.readouterr().out


# --- zero-step ----------------------------------------------------------------


def zero_step_scenario(c0, dc0, T, formulation, feet=((0.0, 0.0, 0.0),), mu=0.5):
    """The reference's 0-step problem written directly for croc: its cubic
    c0, c0 + T dc0 / 3, y, y (init_pos, init_vel, end_vel with dc1 = 0),
    cost |y - c0|^2."""
    return croc.Scenario.from_dict(
        {
            "schema": 1,
            "robot": {"mass": 50.0},
            "problem": {
                "kind": "transition",
                "constraints": ["init_pos", "init_vel", "end_vel"],
                "cost": "distance",
                "formulation": formulation,
                "durations": [[T]],
            },
            "init": {"c": list(c0), "dc": list(dc0)},
            "goal": {"dc": [0.0, 0.0, 0.0]},
            "phase": [
                {
                    "contacts": [
                        {"rectangle": {"center": list(f), "normal": [0, 0, 1], "length": 0.2172, "width": 0.138}, "mu": mu}
                        for f in feet
                    ]
                }
            ],
        }
    )


@pytest.mark.parametrize(
    "time_step, formulation",
    [
        (-1.0, {"continuous": {"elevation": 1}}),
        (0.1, {"discretized": {"points_per_phase": 13}}),  # int(1.2 / 0.1) + 1
        (0.5, {"discretized": {"points_per_phase": 3}}),  # int(1.2 / 0.5) + 1
        (5.0, {"continuous": {"elevation": 1}}),  # no whole step: control points
    ],
)
def test_zero_step_is_the_references_cubic(time_step, formulation):
    c0, dc0, T = np.array([0.02, -0.01, 0.8]), np.array([0.15, 0.05, 0.0]), 1.2
    a = bct.zeroStepCapturability(stance([(0, 0, 0)]), c0, dc0, np.zeros(3), False, T, time_step)
    expected = croc.solve(zero_step_scenario(c0, dc0, T, formulation))
    assert a.success and expected.feasible
    np.testing.assert_allclose(a.x, expected.free_point, atol=1e-12)
    # The reference's cost: the distance itself, not its square.
    assert a.cost == pytest.approx(np.linalg.norm(a.x - c0), abs=1e-15)
    # Its curve: the cubic, at rest at T.
    cubic = _curves.Bezier(np.array([c0, c0 + T * dc0 / 3, a.x, a.x]).T, 0.0, T)
    for t in np.linspace(0, T, 9):
        np.testing.assert_allclose(np.asarray(a.c_of_t(t)).reshape(3), cubic(t), atol=1e-12)
    np.testing.assert_allclose(np.asarray(a.c_of_t.derivate(T, 1)).reshape(3), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.asarray(a.dL_of_t(T)).reshape(3), 0.0)


def test_zero_step_samples_accept_at_least_what_the_control_points_accept():
    """Control-point rows are sufficient, sampled rows necessary only: over
    a sweep of initial velocities, what the control points accept the
    samples accept too, and each answers as croc's own problem does."""
    eq = stance([(0, 0, 0)])
    c0 = np.array([0.0, 0.0, 0.8])
    verdicts = []
    for v in np.linspace(0.25, 0.4, 31):
        dc0 = np.array([v, 0.0, 0.0])
        cp = bct.zeroStepCapturability(eq, c0, dc0, np.zeros(3), False, 1.0, -1.0)
        sampled = bct.zeroStepCapturability(eq, c0, dc0, np.zeros(3), False, 1.0, 0.05)
        assert cp.success == croc.solve(zero_step_scenario(c0, dc0, 1.0, {"continuous": {"elevation": 1}})).feasible
        assert sampled.success == croc.solve(zero_step_scenario(c0, dc0, 1.0, {"discretized": {"points_per_phase": 21}})).feasible
        assert sampled.success or not cp.success
        verdicts.append((cp.success, sampled.success))
    assert (True, True) in verdicts and (False, False) in verdicts


def test_a_failed_answer_behaves_as_the_references():
    eq = stance([(0, 0, 0)])
    a = bct.zeroStepCapturability(eq, [0, 0, 0.8], [5.0, 0, 0], np.zeros(3), False, 0.5, -1.0)
    assert not a.success
    assert a.cost == -1.0
    with pytest.raises(RuntimeError, match="attributes not accessible for false resData"):
        a.x
    assert a.c_of_t.min() == 0.0 and a.c_of_t.max() == 1.0
    np.testing.assert_array_equal(np.asarray(a.c_of_t(0.5)).reshape(3), 0.0)


def test_zero_step_kinematics():
    """Kinematic rows Kin c <= kin: loose ones change nothing, rows no
    capture meets make it infeasible, and the bounds may be a column (the
    reference's `matrix(kin)`)."""
    eq = stance([(0, 0, 0)])
    c0, dc0 = np.array([0.0, 0.0, 0.8]), np.array([0.2, 0.0, 0.0])
    free = bct.zeroStepCapturability(eq, c0, dc0, np.zeros(3), False, 1.0, -1.0)
    assert free.success
    K = np.vstack([np.eye(3), -np.eye(3)])
    loose = np.concatenate([c0 + 1.0, -(c0 - 1.0)])
    a = bct.zeroStepCapturability(eq, c0, dc0, np.zeros(3), False, 1.0, -1.0, K, loose)
    np.testing.assert_allclose(a.x, free.x, atol=1e-12)
    b = bct.zeroStepCapturability(eq, c0, dc0, np.zeros(3), False, 1.0, -1.0, K, loose.reshape(-1, 1))
    np.testing.assert_array_equal(b.x, a.x)
    low = bct.zeroStepCapturability(eq, c0, dc0, np.zeros(3), False, 1.0, -1.0, np.array([[0.0, 0.0, 1.0]]), [0.5])
    assert not low.success
    with pytest.raises(RuntimeError):
        bct.zeroStepCapturability(eq, c0, dc0, np.zeros(3), False, 1.0, -1.0, K, [1.0, 2.0])


def test_zero_step_refuses_what_it_does_not_provide():
    eq = stance([(0, 0, 0)])
    with pytest.raises(NotImplementedError):
        bct.zeroStepCapturability(eq, [0, 0, 0.8], [0, 0, 0], np.zeros(3), True, 1.0, -1.0)
    assert issubclass(NotImplementedError, RuntimeError)
    with pytest.raises(RuntimeError, match="EQUILIBRIUM_ALGORITHM_PP"):
        bct.zeroStepCapturability(hcd.Equilibrium("empty", 50.0, 4), [0, 0, 0.8], [0, 0, 0], [0, 0, 0], False, 1.0, -1.0)
    with pytest.raises(TypeError, match="c0"):
        bct.zeroStepCapturability(eq, [0, 0.8], [0, 0, 0], [0, 0, 0], False, 1.0, -1.0)


# --- computeCOMTraj -------------------------------------------------------------

LEFT, RIGHT, MOVED = (0.0, 0.1, 0.0), (0.0, -0.1, 0.0), (0.25, -0.1, 0.0)


DOUBLE = ([LEFT, RIGHT], [LEFT, RIGHT], [LEFT, RIGHT])


def walking_problem(
    flags,
    cost=bct.ACCELERATION,
    c0=(0.0, 0.0, 0.8),
    dc0=(0.0, 0.0, 0.0),
    c1=(0.125, 0.0, 0.8),
    mu=0.5,
    phases=([LEFT, RIGHT], [LEFT], [LEFT, MOVED]),
):
    pd = bct.ProblemData()
    pd.c0_, pd.dc0_, pd.c1_ = c0, dc0, c1
    pd.constraints_.flag_ = flags
    pd.costFunction_ = cost
    for feet in phases:
        pd.addContact(bct.ContactData(stance(feet, mu)))
    return pd


def flat_contacts(feet, mu=0.5):
    """croc's contacts of flat feet centred at `feet`."""
    return [{"points": corners(f).tolist(), "normal": [0, 0, 1], "mu": mu} for f in feet]


def walking_step_scenario(Ts, phases, c0=(0.0, 0.0, 0.8), dc0=(0.0, 0.0, 0.0), c1=(0.125, 0.0, 0.8), **problem):
    """croc's own walking step (both ends fixed, at rest at `c1`, its own
    acceleration cost) on scenario `phases`, with `problem`'s extra keys."""
    return croc.Scenario.from_dict(
        {
            "schema": 1,
            "robot": {"mass": 50.0},
            "problem": {
                "kind": "transition",
                "constraints": ["init_pos", "init_vel", "end_vel", "end_pos"],
                "cost": "acceleration",
                "durations": [list(Ts)],
                **problem,
            },
            "init": {"c": list(c0), "dc": list(dc0)},
            "goal": {"c": list(c1), "dc": [0, 0, 0]},
            "phase": list(phases),
        }
    )


F = bct.ConstraintFlag
STEP = F.INIT_POS | F.INIT_VEL | F.END_VEL | F.END_POS
CAPTURE = F.INIT_POS | F.INIT_VEL | F.END_VEL


def test_defaults_are_the_references():
    c = bct.Constraints()
    assert c.flag_ == STEP and not c.constrainAcceleration_
    assert (c.maxAcceleration_, c.reduce_h_) == (10.0, 1e-3)
    pd = bct.ProblemData()
    assert pd.costFunction_ == bct.ACCELERATION and pd.GIWCrepresentation_ == bct.DOUBLE_DESCRIPTION
    np.testing.assert_array_equal(pd.c0_, 0.0)
    assert bct.INIT_POS == F.INIT_POS == 1 and bct.SOLVER_QUADPROG == 1
    assert hcd.EQUILIBRIUM_ALGORITHM_PP == PP and hcd.LP_STATUS_OPTIMAL == 0


def test_the_walking_step_is_croc_with_the_references_tightening_and_bound():
    """Rest to rest on equal phases: the reference's sampled acceleration
    and croc's integral share their centre (the midpoint), so the answer is
    the croc problem with the same cones tightened by reduce_h_ (in the
    wrench per unit mass: m reduce_h on croc's rows) and the bound scaled to
    the curve's normalised time."""
    pd = walking_problem(STEP)
    Ts = [0.6, 0.6, 0.6]
    a = bct.computeCOMTraj(pd, Ts, -1.0)
    assert a.success
    phases = []
    for feet in ([LEFT, RIGHT], [LEFT], [LEFT, MOVED]):
        H, h, _ = croc.cone(flat_contacts(feet))
        phases.append({"cone": {"H": H, "h": h - 50.0 * 1e-3}})
    expected = croc.solve(walking_step_scenario(Ts, phases, max_acceleration=10.0 / 1.8**2))
    np.testing.assert_allclose(a.x, expected.free_point, atol=1e-12)
    # Tighter rows: a different answer (the tightening is not a no-op).
    pd.constraints_.reduce_h_ = 0.0
    assert np.linalg.norm(bct.computeCOMTraj(pd, Ts, -1.0).x - a.x) > 1e-5


def sampled_acceleration_optimum(c0, dc0, Ts, c1=None):
    """Independently: the y minimising the reference's continuous cost, a
    sum of |ddc|^2 at 0 and 7 evenly spaced times a phase, for the capture
    cubic c0, c0 + T dc0 / 3, y, y, or with `c1` the step's quartic
    c0, c0 + T dc0 / 4, y, c1, c1 (at rest at c1; ddc is affine in y:
    least squares)."""
    T = sum(Ts)
    times, t = [0.0], 0.0
    for d in Ts:
        for _ in range(7):
            t += d / 7
            times.append(t)
    times[-1] = T

    def points(y):
        if c1 is None:
            return [c0, c0 + T * dc0 / 3, y, y]
        return [c0, c0 + T * dc0 / 4, y, c1, c1]

    def ddc(y, s):
        return _curves.Bezier(np.array(points(y)).T, 0.0, T).derivate(s, 2)

    b = np.array([ddc(np.zeros(3), s) for s in times])  # ddc = beta y + b
    beta = np.array([ddc(np.ones(3), s)[0] - b[i][0] for i, s in enumerate(times)])
    return -(beta @ b) / (beta @ beta)


def test_the_acceleration_cost_is_the_references_sampled_sum():
    """With the end point free, the answer is the minimiser of the
    reference's sampled sum (not croc's integral), here unconstrained (a
    wide, high-friction stance, a slow start)."""
    c0, dc0, Ts = np.array([0.0, 0.0, 0.8]), np.array([0.05, 0.02, 0.0]), [0.3, 0.9, 0.5]
    pd = walking_problem(CAPTURE, c0=c0, dc0=dc0, mu=1.5, phases=DOUBLE)
    pd.constraints_.reduce_h_ = 0.0
    pd.constraints_.maxAcceleration_ = 1e3
    a = bct.computeCOMTraj(pd, Ts, -1.0)
    assert a.success
    np.testing.assert_allclose(a.x, sampled_acceleration_optimum(c0, dc0, Ts), atol=1e-9)


def test_the_step_with_both_ends_fixed_has_the_references_sampled_optimum():
    """End position and velocity fixed, unequal phases, moving at the start:
    the reference's sampled sum and croc's exact integral have different
    centres, and the answer is the reference's (croc's `free_point` cost),
    here unconstrained."""
    c0, dc0, c1 = np.array([0.0, 0.0, 0.8]), np.array([0.1, 0.03, 0.0]), np.array([0.02, 0.0, 0.8])
    Ts = [0.4, 0.9, 0.5]
    pd = walking_problem(STEP, c0=c0, dc0=dc0, c1=c1, mu=1.5, phases=DOUBLE)
    pd.constraints_.reduce_h_ = 0.0
    pd.constraints_.maxAcceleration_ = 1e3
    a = bct.computeCOMTraj(pd, Ts, -1.0)
    assert a.success
    centre = sampled_acceleration_optimum(c0, dc0, Ts, c1=c1)
    np.testing.assert_allclose(a.x, centre, atol=1e-9)
    # croc's own acceleration cost (the integral) answers elsewhere.
    phases = [{"contacts": flat_contacts(feet, mu=1.5)} for feet in DOUBLE]
    own = croc.solve(walking_step_scenario(Ts, phases, c0=c0.tolist(), dc0=dc0.tolist(), c1=c1.tolist()))
    assert own.feasible and np.linalg.norm(np.asarray(own.free_point) - centre) > 1e-4


def test_the_distance_cost_is_the_midpoint_even_with_a_free_end():
    c0, c1 = np.array([0.0, 0.0, 0.8]), np.array([0.02, 0.0, 0.82])
    pd = walking_problem(CAPTURE, cost=bct.DISTANCE_TRAVELED, c0=c0, c1=c1, mu=1.5, phases=DOUBLE)
    pd.constraints_.reduce_h_ = 0.0
    pd.constraints_.maxAcceleration_ = 1e3
    a = bct.computeCOMTraj(pd, [0.6, 0.6, 0.6], -1.0)
    assert a.success
    np.testing.assert_allclose(a.x, (c0 + c1) / 2, atol=1e-9)
    # The reference's objective: |y|^2 / 2 - mid . y.
    assert a.cost == pytest.approx(0.5 * a.x @ a.x - (c0 + c1) / 2 @ a.x, abs=1e-12)


def test_the_continuous_acceleration_bound_is_in_normalised_time():
    """The reference bounds d2c/ds2 (s = t / T) by maxAcceleration_ in the
    continuous formulation: a step whose |ddc| stays below the bound in
    m/s^2 is refused when T^2 |ddc| exceeds it, and accepted with the bound
    times T^2; the discretized formulation bounds m/s^2, only when asked."""
    pd = walking_problem(STEP, mu=1.5)
    pd.constraints_.reduce_h_ = 0.0
    Ts = [0.6, 0.6, 0.6]
    free = bct.computeCOMTraj(pd, Ts, -1.0)
    pd.constraints_.maxAcceleration_ = 1e3
    loose = bct.computeCOMTraj(pd, Ts, -1.0)
    assert loose.success
    T = loose.c_of_t.max()
    ddc = np.array([np.asarray(loose.c_of_t.derivate(t, 2)).reshape(3) for t in np.linspace(0, T, 181)])
    peak = np.abs(ddc).max()
    bound = 1.2 * peak  # above |ddc| everywhere, below T^2 |ddc|
    assert bound < 1.8**2 * peak
    pd.constraints_.maxAcceleration_ = bound
    assert not bct.computeCOMTraj(pd, Ts, -1.0).success
    pd.constraints_.maxAcceleration_ = bound * 1.8**2 * 1.5
    assert bct.computeCOMTraj(pd, Ts, -1.0).success
    pd.constraints_.maxAcceleration_ = 0.5 * peak
    assert bct.computeCOMTraj(pd, Ts, 0.05).success  # not asked for
    pd.constraints_.constrainAcceleration_ = True
    assert not bct.computeCOMTraj(pd, Ts, 0.05).success
    assert free.success


def test_computeCOMTraj_errors_are_the_references():
    pd = walking_problem(STEP)
    with pytest.raises(RuntimeError, match="different size than the number of contact phases"):
        bct.computeCOMTraj(pd, [0.4, 0.4], 0.05)
    pd.constraints_.flag_ = F.INIT_POS | F.END_POS | F.END_ACC
    with pytest.raises(RuntimeError, match="Current constraints set are not implemented"):
        bct.computeCOMTraj(pd, [0.4, 0.4, 0.4], -1)
    pd.constraints_.flag_ = STEP | F.TWO_FREE_VAR
    with pytest.raises(NotImplementedError, match="one free control point"):
        bct.computeCOMTraj(pd, [0.4, 0.4, 0.4], -1)
    pd.constraints_.flag_ = CAPTURE
    pd.dc1_ = [0.1, 0, 0]
    with pytest.raises(RuntimeError, match="Capturability not implemented"):
        bct.computeCOMTraj(pd, [0.4, 0.4, 0.4], -1)
    pd.dc1_ = [0, 0, 0]
    pd.costFunction_ = bct.TARGET_END_VELOCITY
    with pytest.raises(RuntimeError, match="computeCostEndVelocity"):
        bct.computeCOMTraj(pd, [0.4, 0.4, 0.4], -1)
    pd.costFunction_ = bct.UNKNOWN_COST
    with pytest.raises(RuntimeError, match="Unknown cost function"):
        bct.computeCOMTraj(pd, [0.4, 0.4, 0.4], -1)
    with pytest.raises(TypeError, match="c0_"):
        pd.c0_ = [1.0, 2.0]


def test_every_one_free_variable_curve_solves_and_meets_its_conditions():
    c0, dc0, c1 = np.array([0.0, 0.0, 0.8]), np.array([0.1, 0.0, 0.0]), np.array([0.05, 0.0, 0.8])
    for flags in (
        F.INIT_POS | F.INIT_VEL | F.END_POS,
        CAPTURE,
        STEP,
        F.INIT_POS | F.INIT_VEL | F.INIT_ACC,
        F.INIT_POS | F.INIT_VEL | F.INIT_ACC | F.END_POS,
        F.INIT_POS | F.INIT_VEL | F.INIT_ACC | F.END_VEL | F.END_POS,
        F.INIT_POS | F.INIT_VEL | F.INIT_ACC | F.END_ACC | F.END_VEL | F.END_POS,
    ):
        pd = walking_problem(flags, c0=c0, dc0=dc0, c1=c1, mu=1.0, phases=DOUBLE)
        a = bct.computeCOMTraj(pd, [0.6, 0.6, 0.6], -1.0)
        assert a.success, flags
        c = a.c_of_t
        T = c.max()
        np.testing.assert_allclose(np.asarray(c(0.0)).reshape(3), c0, atol=1e-12)
        np.testing.assert_allclose(np.asarray(c.derivate(0.0, 1)).reshape(3), dc0, atol=1e-12)
        if F.END_POS in flags:
            np.testing.assert_allclose(np.asarray(c(T)).reshape(3), c1, atol=1e-12)
        if F.END_VEL in flags:
            np.testing.assert_allclose(np.asarray(c.derivate(T, 1)).reshape(3), 0.0, atol=1e-12)


def test_problem_data_copies_its_phases():
    eq = stance([LEFT, RIGHT])
    contact = bct.ContactData(eq)
    assert contact.contactPhase_ is eq
    pd = bct.ProblemData()
    pd.constraints_.flag_ = CAPTURE
    pd.c0_ = [0, 0, 0.8]
    pd.addContact(contact)
    before = bct.computeCOMTraj(pd, [1.0], -1).x
    # Moving the stance afterwards does not move the problem's phase.
    pts = corners((1.0, 0.0, 0.0))
    eq.setNewContacts(pts, np.tile(UP, (4, 1)), 0.5, PP)
    np.testing.assert_array_equal(bct.computeCOMTraj(pd, [1.0], -1).x, before)
    constraints = pd.constraints_
    constraints.flag_ = STEP
    assert pd.constraints_.flag_ == STEP  # returned by reference


def test_results_are_ndcurves_when_installed():
    ndcurves = pytest.importorskip("ndcurves")
    a = bct.zeroStepCapturability(stance([(0, 0, 0)]), [0, 0, 0.8], [0.1, 0, 0], [0, 0, 0], False, 1.0, -1.0)
    assert isinstance(a.c_of_t, ndcurves.bezier) and a.c_of_t.max() == 1.0


def test_stand_in_curve_matches_croc(without_ndcurves):
    a = bct.zeroStepCapturability(stance([(0, 0, 0)]), [0, 0, 0.8], [0.1, 0, 0], [0, 0, 0], False, 1.0, -1.0)
    assert isinstance(a.c_of_t, _curves.Bezier)
    t = np.linspace(0, 1, 11)
    sol = a.solution
    np.testing.assert_allclose([a.c_of_t(s) for s in t], sol.curve(t), atol=1e-14)
    np.testing.assert_allclose([a.c_of_t.derivate(s, 2) for s in t], sol.ddcurve(t), atol=1e-12)
    with pytest.raises(ValueError, match="out of range"):
        a.c_of_t(1.5)


# --- Equilibrium ------------------------------------------------------------------


def test_equilibrium_cone_is_crocs_with_the_references_sign():
    eq = stance([LEFT, MOVED])
    H, h = eq.getPolytopeInequalities()
    Hc, hc, _ = croc.cone(
        [{"rectangle": {"center": list(f), "normal": [0, 0, 1], "length": 0.2172, "width": 0.138}, "mu": 0.5} for f in (LEFT, MOVED)]
    )
    # Rows on the gravito-inertial wrench, the opposite of the contact wrench.
    assert sorted(map(tuple, np.round(-H, 9))) == sorted(map(tuple, np.round(Hc, 9)))
    np.testing.assert_array_equal(h, 0.0)


def test_equilibrium_refusals_are_the_references():
    eq = hcd.Equilibrium("t", 54.0, 4)
    P = corners((0, 0, 0))
    assert not eq.setNewContacts(P, np.tile([0, 0, 1.1], (4, 1)), 0.3, PP)  # not unit
    assert not eq.setNewContacts(P, np.tile(UP, (4, 1)), 0.3, hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_IP)
    with pytest.raises(TypeError, match="points are rows"):
        eq.setNewContacts(P.T, np.tile(UP, (4, 1)).T, 0.3, PP)
    with pytest.raises(NotImplementedError, match="4 generators"):
        hcd.Equilibrium("t", 54.0, 6)
    with pytest.raises(ValueError, match="mass"):
        hcd.Equilibrium("t", -1.0, 4)
    # Not PP: no facets (the reference's placeholder zeros).
    eq.setNewContacts(P, np.tile(UP, (4, 1)), 0.3, hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_LP)
    H, h = eq.getPolytopeInequalities()
    assert H.shape == (6, 6) and not H.any() and not h.any()


def test_static_equilibrium_and_robustness():
    points = corners((0, 0, 0))
    normals = np.tile(UP, (4, 1))
    eq = hcd.Equilibrium("t", 54.0, 4)
    eq.setNewContacts(points, normals, 0.5, PP)
    assert eq.checkRobustEquilibrium([0.0, 0.0, 0.8]) == (hcd.LP_STATUS_OPTIMAL, True)
    assert eq.checkRobustEquilibrium([0.3, 0.0, 0.8]) == (hcd.LP_STATUS_OPTIMAL, False)
    status, value = eq.computeEquilibriumRobustness([0, 0, 0.8])
    assert status == hcd.LP_STATUS_ERROR and math.isnan(value)  # PP: not implemented there either
    eq.setNewContacts(points, normals, 0.5, hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_LP)
    centre = eq.computeEquilibriumRobustness([0, 0, 0.8])
    off = eq.computeEquilibriumRobustness([0.08, 0.0, 0.8])
    out = eq.computeEquilibriumRobustness([0.3, 0.0, 0.8])
    assert centre[0] == off[0] == out[0] == hcd.LP_STATUS_OPTIMAL
    assert centre[1] > off[1] > 0.0 > out[1]
    # At the centre, by symmetry, every generator carries the same share
    # of the weight: b0 = m g / (sum of the generators' vertical parts).
    G, coefficient = hcd.gravito_inertial_generators(points, normals, 0.5)
    b0 = 54.0 * 9.81 / -G[2].sum()
    assert centre[1] == pytest.approx(b0 * coefficient, rel=1e-9)
    # Accelerating sideways costs robustness.
    assert eq.computeEquilibriumRobustness([0, 0, 0.8], [2.0, 0, 0])[1] < centre[1]
