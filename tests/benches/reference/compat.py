"""croc.compat against the reference implementation, through the same
planner code: one function per problem family, written against the
reference's Python API, run once with `hpp_bezier_com_traj` and
`hpp_centroidal_dynamics` and once with `croc.compat.bezier_com_traj` and
`croc.compat.centroidal_dynamics`, in one process, on the same random
problems.

Zero-step captures (`zeroStepCapturability`) and walking steps
(`computeCOMTraj`, three phases: both feet, one foot, both feet with the
other one moved) are drawn at random, with the reference's defaults
(`reduce_h_` = 1e-3, its acceleration bound) and a mix of flags, costs and
formulations. For each problem the script compares the verdicts and, when
both succeed, the free points, the CoM curves (largest distance at 50
times) and the reported costs; then it times every call on both sides
(process CPU time, the problems' objects built beforehand, alternating
rounds). It prints markdown; run_compat.sh wraps it into
tests/results/COMPAT.md. Exit status 2 if a verdict differs.

A measurement, not a test: CI does not install the reference.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import statistics
import sys
import time
import warnings
from collections import defaultdict

import numpy as np

with warnings.catch_warnings():
    # The reference's and ndcurves' boost.python converters register twice.
    warnings.simplefilter("ignore", RuntimeWarning)
    import ndcurves  # noqa: F401 (the reference's curves need it)
    import hpp_bezier_com_traj as ref_bct
    import hpp_centroidal_dynamics as ref_hcd

import croc.compat.bezier_com_traj as croc_bct
import croc.compat.centroidal_dynamics as croc_hcd

SIDES = {"reference": (ref_bct, ref_hcd), "croc.compat": (croc_bct, croc_hcd)}
SAMPLES = 50
ROUNDS = 5
FOOT = (0.2172, 0.138)  # length along x, width along y


# --- the problems, as a planner on the reference writes them ------------------


def corners(center, size=FOOT):
    """A flat rectangular foot's corners, (4, 3) rows."""
    hx, hy = size[0] / 2, size[1] / 2
    return np.array([center + [sx * hx, sy * hy, 0.0] for sx in (1, -1) for sy in (1, -1)])


def stance(hcd, name, feet, mu, mass):
    """An Equilibrium on the feet's corners (the reference's idiom)."""
    eq = hcd.Equilibrium(name, mass, 4)
    points = np.vstack([corners(f) for f in feet])
    normals = np.tile([0.0, 0.0, 1.0], (len(points), 1))
    assert eq.setNewContacts(points, normals, mu, hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP)
    return eq


def zero_step(bct, hcd, p):
    """(prepare, solve): the stance, then the capture."""
    eq = stance(hcd, "stance", p["feet"], p["mu"], p["mass"])

    def solve():
        return bct.zeroStepCapturability(eq, p["c0"], p["dc0"], np.zeros(3), False, p["T"], p["timeStep"])

    return solve


def zero_step_end_to_end(bct, hcd, p):
    eq = hcd.Equilibrium("stance", p["mass"], 4)
    points = np.vstack([corners(f) for f in p["feet"]])
    normals = np.tile([0.0, 0.0, 1.0], (len(points), 1))

    def run():
        eq.setNewContacts(points, normals, p["mu"], hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP)
        return bct.zeroStepCapturability(eq, p["c0"], p["dc0"], np.zeros(3), False, p["T"], p["timeStep"])

    return run


def walking_problem(bct, hcd, p):
    pd = bct.ProblemData()
    pd.c0_, pd.dc0_, pd.c1_ = p["c0"], p["dc0"], p["c1"]
    pd.constraints_.flag_ = p["flag"]
    pd.costFunction_ = p["cost"]
    if p["constrainAcceleration"]:
        pd.constraints_.constrainAcceleration_ = True
    for i, feet in enumerate(p["phases"]):
        contact = bct.ContactData(stance(hcd, f"phase{i}", feet, p["mu"], p["mass"]))
        if p["kinematics"] is not None:
            contact.setKinematicConstraints(*p["kinematics"](feet))
        pd.addContact(contact)
    return pd


def walking_step(bct, hcd, p):
    pd = walking_problem(bct, hcd, p)

    def solve():
        return bct.computeCOMTraj(pd, p["Ts"], p["timeStep"])

    return solve


def walking_step_end_to_end(bct, hcd, p):
    def run():
        return bct.computeCOMTraj(walking_problem(bct, hcd, p), p["Ts"], p["timeStep"])

    return run


def box_kinematics(half):
    """Kinematic rows keeping the CoM within a box over the feet's centre."""

    def rows(feet):
        centre = np.mean(feet, axis=0) + [0.0, 0.0, 0.8]
        K = np.vstack([np.eye(3), -np.eye(3)])
        k = np.concatenate([centre + half, -(centre - half)])
        return K, k

    return rows


# --- random draws -------------------------------------------------------------


def draw_zero_step(rng):
    feet = [np.array([0.0, 0.1, 0.0])]
    if rng.random() < 0.5:
        feet.append(np.array([rng.uniform(-0.2, 0.2), -0.1, 0.0]))
    centre = np.mean(feet, axis=0)
    c0 = centre + [rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), rng.uniform(0.7, 0.9)]
    dc0 = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-0.1, 0.1)])
    return {
        "feet": feet,
        "mu": float(rng.uniform(0.3, 0.9)),
        "mass": float(rng.uniform(30.0, 90.0)),
        "c0": c0,
        "dc0": dc0,
        "T": float(rng.uniform(0.4, 1.6)),
        # Half continuous (control points), half sampled.
        "timeStep": -1.0 if rng.random() < 0.5 else float(rng.choice([0.05, 0.1, 0.2])),
    }


def flag_sets(bct):
    F = bct.ConstraintFlag
    return {
        "c0 dc0 dc1 c1": F.INIT_POS | F.INIT_VEL | F.END_VEL | F.END_POS,
        "c0 dc0 ddc0 ddc1 dc1 c1": F.INIT_POS | F.INIT_VEL | F.INIT_ACC | F.END_ACC | F.END_VEL | F.END_POS,
        "c0 dc0 c1": F.INIT_POS | F.INIT_VEL | F.END_POS,
        "c0 dc0 dc1 (end free)": F.INIT_POS | F.INIT_VEL | F.END_VEL,
        "c0 dc0 ddc0 (end free)": F.INIT_POS | F.INIT_VEL | F.INIT_ACC,
        "c0 dc0 ddc0 c1": F.INIT_POS | F.INIT_VEL | F.INIT_ACC | F.END_POS,
        "c0 dc0 ddc0 dc1 c1": F.INIT_POS | F.INIT_VEL | F.INIT_ACC | F.END_VEL | F.END_POS,
    }


def draw_walking_step(rng):
    step = np.array([rng.uniform(0.05, 0.35), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.1)])
    left, right = np.array([0.0, 0.1, 0.0]), np.array([rng.uniform(-0.1, 0.1), -0.1, 0.0])
    moved = right + step
    c0 = (left + right) / 2 + [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.75, 0.85)]
    c1 = (left + moved) / 2 + [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.75, 0.85)]
    names = list(flag_sets(ref_bct))
    flag_name = names[rng.integers(len(names))]
    cost = "ACCELERATION" if rng.random() < 0.75 else "DISTANCE_TRAVELED"
    time_step = -1.0 if rng.random() < 0.6 else float(rng.choice([0.05, 0.1]))
    return {
        "phases": [[left, right], [left], [left, moved]],
        "mu": float(rng.uniform(0.3, 0.9)),
        "mass": float(rng.uniform(30.0, 90.0)),
        "c0": c0,
        "dc0": np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.0]),
        "c1": c1,
        "Ts": np.array([rng.uniform(0.2, 0.8) for _ in range(3)]),
        "timeStep": time_step,
        "flag_name": flag_name,
        "cost_name": cost,
        "constrainAcceleration": time_step > 0 and rng.random() < 0.5,
        "kinematics": box_kinematics(np.array([0.3, 0.25, 0.15])) if rng.random() < 0.3 else None,
    }


def resolve(p, bct):
    """The side's own enum values for a drawn walking step."""
    q = dict(p)
    q["flag"] = flag_sets(bct)[p["flag_name"]]
    q["cost"] = getattr(bct, p["cost_name"])
    return q


# --- comparison -----------------------------------------------------------------


def curve_distance(a, b, T):
    t = np.linspace(0.0, T, SAMPLES)
    return max(float(np.linalg.norm(np.asarray(a(s)).reshape(3) - np.asarray(b(s)).reshape(3))) for s in t)


def category(family, p):
    if family == "zero-step":
        return "zero-step, " + ("control points" if p["timeStep"] <= 0 else "sampled")
    both_ends = "dc1 c1" in p["flag_name"]
    if p["cost_name"] == "ACCELERATION" and both_ends:
        # The usual walking step: croc.compat's cost is croc's
        # `free_point`, centred on the reference's sampled optimum (no
        # other croc cost can be centred there). Its own row, to show it.
        return "walking step, acceleration cost, end position and velocity fixed"
    return "walking step, the reference's cost exactly"


def compare(families, rng, n):
    rows = []
    for family, draw, make in families:
        for _ in range(n):
            p = draw(rng)
            answers = {}
            for side, (bct, hcd) in SIDES.items():
                q = resolve(p, bct) if family == "walking step" else p
                answers[side] = make(bct, hcd, q)()
            ref, ours = answers["reference"], answers["croc.compat"]
            row = {"family": family, "category": category(family, p), "ref": ref.success, "croc": ours.success}
            if ref.success and ours.success:
                T = float(np.sum(p["Ts"])) if family == "walking step" else p["T"]
                row["x"] = float(np.linalg.norm(np.asarray(ref.x).reshape(-1)[:3] - ours.x))
                row["curve"] = curve_distance(ref.c_of_t, ours.c_of_t, T)
                row["cost"] = abs(ref.cost - ours.cost) / max(1.0, abs(ref.cost))
            rows.append(row)
    return rows


def cpu_per_call(make_pairs):
    """{label: (reference us, croc us)}: median over ROUNDS alternating
    rounds of the process CPU time per call, all problems of a family."""
    out = {}
    for label, calls in make_pairs.items():
        samples = {side: [] for side in SIDES}
        for r in range(ROUNDS):
            order = list(SIDES) if r % 2 == 0 else list(reversed(list(SIDES)))
            for side in order:
                fns = calls[side]
                start = time.process_time_ns()
                for fn in fns:
                    fn()
                samples[side].append((time.process_time_ns() - start) / len(fns) / 1000.0)
        out[label] = tuple(statistics.median(samples[s]) for s in SIDES)
    return out


def stance_agreement(rng, n):
    """Equilibrium itself, on n random stances (one or two feet, maybe
    raised, random friction) and a CoM near them: the cone's rows
    (getPolytopeInequalities: the largest distance from a normalised row
    of either to the nearest row of the other), static equilibrium
    (checkRobustEquilibrium) and the robustness LP (LP, LP2, DLP)."""
    cone, static, robust, robust_status = 0.0, 0, 0.0, 0
    algorithms = ("EQUILIBRIUM_ALGORITHM_LP", "EQUILIBRIUM_ALGORITHM_LP2", "EQUILIBRIUM_ALGORITHM_DLP")
    for _ in range(n):
        feet = [np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(0.0, 0.1)]) for _ in range(rng.integers(1, 3))]
        points = np.vstack([corners(f) for f in feet])
        normals = np.tile([0.0, 0.0, 1.0], (len(points), 1))
        mu = float(rng.uniform(0.3, 1.0))
        com = np.mean(feet, axis=0) + [rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), 0.8]
        acc = rng.uniform(-2.0, 2.0, 3)
        rows, verdicts = [], []
        for bct, hcd in SIDES.values():
            eq = hcd.Equilibrium("stance", 54.0, 4)
            eq.setNewContacts(points, normals, mu, hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP)
            H, h = eq.getPolytopeInequalities()
            H = np.asarray(H) / np.linalg.norm(H, axis=1, keepdims=True)
            rows.append(H)
            verdicts.append(eq.checkRobustEquilibrium(com)[1])
        d = np.linalg.norm(rows[0][:, None, :] - rows[1][None, :, :], axis=2)
        cone = max(cone, d.min(axis=0).max(), d.min(axis=1).max())
        static += verdicts[0] == verdicts[1]
        for alg in algorithms:
            values = []
            for bct, hcd in SIDES.values():
                eq = hcd.Equilibrium("stance", 54.0, 4)
                eq.setNewContacts(points, normals, mu, getattr(hcd.EquilibriumAlgorithm, alg))
                status, value = eq.computeEquilibriumRobustness(com, acc)
                values.append((int(status), value))
            if values[0][0] == values[1][0]:
                robust_status += 1
                if values[0][0] == 0:
                    robust = max(robust, abs(values[0][1] - values[1][1]) / max(1.0, abs(values[0][1])))
    return {"n": n, "cone": cone, "static": static, "robust": robust, "robust_status": robust_status, "lps": n * len(algorithms)}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--problems", type=int, default=300, help="random problems per family")
    parser.add_argument("--seed", type=int, default=36)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    families = [
        ("zero-step", draw_zero_step, zero_step),
        ("walking step", draw_walking_step, walking_step),
    ]
    rows = compare(families, rng, args.problems)
    stances = stance_agreement(rng, 100)

    # Timing: a fresh draw of the same families, each side's callables built
    # beforehand (solve only: stances and ProblemData ready; end to end:
    # setNewContacts, the ProblemData and the solve).
    rng = np.random.default_rng(args.seed + 1)
    timing_draws = {
        "zero-step": [draw_zero_step(rng) for _ in range(100)],
        "walking step": [draw_walking_step(rng) for _ in range(100)],
    }
    pairs = {}
    for family, solve_only, end_to_end in (
        ("zero-step", zero_step, zero_step_end_to_end),
        ("walking step", walking_step, walking_step_end_to_end),
    ):
        for mode, make in (("solve only", solve_only), ("end to end", end_to_end)):
            calls = {}
            for side, (bct, hcd) in SIDES.items():
                draws = timing_draws[family]
                if family == "walking step":
                    draws = [resolve(p, bct) for p in draws]
                calls[side] = [make(bct, hcd, p) for p in draws]
            pairs[f"{family}, {mode}"] = calls
    times = cpu_per_call(pairs)

    names = ["hpp-bezier-com-traj", "hpp-centroidal-dynamics", "ndcurves", "croc-centroidal", "numpy"]
    print("Installed: " + ", ".join(f"{n} {importlib.metadata.version(n)}" for n in names) + ".")
    print()
    print("## Agreement")
    print()
    print(
        f"{args.problems} random problems per family (seed {args.seed}), each solved by the same "
        "planner code with the reference's modules and with croc.compat's. Distances in metres: "
        "between the free points `x`, and the largest between the CoM curves `c_of_t` at "
        f"{SAMPLES} times; cost: the largest relative difference of the reported `cost` "
        "(relative to max(1, |cost|))."
    )
    print()
    print(
        "| problems | count | verdicts agree | both feasible | max \\|x\\| difference "
        "| median | max curve distance | max cost difference |"
    )
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    groups = defaultdict(list)
    for r in rows:
        groups[r["category"]].append(r)
    disagree = 0
    for name, rs in groups.items():
        agree = sum(r["ref"] == r["croc"] for r in rs)
        disagree += len(rs) - agree
        both = [r for r in rs if "x" in r]
        if both:
            xs = [r["x"] for r in both]
            stats = (
                f"{max(xs):.1e} | {statistics.median(xs):.1e} | {max(r['curve'] for r in both):.1e} "
                f"| {max(r['cost'] for r in both):.1e}"
            )
        else:
            stats = " | | |"
        print(f"| {name} | {len(rs)} | {agree}/{len(rs)} | {len(both)} | {stats} |")
    print()
    for family in ("zero-step", "walking step"):
        rs = [r for r in rows if r["family"] == family]
        feasible = sum(r["ref"] for r in rs)
        print(f"- {family}: {feasible}/{len(rs)} feasible for the reference.")
    print()
    print("## Equilibrium")
    print()
    print(
        f"{stances['n']} random stances (one or two feet, maybe raised, random friction), a CoM "
        "near them and a random acceleration: the cones' rows (`getPolytopeInequalities`, the "
        f"largest distance from a normalised row of either to the nearest row of the other): "
        f"{stances['cone']:.1e}; static equilibrium (`checkRobustEquilibrium`) the same on "
        f"{stances['static']}/{stances['n']}; the robustness LP (`computeEquilibriumRobustness` "
        f"with LP, LP2 and DLP) the same status on {stances['robust_status']}/{stances['lps']}, "
        f"values within {stances['robust']:.1e} (relative to max(1, |value|); the reference "
        "solves it with qpOASES)."
    )
    print()
    print("## CPU per call")
    print()
    print(
        f"Process CPU time per call, median over {ROUNDS} alternating rounds over 100 problems per "
        "family. *Solve only*: `zeroStepCapturability` on a ready `Equilibrium`, `computeCOMTraj` "
        "on a ready `ProblemData`. *End to end*: `setNewContacts` for every phase (the walking step: "
        "a new `ProblemData` and `ContactData`s too) and the solve."
    )
    print()
    print("| calls | reference µs | croc.compat µs | reference / croc.compat |")
    print("| --- | ---: | ---: | ---: |")
    for label, (ref_us, croc_us) in times.items():
        print(f"| {label} | {ref_us:.1f} | {croc_us:.1f} | {ref_us / croc_us:.1f}x |")
    print()
    print(NOTES)
    disagree += stances["n"] - stances["static"] + stances["lps"] - stances["robust_status"]
    if disagree:
        print()
        print(f"**{disagree} verdicts differ.**")
        return 2
    return 0


NOTES = """\
Reading the tables:

- Both sides keep the reference's defaults: cone rows tightened by
  `reduce_h_` = 1e-3 (croc.compat tightens its explicit cone rows the same
  way) and, in the continuous formulation, the bound of 10 on the
  acceleration's control points, which the reference forms in the curve's
  normalised time (10 / T^2 m/s^2: croc.compat gives croc that bound).
- The reference's costs (its acceleration cost, a sum of |ddc|^2 over
  samples, and its distance) are isotropic quadratics in the free point:
  croc.compat gives croc `cost = { free_point = y* }` (`|y - y*|^2`) on
  the same centre, so both minimise the distance to one point over one
  feasible set. The last row is the usual walking step (end position and
  velocity fixed), where no other croc cost can be centred there (before
  croc had `free_point`, its curves differed from the reference's by up to
  5.3 mm on that row).
- The reported cost is the reference's QP objective (without its constant),
  recomputed by croc.compat from croc's free point.
- The cones have the same rows but for a few stances with raised feet,
  where one row differs by up to about 5e-5 (the reference's cdd runs in
  floating point; croc's facets were checked against cdd in exact
  arithmetic on its fixtures, docs/MATH.md section 3): no verdict above
  changes with it."""


if __name__ == "__main__":
    sys.exit(main())
