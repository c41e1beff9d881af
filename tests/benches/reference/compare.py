"""croc-py against the reference implementation, hpp-bezier-com-traj, in one
process: the same problems, read from croc's shipped scenarios, solved by
both libraries as a user installs and calls them.

For each case it checks that both libraries reach the same verdict (and
compares their costs and curves when both are feasible), then times, in
alternating rounds, (i) the solve alone, with the contact wrench cones
already computed, and (ii) the whole solve from the contacts. It prints
markdown; run.sh provisions the venv and wraps the output into
tests/results/REFERENCE.md. Exit status 2 if a verdict differs.

The translation to the reference's API: every rectangular foot becomes its
four corners, placed as croc places them (croc-kernel/src/cone/contact.rs);
the reference builds the same four-sided pyramids on them (both follow the
tangent convention of docs/MATH.md section 3), so the cones are equal,
which the agreement table checks row by row.
"""

import copy
import gc
import importlib.metadata
import statistics
import sys
import time
import tomllib
import warnings
from pathlib import Path

import numpy as np

import croc

# The reference's curves are ndcurves objects: without this import its
# results' `c_of_t` has no Python class. Importing both registers some
# boost.python converters twice, which they warn about (harmlessly).
with warnings.catch_warnings():
    warnings.simplefilter("ignore", RuntimeWarning)
    import ndcurves  # noqa: F401
    import hpp_bezier_com_traj as bct
    import hpp_centroidal_dynamics as hcd

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "croc-cli" / "scenarios"

# Timing: ROUNDS rounds; in each, every (case, side) runs a batch of calls
# lasting about BATCH_NS, sides alternating which goes first; the figure is
# the median over the rounds of the time per call.
ROUNDS = 15
BATCH_NS = 10_000_000
SAMPLES = 50  # times at which the two curves are compared

# hpp-centroidal-dynamics fixes gravity; a scenario with another cannot be
# translated.
REFERENCE_GRAVITY = [0.0, 0.0, -9.81]

# (Not the jerks: the Python ProblemData has no j0_, j1_ to set them.)
FLAGS = {
    "init_pos": bct.INIT_POS,
    "init_vel": bct.INIT_VEL,
    "init_acc": bct.INIT_ACC,
    "end_pos": bct.END_POS,
    "end_vel": bct.END_VEL,
    "end_acc": bct.END_ACC,
}


class Untranslatable(ValueError):
    """A scenario feature the reference's API has no counterpart for."""


# --- geometry, as croc computes it -----------------------------------------


def unit(v):
    """v normalised: croc takes a normal at any length, the reference wants
    it within 1e-4 of unit length."""
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def tangents(n):
    """croc's (and the reference's) friction tangents of a unit normal:
    t1 = n x e_y, or n x e_x when n is along e_y; t2 = n x t1. On flat
    ground they are -x and -y: a rectangle's length runs along x."""
    t1 = np.cross(n, [0.0, 1.0, 0.0])
    if np.linalg.norm(t1) <= 1e-5:
        t1 = np.cross(n, [1.0, 0.0, 0.0])
    t1 = unit(t1)
    return t1, unit(np.cross(n, t1))


def contact_points(contacts):
    """A phase's contacts as (positions (k x 3), unit normals (k x 3), mu),
    rectangles as their four corners in croc's order."""
    positions, normals, mus = [], [], set()
    for c in contacts:
        mus.add(c["mu"])
        if "rectangle" in c:
            r = c["rectangle"]
            if "normal" not in r:
                raise Untranslatable("a rectangle given by a rotation")
            n = unit(r["normal"])
            t1, t2 = tangents(n)
            hx, hy = t1 * r["length"] / 2, t2 * r["width"] / 2
            for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
                positions.append(np.asarray(r["center"]) + sx * hx + sy * hy)
                normals.append(n)
        else:
            for p in c.get("points", [c.get("point")]):
                positions.append(np.asarray(p, dtype=float))
                normals.append(unit(c["normal"]))
    # Equilibrium.setNewContacts takes one friction coefficient per stance.
    if len(mus) != 1:
        raise Untranslatable("contacts of one phase with different mu")
    return np.array(positions), np.array(normals), mus.pop()


# --- the scenario, for both sides ------------------------------------------


class Case:
    """One shipped scenario, restricted to one duration candidate: the dict
    croc reads, and what the reference needs (contact points per phase,
    kinematics, boundary states)."""

    def __init__(self, name, file, durations, croc_changes=None):
        """croc_changes: {table: {key: value}} applied to croc's copy of the
        scenario only (the reference's side is read from the file)."""
        self.name = name
        with open(SCENARIOS / file, "rb") as f:
            d = tomllib.load(f)
        # croc searches the listed candidates; the reference takes one
        # duration vector: give croc just that one.
        d["problem"]["durations"] = [durations]
        self.scenario = copy.deepcopy(d)
        for table, values in (croc_changes or {}).items():
            self.scenario[table] = {**self.scenario.get(table, {}), **values}
        self.durations = np.array(durations, dtype=float)
        problem = d["problem"]
        self.kind = problem["kind"]
        self.mass = d["robot"]["mass"]

        if d["robot"].get("gravity", REFERENCE_GRAVITY) != REFERENCE_GRAVITY:
            raise Untranslatable("gravity other than [0, 0, -9.81]")
        if problem.get("formulation", "continuous") != "continuous":
            raise Untranslatable("a formulation other than the plain continuous one")
        if problem.get("margin", 0.0) != 0.0:
            # The reference's closest knob, reduce_h_, is not in metres.
            raise Untranslatable("a margin")
        if "region" in problem or "max_velocity" in problem:
            raise Untranslatable("a CoM box or a velocity bound")
        self.max_acceleration = problem.get("max_acceleration")

        self.stances = [contact_points(p["contacts"]) for p in d["phase"]]
        self.kinematics = [
            (np.array(p["kinematics"]["A"], float), np.array(p["kinematics"]["b"], float))
            if "kinematics" in p
            else None
            for p in d["phase"]
        ]
        init, goal = d.get("init", {}), d.get("goal", {})
        zero = [0.0, 0.0, 0.0]
        self.c0 = np.array(init.get("c", zero), float)
        self.dc0 = np.array(init.get("dc", zero), float)
        self.ddc0 = np.array(init.get("ddc", zero), float)
        self.c1 = np.array(goal.get("c", zero), float)
        self.dc1 = np.array(goal.get("dc", zero), float)
        self.ddc1 = np.array(goal.get("ddc", zero), float)
        self.flags = 0
        for name in problem["constraints"]:
            if name not in FLAGS:
                raise Untranslatable(f"the constraint {name}")
            self.flags |= FLAGS[name]

        if self.kind == "zero_step":
            # zeroStepCapturability takes no cost and no kinematics: it
            # minimises |y - c0| over its own curve (see the report's notes).
            if any(k is not None for k in self.kinematics):
                raise Untranslatable("kinematics in a 0-step case")
        elif self.kind == "transition":
            if problem.get("cost", "acceleration") != "acceleration":
                raise Untranslatable("a cost other than the acceleration")
        else:
            raise Untranslatable(f"a {self.kind} problem")

    # The reference: Equilibrium objects hold a stance's cone (cdd's double
    # description, computed by setNewContacts); ProblemData holds the rest.

    def equilibria(self):
        return [
            hcd.Equilibrium(f"phase{i}", self.mass, 4) for i in range(len(self.stances))
        ]

    def set_contacts(self, equilibria):
        for eq, (positions, normals, mu) in zip(equilibria, self.stances):
            if not eq.setNewContacts(
                positions, normals, mu, hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP
            ):
                raise RuntimeError(f"{self.name}: the reference's cone failed")

    def problem_data(self, equilibria, library_defaults=False):
        """library_defaults: keep the reference's default tightening and
        acceleration bound instead of the scenario's (none of either)."""
        pd = bct.ProblemData()
        pd.c0_, pd.dc0_, pd.ddc0_ = self.c0, self.dc0, self.ddc0
        pd.c1_, pd.dc1_, pd.ddc1_ = self.c1, self.dc1, self.ddc1
        pd.costFunction_ = bct.ACCELERATION
        constraints = pd.constraints_  # a reference into pd
        constraints.flag_ = self.flags
        if not library_defaults:
            # By default the reference tightens every cone row by 1e-3 (in
            # its own units, not metres); the scenarios ask for no margin.
            constraints.reduce_h_ = 0.0
            # Its continuous formulation always bounds the acceleration's
            # control points, whatever constrainAcceleration_ says, and
            # forms them in the curve's normalised time (d2c/ds2, s = t /
            # T): its bound is maxAcceleration_ / T^2 in m/s^2 (10 / T^2
            # by default; croc.compat found it, tests/results/COMPAT.md).
            # A scenario's bound in m/s^2 is therefore handed over times
            # T^2; without one, one no curve here comes near (croc's own
            # input ceiling).
            T2 = float(self.durations.sum()) ** 2
            constraints.maxAcceleration_ = self.max_acceleration * T2 if self.max_acceleration else 1e4
        for eq, kin in zip(equilibria, self.kinematics):
            contact = bct.ContactData(eq)
            if kin is not None:
                contact.setKinematicConstraints(*kin)
            # addContact stores a copy, of the Equilibrium too, which the
            # reference never frees: the end-to-end loop grows the process
            # by some 15 KB per contact phase and call (setNewContacts
            # about as much again): a run ends near 200 MB resident.
            pd.addContact(contact)
        return pd

    def reference_solver(self, equilibria, library_defaults=False):
        """The reference's solve, cones already computed: a callable."""
        if self.kind == "zero_step":
            (eq,) = equilibria
            # No angular momentum (l0 = 0); timeStep -1: its control points.
            args = (eq, self.c0, self.dc0, np.zeros(3), False, float(self.durations[0]), -1.0)
            return lambda: bct.zeroStepCapturability(*args)
        pd = self.problem_data(equilibria, library_defaults)
        # timeStep -1: the continuous formulation.
        return lambda: bct.computeCOMTraj(pd, self.durations, -1.0)

    def reference_end_to_end(self, equilibria):
        """From the contact points: every stance's cone, the problem, the
        solve. The Equilibrium objects are made once and reused, as a
        planner would."""

        def run():
            self.set_contacts(equilibria)
            return self.reference_solver(equilibria)()

        return run


# --- agreement ------------------------------------------------------------


def acceleration_integral(ddc, duration):
    """integral of |ddc|^2 over [0, duration]: Gauss-Legendre with 8 nodes,
    exact for polynomials of degree <= 15 (the curves here have degree
    <= 6, so |ddc|^2 degree <= 8)."""
    x, w = np.polynomial.legendre.leggauss(8)
    t = (x + 1) * duration / 2
    a = np.array([ddc(ti) for ti in t]).reshape(len(t), 3)
    return float(np.sum(w * np.sum(a * a, axis=1)) * duration / 2)


def cone_mismatch(case, equilibria):
    """How far apart the two libraries' cones are: the largest distance from
    a normalised row of either to the nearest row of the other, over the
    phases (0 when the facets are the same; right-hand sides, all 0 for
    contact points, included), and the row counts. The reference's rows
    bound the gravito-inertial wrench, the opposite of croc's contact
    wrench, hence the sign."""
    worst, counts = 0.0, []
    for eq, phase in zip(equilibria, case.scenario["phase"]):
        h_ref, rhs_ref = eq.getPolytopeInequalities()
        h_ref = -np.asarray(h_ref)
        h_ref /= np.linalg.norm(h_ref, axis=1, keepdims=True)
        h_croc, rhs_croc, _ = croc.cone(phase["contacts"])
        d = np.linalg.norm(h_ref[:, None, :] - h_croc[None, :, :], axis=2)
        worst = max(
            worst,
            d.min(axis=0).max(),
            d.min(axis=1).max(),
            np.abs(rhs_ref).max(),
            np.abs(rhs_croc).max(),
        )
        counts.append(f"{len(h_ref)}/{len(h_croc)}")
    return worst, counts


def agreement(case):
    equilibria = case.equilibria()
    case.set_contacts(equilibria)
    ref = case.reference_solver(equilibria)()
    sol = croc.solve(croc.Scenario.from_dict(case.scenario))
    row = {
        "case": case.name,
        "reference": "feasible" if ref.success else "infeasible",
        "croc": sol.status,
        "agree": ref.success == sol.feasible,
        "cones": cone_mismatch(case, equilibria),
    }
    if ref.success and sol.feasible:
        curve = ref.c_of_t
        duration = float(case.durations.sum())
        if abs(curve.max() - duration) > 1e-12 or abs(sol.duration - duration) > 1e-12:
            raise RuntimeError(f"{case.name}: the curves do not span the durations")
        t = np.linspace(0.0, duration, SAMPLES)
        c_ref = np.array([curve(ti) for ti in t]).reshape(SAMPLES, 3)
        row["distance"] = float(np.linalg.norm(c_ref - sol.curve(t), axis=1).max())
        row["ref_cost"] = ref.cost
        row["croc_cost"] = sol.cost
        row["ref_integral"] = acceleration_integral(lambda s: curve.derivate(s, 2), duration)
        row["croc_integral"] = acceleration_integral(sol.ddcurve, duration)
    if case.kind == "transition":
        # What a user who keeps the reference's defaults gets instead.
        default = case.reference_solver(equilibria, library_defaults=True)()
        row["defaults"] = "feasible" if default.success else "infeasible"
        if default.success and ref.success:
            row["defaults"] += f", y moves {np.linalg.norm(default.x - ref.x):.1e} m"
    return row


# --- timing ---------------------------------------------------------------


def per_call_ns(fn, calls):
    start = time.perf_counter_ns()
    for _ in range(calls):
        fn()
    return (time.perf_counter_ns() - start) / calls


def calls_for(fn):
    """Calls in a batch of about BATCH_NS (after a warm-up call)."""
    fn()
    once = per_call_ns(fn, 3)
    return max(1, int(BATCH_NS / max(once, 1.0)))


def timings(sides):
    """sides: {label: (reference fn, croc fn)}. Median ns per call over
    ROUNDS alternating rounds, as {label: (reference, croc)}."""
    calls = {k: (calls_for(r), calls_for(c)) for k, (r, c) in sides.items()}
    samples = {k: ([], []) for k in sides}
    gc.collect()
    gc.disable()  # as timeit does: a collection would land in one batch
    try:
        for round_ in range(ROUNDS):
            for k, fns in sides.items():
                order = (0, 1) if round_ % 2 == 0 else (1, 0)
                for side in order:
                    samples[k][side].append(per_call_ns(fns[side], calls[k][side]))
            gc.collect()
    finally:
        gc.enable()
    return {k: tuple(statistics.median(s) for s in v) for k, v in samples.items()}


# --- report ---------------------------------------------------------------


def cases():
    step = [0.6, 0.6, 0.6]
    return [
        Case("walking step", "walking_step.toml", step),
        Case("25-degree platform step", "inclined_platform.toml", step),
        Case("zero-step capture", "zero_step_capturable.toml", [1.0]),
        # The reference's own 0-step problem, written for croc: its curve is
        # the cubic c0, c0 + T dc0 / 3, y, y (at rest at the end, the
        # acceleration free: croc's `end_vel` alone, where croc's zero_step
        # also stops the acceleration), its wrench elevated by one degree
        # (five control points), its cost |y - c0| (croc's `distance`,
        # squared).
        Case(
            "zero-step, the reference's curve",
            "zero_step_capturable.toml",
            [1.0],
            croc_changes={
                "problem": {
                    "kind": "transition",
                    "constraints": ["init_pos", "init_vel", "end_vel"],
                    "cost": "distance",
                    "formulation": {"continuous": {"elevation": 1}},
                },
                "goal": {"dc": [0.0, 0.0, 0.0]},
            },
        ),
    ]


def us(ns):
    return f"{ns / 1000:.1f}"


def versions():
    names = ["hpp-bezier-com-traj", "hpp-centroidal-dynamics", "cmeel-cddlib", "croc-centroidal", "numpy"]
    return ", ".join(f"{n} {importlib.metadata.version(n)}" for n in names)


def main():
    all_cases = cases()
    rows = [agreement(c) for c in all_cases]

    sides = {}
    for case in all_cases:
        solved = croc.Scenario.from_dict(case.scenario)
        croc.solve(solved)  # computes and caches its cones
        eqs = case.equilibria()
        case.set_contacts(eqs)
        sides[(case.name, "solve only, cones computed")] = (
            case.reference_solver(eqs),
            lambda s=solved: croc.solve(s),
        )
        sides[(case.name, "end to end from contacts")] = (
            case.reference_end_to_end(case.equilibria()),
            lambda d=case.scenario: croc.solve(croc.Scenario.from_dict(d)),
        )
    times = timings(sides)

    print(f"Installed: {versions()}.")
    print()
    print("## Times")
    print()
    print(
        f"Median over {ROUNDS} alternating rounds of the time per call (batches of about "
        f"{BATCH_NS / 1e6:.0f} ms per side), in µs. *Solve only*: the reference's "
        "`computeCOMTraj` on a prebuilt `ProblemData` (the 0-step: "
        "`zeroStepCapturability` on a prebuilt `Equilibrium`), croc's `croc.solve` "
        "on a `Scenario` already solved once (its cones cached). *End to end*: the reference's `setNewContacts` for every phase "
        "(cdd), a new `ProblemData` and the solve, from corner arrays computed "
        "beforehand; croc's `Scenario.from_dict` and `croc.solve`, from the scenario's "
        "rectangles."
    )
    print()
    print("| case | reference µs | croc µs | reference / croc |")
    print("| --- | ---: | ---: | ---: |")
    for (name, mode), (ref_ns, croc_ns) in times.items():
        print(f"| {name}, {mode} | {us(ref_ns)} | {us(croc_ns)} | {ref_ns / croc_ns:.1f}x |")
    print()
    print("## Agreement")
    print()
    print(
        "Verdicts; cone rows (reference/croc per phase) and the largest distance from a "
        "normalised row of either cone to the nearest row of the other; when both are "
        f"feasible, the largest distance between the CoM curves at {SAMPLES} times, each "
        "curve's integral of |ddc|² (m²/s³, by exact quadrature) and the cost each "
        "library reports; for the transitions, the reference's answer with its own "
        "defaults (`reduce_h_` = 1e-3, `maxAcceleration_` = 10) instead of the "
        "scenario's (no margin, no bound)."
    )
    print()
    print(
        "| case | reference | croc | cone rows | cone distance | max curve distance (m) "
        "| ∫\\|ddc\\|² reference | ∫\\|ddc\\|² croc | reported cost reference "
        "| reported cost croc | reference with its defaults |"
    )
    print("| --- | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
    for r in rows:
        verdicts = f"{r['reference']} | {r['croc']}"
        if not r["agree"]:
            verdicts = f"**{r['reference']}** | **{r['croc']}**"
        worst, counts = r["cones"]
        line = f"| {r['case']} | {verdicts} | {', '.join(counts)} | {worst:.1e} |"
        if "distance" in r:
            line += (
                f" {r['distance']:.1e} | {r['ref_integral']:.6f} | {r['croc_integral']:.6f}"
                f" | {r['ref_cost']:.6g} | {r['croc_cost']:.6g} |"
            )
        else:
            line += " | | | | |"
        line += f" {r.get('defaults', '')} |"
        print(line)
    print()
    print(NOTES)
    disagree = [r["case"] for r in rows if not r["agree"]]
    if disagree:
        print()
        print(f"**The verdicts differ on: {', '.join(disagree)}.**")
        print(f"verdicts differ on: {', '.join(disagree)}", file=sys.stderr)
        return 2
    return 0


NOTES = """\
Reading the agreement table:

- The reference's acceleration cost is a sum of |ddc|^2 over 7 samples
  per phase, and the cost it reports is its QP's objective without the
  constant term, hence negative; croc's is the exact integral. The
  free point `y` enters every control point by a scalar factor, so both
  are isotropic quadratics in `y`; for these rest-to-rest steps on equal
  phases both are centred on the midpoint of c0 and c1 (the samples are
  symmetric about T/2), so both answers are the point of the feasible set
  nearest that midpoint: the curves agree to rounding, and so do the
  integrals. On unequal phases the two minimisers part slightly, croc's
  integral being the lower.
- The shipped 0-step problem is not the reference's: croc's `zero_step`
  stops with zero velocity *and* acceleration (a quartic, acceleration
  cost); `zeroStepCapturability` stops with zero velocity only (a cubic,
  minimising |y - c0|). The verdicts are compared on the shipped problem;
  the last row gives croc the reference's problem, to show the curves then
  agree as well.
- Run on a shared machine, the times move from run to run; the ratios,
  measured in alternating rounds under one load, move less."""


if __name__ == "__main__":
    sys.exit(main())
