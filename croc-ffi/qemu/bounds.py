"""The worst-case bounds of the C ABI's entry points (croc-ffi/qemu/bounds):
fitted to measured calls, checked against others, evaluated for a build.

    python3 croc-ffi/qemu/bounds.py check MACHINE RUN
        every call of RUN's random stances within its bound (exit 1 if
        not), and a table of what they cost; MACHINE is m4 or m7
    python3 croc-ffi/qemu/bounds.py worst MACHINE [--rows N] [--rays N]
            [--points N] [--phases N] [--iterations N] [--candidates N]
        each entry point's bound for a build's capacities and settings
        (by default the default build's, its 768 rays cut to the 512 the
        bounds hold for, 200 iterations and CROC_MAX_CANDIDATES, 32)
    python3 croc-ffi/qemu/bounds.py fit M4_RUN M7_RUN > croc-ffi/qemu/bounds
        the constants again (numpy and scipy: fit-requirements.txt;
        `bash croc-ffi/qemu/run.sh --fit` runs it on the fit seed)

A RUN is the output of the QEMU image (croc-ffi/qemu/src/stances.rs): its
`work` lines give, for every call on a random stance, what the call's bound
reads and what it cost (instructions, stack). The bounds, each a sum of
terms that follow the loops of the code:

    cone(P, rho)  = base + points P + generator_rays G rho + generator_rays2 G rho^2
    solve(n, k, m) = base + rows n + row_iterations n k + iterations k + phases m
    croc_solve_* from contacts = contacts.base + sum over phases of cone + solve(n, k)
    croc_solve_best_* = best.base + sum of cones + sum over candidates of solve
                        + the largest solve (the winner solved again)

P: a phase's contact points (a rectangle has 4), G = 4 P its generators
(the double description inserts at most G); rho: the rays it held at most
(at most CROC_MAX_RAYS; 0 for the closed form); n: the rows (at most
CROC_MAX_ROWS); k: the active-set iterations (at most max_iterations);
m: the phases (at most CROC_MAX_PHASES; each phase's curve is cut from the
whole one, work that does not grow with its rows).
Each coefficient is at least zero: the shape fitted to the calls that were
not refused (non-negative least squares on the relative error, so that a
coefficient follows how the cost grows with its term, which is what a
worst case extrapolates), then scaled as one until the sum lies above every
call, refused ones too, and raised by HEADROOM. The check is on another
seed's stances: ones the constants have not seen.
"""

import argparse
import collections
import math
import sys

# The rays the double description's incidence rows index (64 x 8 words):
# the bounds do not hold past them.
INDEXED_RAYS = 512
# Above the fit, for stances it has not seen.
HEADROOM = 1.25
# Above the deepest stack measured (the frames are fixed; which of them a
# call goes through depends on its input).
STACK_HEADROOM = 1.05

TERMS = {
    "cone": {
        "base": lambda w: 1,
        "points": lambda w: w["points"],
        "generator_rays": lambda w: 4 * w["points"] * w["rays"],
        "generator_rays2": lambda w: 4 * w["points"] * w["rays"] ** 2,
    },
    "solve": {
        "base": lambda w: 1,
        "rows": lambda w: w["rows"],
        "row_iterations": lambda w: w["rows"] * w["iterations"],
        "iterations": lambda w: w["iterations"],
        "phases": lambda w: w["phases"],
    },
    "contacts": {"base": lambda w: 1},
    "best": {"base": lambda w: 1},
}

# The `work` lines' entry points: which bound each is checked against, and
# the table's names.
ENTRIES = {
    "cone": ("cone", "`croc_cone_*`"),
    "solve_rows": ("solve", "`croc_solve_*` from cone rows"),
    "solve_contacts": ("contacts", "`croc_solve_*` from contacts"),
    "solve_best": ("best", "`croc_solve_best_*` from contacts, 3 candidates"),
    "solve_first": ("best", "`croc_solve_first_feasible_*`, the same"),
}


def read_run(path):
    """The `work` lines of a run, in order: (entry, fields)."""
    calls = []
    for line in open(path):
        if line.startswith("work "):
            words = line.split()
            calls.append((words[1], {k: int(v) for k, v in (w.split("=") for w in words[2:])}))
    if not calls:
        sys.exit(f"{path}: no work lines")
    return calls


def read_bounds(path, machine):
    """The constants of `machine`: {bound: ({term: coefficient}, stack)}."""
    bounds = {}
    for line in open(path):
        words = line.split()
        if not words or words[0].startswith("#") or words[0] != machine:
            continue
        fields = dict(w.split("=") for w in words[2:])
        stack = int(fields.pop("stack"))
        unknown = set(fields) - set(TERMS[words[1]])
        if unknown:
            sys.exit(f"{path}: {machine} {words[1]}: unknown terms {sorted(unknown)}")
        bounds[words[1]] = ({n: float(c) for n, c in fields.items()}, stack)
    if set(bounds) != set(TERMS):
        sys.exit(f"{path}: {machine} has bounds {sorted(bounds)}, not {sorted(TERMS)}")
    return bounds


def value(coefficients, bound, w):
    return sum(c * TERMS[bound][n](w) for n, c in coefficients.items())


def bounded(calls, bounds):
    """Each call with its instruction bound: a cone's, a solve's, and the
    composite ones of the solves from contacts (their stance's cones, read
    from the calls before them)."""
    cones = collections.defaultdict(float)
    solves = collections.defaultdict(list)
    for entry, w in calls:
        stance = w["stance"]
        coefficients = bounds[ENTRIES[entry][0]][0]
        if entry == "cone":
            b = value(coefficients, "cone", w)
            cones[stance] += b
        elif entry == "solve_rows":
            b = value(coefficients, "solve", w)
        elif entry == "solve_contacts":
            s = value(bounds["solve"][0], "solve", w)
            solves[stance].append(s)
            b = value(coefficients, "contacts", w) + cones[stance] + s
        else:
            s = solves[stance]
            if len(s) != w["candidates"] or stance not in cones:
                sys.exit(f"{entry} of stance {stance}: {len(s)} solves of its candidates"
                         f" and {'some' if stance in cones else 'no'} cones before it")
            b = value(coefficients, "best", w) + cones[stance] + sum(s) + max(s)
        if entry == "solve_contacts" and stance not in cones:
            sys.exit(f"{entry} of stance {stance}: no cone before it")
        yield entry, w, b


def spread(values, form):
    v = sorted(values)
    return " / ".join(form.format(x) for x in (v[0], v[(len(v) - 1) // 2], v[-1]))


def check(machine, bounds_path, run_path):
    bounds = read_bounds(bounds_path, machine)
    rows = collections.defaultdict(list)
    over = 0
    for entry, w, b in bounded(read_run(run_path), bounds):
        if w.get("rays", 0) > INDEXED_RAYS:
            over += 1
            print(f"outside the bounds: {entry} stance {w['stance']} held {w['rays']} rays"
                  f" (the bounds hold up to {INDEXED_RAYS})")
        stack = bounds[ENTRIES[entry][0]][1]
        if w["instructions"] > b or w["stack"] > stack:
            over += 1
            print(
                f"over its bound: {entry} stance {w['stance']}: {w['instructions']} instructions"
                f" (bound {b:.0f}), stack {w['stack']} (bound {stack})"
            )
        rows[entry].append((w, b))
    print(f"| {machine}: entry point | calls (refused) | instructions (min / median / max) | stack, bytes | bound / measured |")
    print("|---|---:|---:|---:|---:|")
    for entry, (_, name) in ENTRIES.items():
        calls = rows.get(entry)
        if not calls:
            sys.exit(f"no {entry} call in {run_path}")
        refused = sum(1 for w, _ in calls if w["error"] != 0)
        print(
            f"| {name} | {len(calls)} ({refused}) | {spread([w['instructions'] for w, _ in calls], '{:,}')}"
            f" | {spread([w['stack'] for w, _ in calls], '{:,}')}"
            f" | {spread([b / max(w['instructions'], 1) for w, b in calls], '{:.2f}')} |"
        )
    if over:
        sys.exit(f"{over} calls over their bounds")


def worst(machine, bounds_path, rows, rays, points, phases, iterations, candidates):
    """Each entry point's bound with every count at its cap."""
    if rays > INDEXED_RAYS:
        sys.exit(f"--rays {rays}: the bounds hold up to {INDEXED_RAYS} rays (the double"
                 " description's incidence rows; past them, pairs are found by a pass over"
                 " every ray, which no measured stance reached)")
    bounds = read_bounds(bounds_path, machine)
    cone = value(bounds["cone"][0], "cone", {"points": points, "rays": rays})
    solve = value(bounds["solve"][0], "solve", {"rows": rows, "iterations": iterations, "phases": phases})
    contacts = value(bounds["contacts"][0], "contacts", {}) + phases * cone + solve
    best = value(bounds["best"][0], "best", {}) + phases * cone + (candidates + 1) * solve
    print(f"{machine}: {rows} rows, {rays} rays, {points} points a phase, {phases} phases,"
          f" {iterations} iterations, {candidates} candidates")
    for name, b, stack in [
        ("croc_cone_*", cone, bounds["cone"][1]),
        ("croc_solve_* from cone rows", solve, bounds["solve"][1]),
        ("croc_solve_* from contacts", contacts, bounds["contacts"][1]),
        ("croc_solve_best_* from contacts", best, bounds["best"][1]),
    ]:
        print(f"  {name}: {b:,.0f} instructions, {stack:,} bytes of stack")


def fit(m4_run, m7_run):
    import numpy as np
    from scipy.optimize import nnls

    def round_up(x):
        """x raised to three significant digits."""
        if x <= 0:
            return 0
        scale = 10.0 ** (2 - int(math.floor(math.log10(x))))
        v = math.ceil(x * scale) / scale
        return int(v) if v >= 100 else v

    def envelope(calls, terms):
        def matrix(calls):
            a = np.array([[f(w) for f in terms.values()] for w in calls], float)
            return a, np.array([max(w["instructions"], 1) for w in calls], float)

        # The shape from the calls that did their work (a refused call
        # stops early: it says nothing of how the work grows); the scale
        # from all.
        a, y = matrix([w for w in calls if w["error"] == 0])
        shape, _ = nnls(a / y[:, None], np.ones(len(y)))
        a, y = matrix(calls)
        fitted = a @ shape
        if (fitted <= 0).any():
            sys.exit("the fitted shape is zero on some calls: no bound scales above them")
        scale = (y / fitted).max()
        return {n: round_up(c * scale * HEADROOM) for n, c in zip(terms, shape)}

    def stack(calls):
        return int(math.ceil(max(w["stack"] for w in calls) * STACK_HEADROOM / 8) * 8)

    print(
        "# Worst-case bounds of the C ABI's entry points, per machine: QEMU's\n"
        "# Cortex-M4F in f32 (m4) and Cortex-M7 in f64 (m7), opt-level 2.\n"
        "# Written by `python3 croc-ffi/qemu/bounds.py fit` (`bash\n"
        "# croc-ffi/qemu/run.sh --fit`) from the fit seed's random stances; not\n"
        "# edited by hand. run.sh checks every call of the other seed's stances\n"
        "# against them. The terms: bounds.py and croc-ffi/README.md.\n"
        "#  machine bound   instructions: coefficient of each term     stack bytes"
    )
    for machine, path in [("m4", m4_run), ("m7", m7_run)]:
        calls = read_run(path)
        by = collections.defaultdict(list)
        for entry, w in calls:
            by[entry].append(w)
        fitted = {
            "cone": envelope(by["cone"], TERMS["cone"]),
            "solve": envelope(by["solve_rows"], TERMS["solve"]),
            "contacts": {"base": 0},
            "best": {"base": 0},
        }
        # The solves from contacts: what their cones' and solves' bounds
        # leave over (the contacts read and checked), the most of it.
        for entries, bound in [(["solve_contacts"], "contacts"), (["solve_best", "solve_first"], "best")]:
            left = max(w["instructions"] - b for e, w, b in bounded(calls, as_bounds(fitted)) if e in entries)
            fitted[bound] = {"base": round_up(max(left, 0) * HEADROOM)}
        depth = {
            "cone": stack(by["cone"]),
            "solve": stack(by["solve_rows"]),
            "contacts": stack(by["solve_contacts"]),
            "best": stack(by["solve_best"] + by["solve_first"]),
        }
        for bound, coefficients in fitted.items():
            terms = " ".join(f"{n}={c}" for n, c in coefficients.items())
            print(f"{machine} {bound} {terms} stack={depth[bound]}")


def as_bounds(fitted):
    return {b: ({n: float(c) for n, c in cs.items()}, 0) for b, cs in fitted.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bounds", default="croc-ffi/qemu/bounds")
    commands = parser.add_subparsers(dest="command", required=True)
    c = commands.add_parser("check")
    c.add_argument("machine", choices=["m4", "m7"])
    c.add_argument("run")
    w = commands.add_parser("worst")
    w.add_argument("machine", choices=["m4", "m7"])
    w.add_argument("--rows", type=int, default=2048)
    w.add_argument("--rays", type=int, default=INDEXED_RAYS)
    w.add_argument("--points", type=int, default=32)
    w.add_argument("--phases", type=int, default=8)
    w.add_argument("--iterations", type=int, default=200)
    w.add_argument("--candidates", type=int, default=32)
    f = commands.add_parser("fit")
    f.add_argument("m4_run")
    f.add_argument("m7_run")
    args = parser.parse_args()
    if args.command == "check":
        check(args.machine, args.bounds, args.run)
    elif args.command == "worst":
        worst(args.machine, args.bounds, args.rows, args.rays, args.points, args.phases,
              args.iterations, args.candidates)
    else:
        fit(args.m4_run, args.m7_run)


if __name__ == "__main__":
    main()
