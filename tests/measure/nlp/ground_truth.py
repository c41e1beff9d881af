"""croc against a full centroidal NLP (``centroidal.py``): the benchmark
behind ``tests/results/GROUND_TRUTH.md``, and its smoke run for CI.

The cases come from the Rust side (``measure ground-truth-cases``): the
random baseline of CONSERVATIVENESS.md as scenarios, each with croc's
answers in the continuous formulation and in adaptive refinement. Every
case is posed once as an NLP and solved by IPOPT twice:

* from the paper's naive guess (a straight line, the weight spread evenly):
  the NLP's own verdict;
* from croc's curve, when croc found one (forces by NNLS): the check that a
  croc-feasible curve is feasible for the NLP as it stands, and the warm
  start of the paper's section IV.D.

An NLP answer counts as solved only if IPOPT converged *and* the trajectory
holds between its collocation times too (``centroidal.dense_check``, 8
times an interval, within ``DENSE_TOL`` of the weight); one that converged
but does not is solved again on a grid twice as fine, and what still fails
is reported apart, never counted as a solve. Every fifteenth case is also
solved on the finer grid outright, to show the grid is fine enough.

Usage (from the repository root; the venv from requirements.txt)::

    python tests/measure/nlp/ground_truth.py run CASES.jsonl RESULTS.jsonl [--workers 2] [--limit N]
    python tests/measure/nlp/ground_truth.py shipped croc-cli/scenarios CROC_BINARY SHIPPED.jsonl
    python tests/measure/nlp/ground_truth.py report RESULTS.jsonl SHIPPED.jsonl tests/results/GROUND_TRUTH.md
    python tests/measure/nlp/ground_truth.py smoke CASES.jsonl

``run`` is resumable: it skips the cases already in RESULTS.jsonl.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
import tomllib
from multiprocessing import Pool
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import centroidal as C  # noqa: E402

#: The grid: a knot every STEP seconds (at least 4 intervals a phase).
STEP = 0.05
#: Between collocation times, the wrench residual (over the weight) and the
#: kinematic and bound violation (m, m/s, m/s^2) a solved NLP may have.
DENSE_TOL = 1e-2
#: A croc curve is accepted as it stands when the NLP's constraints hold at
#: it to this (the NLP's units: wrenches over the weight).
GUESS_TOL = 1e-6
#: Every REFINE_EVERY-th case is solved on the grid of STEP / 2 as well.
REFINE_EVERY = 15


def _run(tr, x0):
    r = C.solve(tr, x0)
    out = {"status": r.status, "converged": r.solved, "iterations": r.iterations,
           "seconds": round(r.seconds, 5), "guess_violation": r.guess_violation}
    if r.solved:
        out["dense"] = C.dense_check(tr, r.x)
        out["verified"] = max(out["dense"].values()) <= DENSE_TOL
    else:
        out["verified"] = False
    return out


def nlp_verdict(mdl, durations, step=STEP):
    """The NLP from the naive guess on the grid of ``step``, and, if it
    converged to a trajectory that fails between its collocation times, on
    the grid twice as fine. Returns (transcription, record)."""
    started = time.perf_counter()
    tr = C.transcribe(mdl, durations, step)
    build = time.perf_counter() - started
    rec = _run(tr, C.naive_guess(tr))
    rec["build_seconds"] = round(build, 4)
    rec["step"] = step
    if rec["converged"] and not rec["verified"]:
        fine = C.transcribe(mdl, durations, step / 2)
        rec["refined"] = _run(fine, C.naive_guess(fine))
        rec["verified"] = rec["refined"]["verified"]
    return tr, rec


def solve_case(case):
    """Everything measured on one random case (a JSON-able dict)."""
    mdl = C.model(case["scenario"])
    durations = mdl.durations[0]
    tr, naive = nlp_verdict(mdl, durations)
    out = {"index": case["index"], "kind": case["kind"], "variant": case["variant"],
           "phases": len(durations),
           "croc": {f: case["croc"][f]["status"] for f in ("continuous", "adaptive")},
           "naive": naive}
    # croc's curves as they stand, and the adaptive one (a superset of the
    # continuous formulation's verdicts) as IPOPT's warm start.
    for f in ("continuous", "adaptive"):
        answer = case["croc"][f]
        if answer["status"] == "feasible":
            started = time.perf_counter()
            x0 = C.croc_guess(tr, answer)
            guess_seconds = time.perf_counter() - started
            out[f"{f}_guess_violation"] = C.violation(tr, x0)
            if f == "adaptive":
                out["warm"] = _run(tr, x0)
                out["warm"]["guess_seconds"] = round(guess_seconds, 5)
    if case["index"] % REFINE_EVERY == 0:
        _, fine = nlp_verdict(mdl, durations, STEP / 2)
        out["fine"] = {k: fine[k] for k in ("status", "converged", "verified", "iterations")}
    return out


def _solve_safely(case):
    try:
        return solve_case(case)
    except C.NlpInputError as e:  # a scenario the NLP cannot pose: say so
        return {"index": case["index"], "error": str(e)}


def run(cases_path, out_path, workers, limit):
    done = set()
    if os.path.exists(out_path):
        with open(out_path) as f:
            done = {json.loads(line)["index"] for line in f if line.strip()}
    with open(cases_path) as f:
        cases = [json.loads(line) for line in f if line.strip()]
    if limit:
        cases = cases[:limit]
    todo = [c for c in cases if c["index"] not in done]
    print(f"{len(cases)} cases, {len(done)} already done, {len(todo)} to run on {workers} workers", flush=True)
    started = time.time()
    with open(out_path, "a") as out, Pool(workers) as pool:
        for k, rec in enumerate(pool.imap_unordered(_solve_safely, todo, chunksize=4), 1):
            out.write(json.dumps(rec) + "\n")
            out.flush()
            if k % 50 == 0 or k == len(todo):
                rate = k / (time.time() - started)
                print(f"{k}/{len(todo)} ({rate:.2f} cases/s, {(len(todo) - k) / rate / 60:.1f} min left)", flush=True)


def motion_summary(tr, x):
    """What kind of motion an NLP answer is: its largest acceleration, the
    smallest vertical contact force over the weight at a collocation time
    (near 0: the feet unloaded, a hop), and the share of collocation times
    in near free fall (vertical force under 5% of the weight)."""
    mdl = tr.model
    k = C.com_size(len(tr.grid.knots))
    ddc = (tr.evaluators["ddc"] @ x[:k]).reshape(-1, 3)
    up = -mdl.gravity / np.linalg.norm(mdl.gravity)
    lift = (ddc - mdl.gravity) @ up / np.linalg.norm(mdl.gravity)
    c = (tr.evaluators["c"] @ x[:k]).reshape(-1, 3)
    return {"max_acc": float(np.abs(ddc).max()), "min_lift": float(lift.min()),
            "min_height": float((c @ up).min()),
            "unloaded": float(np.mean(lift < 0.05))}


def explain(cases_path, results_path, out_path, count):
    """Re-solves up to ``count`` cases the NLP solves and croc (adaptive)
    rejects, and summarises their motions (:func:`motion_summary`)."""
    with open(results_path) as f:
        lost = sorted(r["index"] for r in map(json.loads, f) if "error" not in r
                      and r["naive"]["verified"] and r["croc"]["adaptive"] != "feasible")
    chosen = set(lost[:count])
    with open(cases_path) as f, open(out_path, "w") as out:
        for case in map(json.loads, f):
            if case["index"] not in chosen:
                continue
            mdl = C.model(case["scenario"])
            durations = mdl.durations[0]
            for step in (STEP, STEP / 2):
                tr = C.transcribe(mdl, durations, step)
                r = C.solve(tr, C.naive_guess(tr))
                if r.solved and max(C.dense_check(tr, r.x).values()) <= DENSE_TOL:
                    break
            rec = {"index": case["index"], "variant": case["variant"], "step": step,
                   "certificate_phases": sorted({t["phase"] for t in
                                                 (case["croc"]["adaptive"].get("certificate") or {}).get("terms", [])}),
                   **motion_summary(tr, r.x)}
            out.write(json.dumps(rec) + "\n")
            print(rec, flush=True)


# --------------------------------------------------------------------------
# The shipped scenarios.


def croc_answer(binary, scenario, formulation):
    """croc's answer (``croc solve - --json``) to ``scenario`` in ``formulation``."""
    s = json.loads(json.dumps(scenario))
    s["problem"]["formulation"] = formulation
    p = subprocess.run([binary, "solve", "-", "--json"], input=json.dumps(s), capture_output=True, text=True)
    if p.returncode not in (0, 1, 3):
        raise RuntimeError(f"croc solve failed ({p.returncode}): {p.stderr.strip()}")
    return json.loads(p.stdout)


def shipped(directory, binary, out_path):
    """croc and the NLP on every shipped scenario: the NLP tries the
    scenario's duration candidates in order, as croc's ``search = "first"``."""
    records = []
    for path in sorted(Path(directory).glob("*.toml")):
        with open(path, "rb") as f:
            scenario = tomllib.load(f)
        rec = {"file": path.name}
        rec["croc"] = {}
        answers = {}
        for name, formulation in (("continuous", "continuous"),
                                  ("adaptive", {"continuous": {"refine": "adaptive"}})):
            answers[name] = croc_answer(binary, scenario, formulation)
            rec["croc"][name] = answers[name]["status"]
        try:
            mdl = C.model(scenario)
        except C.NlpInputError as e:
            rec["error"] = str(e)
            records.append(rec)
            continue
        rec["nlp"] = []
        for durations in mdl.durations:
            tr, r = nlp_verdict(mdl, durations)
            rec["nlp"].append({"durations": durations, **r})
            if r["verified"]:
                break
        rec["nlp_solved"] = any(r["verified"] for r in rec["nlp"])
        a = answers["adaptive"]
        if a["status"] == "feasible":
            tr = C.transcribe(mdl, a["durations"], STEP)
            x0 = C.croc_guess(tr, a)
            rec["warm"] = _run(tr, x0)
        records.append(rec)
        print(rec["file"], rec["croc"], rec.get("nlp_solved"), rec.get("error", ""), flush=True)
    with open(out_path, "w") as f:
        for rec in records:
            f.write(json.dumps(rec) + "\n")


# --------------------------------------------------------------------------
# The smoke run: 20 cases, and every croc-feasible curve must be accepted.


def _verified(tr, r):
    return r.solved and max(C.dense_check(tr, r.x).values()) <= DENSE_TOL


def _checks():
    """The NLP's own fixtures, physically plain: (name, passed) pairs."""
    foot = {"rectangle": {"center": [0.0, 0.1, 0.0], "normal": [0.0, 0.0, 1.0], "length": 0.2, "width": 0.1},
            "mu": 0.5}
    gens = C.contact_generators(foot)
    out = [("a foot is 4 corners x 4 pyramid edges", len(gens) == 16)]
    # Each edge leans from the normal by atan(mu) exactly (inscribed pyramid:
    # its edges lie on the Coulomb cone), and the corners span the foot.
    lean = [math.degrees(math.acos(u[2])) for _, u in gens]
    out.append(("the edges lie on the Coulomb cone", max(abs(a - math.degrees(math.atan(0.5))) for a in lean) < 1e-9))
    xs = sorted({round(p[0], 12) for p, _ in gens})
    out.append(("the corners are 0.2 m apart along the length", xs == [-0.1, 0.1]))
    standing = {"robot": {"mass": 50.0}, "problem": {"kind": "zero_step", "constraints": ["init_pos", "init_vel"],
                                                      "durations": [[0.8]]},
                "init": {"c": [0.0, 0.1, 0.8]}, "phase": [{"contacts": [foot]}]}
    mdl = C.model(standing)
    tr = C.transcribe(mdl, mdl.durations[0])
    out.append(("standing still over the foot is solved", _verified(tr, C.solve(tr, C.naive_guess(tr)))))
    outside = json.loads(json.dumps(standing))
    outside["init"] = {"c": [1.0, 0.1, 0.8]}  # a metre beside the foot, at rest: it falls
    mdl = C.model(outside)
    tr = C.transcribe(mdl, mdl.durations[0])
    # IPOPT does converge there, to a free fall stopped between two
    # collocation times: the check between them is what refuses it.
    out.append(("at rest a metre beside the foot is not", not _verified(tr, C.solve(tr, C.naive_guess(tr)))))
    bad = json.loads(json.dumps(standing))
    bad["phase"][0]["contacts"][0]["mu"] = -0.5
    try:
        C.model(bad)
        out.append(("a negative friction is refused", False))
    except C.NlpInputError as e:
        out.append(("a negative friction is refused, naming the field", "phase[0].contacts[0].mu" in str(e)))
    return out


def smoke(cases_path, count):
    passed = failed = 0
    for name, ok in _checks():
        print(f"{'ok' if ok else 'FAILED'}: {name}")
        passed += ok
        failed += not ok
    with open(cases_path) as f:
        cases = [json.loads(line) for line in f if line.strip()][:count]
    for case in cases:
        rec = solve_case(case)
        for f in ("continuous", "adaptive"):
            if rec["croc"][f] != "feasible":
                continue
            v = rec[f"{f}_guess_violation"]
            ok = v <= GUESS_TOL and (f != "adaptive" or rec["warm"]["converged"])
            passed += ok
            failed += not ok
            if not ok:
                print(f"case {case['index']} ({case['variant']}): croc's {f} curve violates the NLP by {v:.2e}"
                      f" (IPOPT from it: {rec['warm']['status']})")
        print(f"case {case['index']}: croc {rec['croc']}, NLP {rec['naive']['status']}"
              f" (verified {rec['naive']['verified']})", flush=True)
    print(f"{passed} passed, {failed} failed")
    return 1 if failed or not passed else 0


# --------------------------------------------------------------------------
# The report.


def _change(fall: float) -> str:
    """A relative fall (negative: a rise) in words: "fell by 16%", "rose by 11%"."""
    return f"fell by {100 * fall:.0f}%" if fall >= 0 else f"rose by {-100 * fall:.0f}%"


def _pct(a, b):
    return f"{100.0 * a / b:.1f}%" if b else "-"


def report(results_path, shipped_path, out_path, explained_path="", cases_path=""):
    with open(results_path) as f:
        recs = [json.loads(line) for line in f if line.strip()]
    errors = [r for r in recs if "error" in r]
    recs = sorted((r for r in recs if "error" not in r), key=lambda r: r["index"])
    n = len(recs)
    solved = [r for r in recs if r["naive"]["verified"]]
    unverified = [r for r in recs if r["naive"]["converged"] and not r["naive"]["verified"]]
    lines = []
    w = lines.append
    w("# croc against a full centroidal NLP: the ground truth\n")
    w("Written by `tests/measure/nlp/ground_truth.py report` from a benchmark run (not a CI test; "
      "commands at the end). The NLP (`tests/measure/nlp/centroidal.py`, casadi and its IPOPT, "
      "pinned in `tests/measure/nlp/requirements.txt`) poses the problem croc approximates with "
      "nothing restricted but by a time grid: the CoM a C2 piecewise quintic (a sextic on an end interval whose jerk is fixed) whose position, "
      "velocity and acceleration are free at every knot (a knot every "
      f"{STEP * 1000:.0f} ms, at least four intervals a phase), each phase's contact forces free "
      "non-negative weights on its friction-pyramid generators (rectangle corners times four edges, "
      "docs/MATH.md section 3, computed from the scenario) at every knot and interval midpoint, "
      "Newton and Euler exact with dL/dt = 0 (croc's assumption; no random case carries angular "
      "momentum), the boundary conditions the scenario's constraints name, the kinematic rows and "
      "bounds at the same times. Objective: the integral of |ddc|^2, plus a little jerk and velocity "
      "(a feasibility question: the objective only picks one answer). An NLP answer counts as solved "
      "only if IPOPT converged and the trajectory also holds *between* the collocation times "
      f"(8 times an interval: wrench residual by NNLS on the generators and kinematic/bound "
      f"violation within {DENSE_TOL:g} of the weight, m, m/s, m/s^2); one that converged but does "
      "not is solved again on a grid twice as fine, and if it still does not it is not counted.\n")
    total = n
    if cases_path and os.path.exists(cases_path):
        with open(cases_path) as f:
            total = sum(1 for line in f if line.strip())
    w(f"## The random baseline: {n} cases\n")
    if total > n:
        w(f"**{n} of the baseline's {total} cases were run** in the time the run had (two workers at the "
          "lowest priority on a shared two-core machine), taken in order: "
          f"indices 0 to {recs[-1]['index']}, "
          f"{recs[-1]['index'] + 1 - n - len(errors)} of those still in flight when it was stopped. `run` is resumable: the "
          "same command carries on from there.\n")
    w(f"The {n} random problems of CONSERVATIVENESS.md (seed `0xc0175`, `tests/support/crosscheck.rs`), "
      "written as scenarios by `measure ground-truth-cases` (each read back by the command's parser "
      "and solved through it, with the verdict and free point of the case as measured there)"
      + (f"; {len(errors)} refused by the NLP: " + "; ".join(e["error"] for e in errors[:3]) if errors else "")
      + f". The NLP from the paper's naive guess solves {len(solved)} ({_pct(len(solved), n)}); "
      f"{len(unverified)} more converged only on collocation times and failed between them on both grids "
      "(not counted).\n")
    w("### What the NLP solves and croc rejects\n")
    w("| formulation | croc feasible | croc rejects | of those, the NLP solves | loss (share of the NLP's solves croc misses) |")
    w("| --- | ---: | ---: | ---: | ---: |")
    for f in ("continuous", "adaptive"):
        feas = [r for r in recs if r["croc"][f] == "feasible"]
        rej = [r for r in recs if r["croc"][f] != "feasible"]
        lost = [r for r in rej if r["naive"]["verified"]]
        w(f"| {f} | {len(feas)} | {len(rej)} | {len(lost)} ({_pct(len(lost), len(rej))}) | "
          f"{_pct(len(lost), len(solved))} |")
    w("")
    by_kind = {}
    for r in recs:
        k = by_kind.setdefault(r["kind"], [0, 0, 0, 0])
        k[0] += 1
        k[1] += r["naive"]["verified"]
        k[2] += r["croc"]["adaptive"] == "feasible"
        k[3] += r["croc"]["adaptive"] != "feasible" and r["naive"]["verified"]
    w("| kind | cases | NLP solves | croc (adaptive) feasible | NLP solves, croc (adaptive) rejects |")
    w("| --- | ---: | ---: | ---: | ---: |")
    for kind, (a, b, c, d) in sorted(by_kind.items()):
        w(f"| {kind} | {a} | {b} | {c} | {d} |")
    w("")
    w("The NLP's failures are not proofs (IPOPT is local), so these are lower bounds on croc's loss "
      "against the non-linear problem. Adaptive refinement decides every case (CONSERVATIVENESS.md), "
      "and its infeasible answers are proofs within croc's family of curves (one free control point "
      "of the curve its boundary conditions fix), so what it rejects and the NLP solves is motion "
      "outside that family, not a loss of the convex formulation.\n")
    if explained_path and os.path.exists(explained_path):
        with open(explained_path) as f:
            ex = [json.loads(line) for line in f if line.strip()]
        if ex:
            hops = [e for e in ex if e["min_lift"] < 0.05]
            acc = sorted(e["max_acc"] for e in ex)
            text = (f"What those motions are, on the first {len(ex)} of them (re-solved, "
                    f"`ground_truth.py explain`): in {len(hops)} the feet are unloaded for a while (vertical "
                    "contact force under 5% of the weight at some collocation time: a hop, the CoM in free "
                    "fall inside a contact phase), on "
                    f"{100 * statistics.mean(e['unloaded'] for e in ex):.0f}% of the collocation times on "
                    f"average; their largest acceleration component has median {statistics.median(acc):.1f} "
                    f"m/s^2 (largest {acc[-1]:.1f}); the CoM's lowest height is at least "
                    f"{min(e['min_height'] for e in ex):.2f} m (the random cases bound it by nothing, for croc "
                    "and the NLP alike). ")
            if len(hops) <= len(ex) // 10:
                text += ("So these are gentle motions, not hops or violent manoeuvres: what croc misses is a "
                         "CoM path its one free control point cannot shape (every other control point is "
                         "fixed by the boundary conditions and the durations).\n")
            else:
                text += "Many are hops, which a single Bezier curve whose boundary control points are fixed cannot make.\n"
            w(text)
    w("### croc feasible, the NLP from its naive guess fails\n")
    rows = []
    for f in ("continuous", "adaptive"):
        for r in recs:
            if r["croc"][f] == "feasible" and not r["naive"]["verified"]:
                rows.append((f, r))
    if not rows:
        w("None.\n")
    else:
        w("Every such case, and why: the NLP's local failure when IPOPT from croc's own curve "
          "converges (croc's curve is feasible for the NLP as it stands: its violation is given), "
          "croc wrong when its curve violates the NLP.\n")
        w("| formulation | case | kind, variant | NLP from the naive guess | croc's curve's violation | IPOPT from croc's curve | explanation |")
        w("| --- | ---: | --- | --- | ---: | --- | --- |")
        for f, r in rows:
            v = r.get(f"{f}_guess_violation", math.nan)
            warm = r.get("warm", {})
            nv = r["naive"]["status"] + ("" if not r["naive"]["converged"] else " (fails between collocation times)")
            if v > GUESS_TOL:
                why = "croc's curve violates the NLP: croc wrong, or the grid"
            elif warm.get("verified"):
                why = "the NLP's local failure (from croc's curve it solves)"
            else:
                why = "the NLP's failure: IPOPT leaves croc's feasible curve and does not converge"
            w(f"| {f} | {r['index']} | {r['kind']}, `{r['variant']}` | {nv} | {v:.1e} | "
              f"{warm.get('status', '-')} | {why} |")
        w("")
    w("### croc's curves as the NLP's initial guess\n")
    for f in ("continuous", "adaptive"):
        vs = [r[f"{f}_guess_violation"] for r in recs if f"{f}_guess_violation" in r]
        bad = sum(v > GUESS_TOL for v in vs)
        w(f"- {f}: {len(vs)} feasible curves, largest violation of the NLP's constraints at them "
          f"{max(vs) if vs else 0:.1e} (forces by NNLS), {bad} above {GUESS_TOL:g}.")
    warm = [r["warm"] for r in recs if "warm" in r]
    w(f"- IPOPT from croc's (adaptive) curve converges on {sum(x['converged'] for x in warm)} of "
      f"{len(warm)} and solves (verified between collocation times) {sum(x['verified'] for x in warm)}.\n")
    w("`tests/measure/nlp/smoke.sh` (CI) checks the same on 20 cases: every croc-feasible curve is "
      f"feasible for the NLP to {GUESS_TOL:g} and IPOPT from it converges.\n")
    fine = [r for r in recs if "fine" in r]
    changed = [r for r in fine if r["fine"]["verified"] != r["naive"]["verified"]]
    w("### Is the grid fine enough?\n")
    w(f"Every {REFINE_EVERY}th case ({len(fine)}) was also solved from the naive guess on a grid twice "
      f"as fine ({STEP * 500:.0f} ms): the verdict changed on {len(changed)}"
      + (": " + ", ".join(f"case {r['index']} ({'solved' if r['naive']['verified'] else 'failed'} at "
                          f"{STEP * 1000:.0f} ms, {'solved' if r['fine']['verified'] else 'failed'} at "
                          f"{STEP * 500:.0f} ms, {r['fine']['status']})" for r in changed[:12]) if changed else "")
      + ".\n")
    # Item 2.
    w("## croc as the NLP's warm start\n")
    pool = [r for r in recs if "warm" in r and r["kind"] == "transition"]
    both = [r for r in pool if r["naive"]["converged"] and r["warm"]["converged"]]
    only_warm = [r for r in pool if r["warm"]["converged"] and not r["naive"]["converged"]]
    only_naive = [r for r in pool if r["naive"]["converged"] and not r["warm"]["converged"]]
    w(f"The {len(pool)} random transitions croc (adaptive) proves feasible, each solved by IPOPT "
      "on the same NLP from the paper's naive guess (the straight line from start to goal at constant "
      "speed, each phase's weight spread evenly over its generators) and from croc's curve (its "
      "position, velocity and acceleration at the knots; the forces at each collocation time by "
      "NNLS on the generators, `scipy.optimize.nnls`). Converged: IPOPT's own success (as the paper "
      "counts it).\n")
    if pool:
        w("| initial guess | converged | of those, hold between collocation times | mean iterations (both converged) | median iterations | mean IPOPT time (both converged) |")
        w("| --- | ---: | ---: | ---: | ---: | ---: |")
        for name, key in (("naive (the paper's)", "naive"), ("croc's curve", "warm")):
            it = [r[key]["iterations"] for r in both]
            t = [r[key]["seconds"] for r in both]
            conv = sum(r[key]["converged"] for r in pool)
            held = sum(r[key]["converged"] and r[key]["dense"]["wrench"] <= DENSE_TOL
                       and r[key]["dense"]["other"] <= DENSE_TOL for r in pool)
            w(f"| {name} | {conv} ({_pct(conv, len(pool))}) | {held} | {statistics.mean(it) if it else 0:.1f} | "
              f"{statistics.median(it) if it else 0:.0f} | {1000 * statistics.mean(t) if t else 0:.1f} ms |")
        w("")
        if both:
            rel = [(r["naive"]["seconds"] - r["warm"]["seconds"]) / r["naive"]["seconds"] for r in both]
            reli = [(r["naive"]["iterations"] - r["warm"]["iterations"]) / max(r["naive"]["iterations"], 1)
                    for r in both]
            faster = sum(r["warm"]["seconds"] < r["naive"]["seconds"] for r in both)
            guess = [r["warm"]["guess_seconds"] for r in pool]
            total_naive = sum(r["naive"]["seconds"] for r in both)
            total_warm = sum(r["warm"]["seconds"] for r in both)
            w(f"- Converged only from croc's curve: {len(only_warm)} of {len(pool)} "
              f"({_pct(len(only_warm), len(pool))}; the paper: 17%); only from the naive guess: "
              f"{len(only_naive)} ({_pct(len(only_naive), len(pool))}).")
            w(f"- Where both converged ({len(both)}): croc's curve was faster on {faster} "
              f"({_pct(faster, len(both))}); per case, IPOPT's time {_change(statistics.median(rel))} "
              f"at the median and {_change(statistics.mean(rel))} on average (a few cases took much "
              f"longer), in all {_change(1 - total_warm / total_naive)} "
              f"({total_naive:.1f} s to {total_warm:.1f} s); its iterations "
              f"{_change(statistics.mean(reli))} on average (the paper: 21% less time). Building croc's guess "
              f"(curve at the knots, NNLS forces) took {1000 * statistics.mean(guess):.1f} ms on average, "
              "not counted in IPOPT's time; croc itself takes about 0.1 ms (CONSERVATIVENESS.md). "
              "Times are wall-clock on a shared machine under load (two workers at the lowest priority), "
              "so the iterations are the steadier figure.\n")
            nonconv = [r for r in pool if not r["naive"]["converged"]]
            if nonconv:
                st = {}
                for r in nonconv:
                    st[r["naive"]["status"]] = st.get(r["naive"]["status"], 0) + 1
                w("- How the naive guess failed: " + ", ".join(f"{k} {v}" for k, v in sorted(st.items())) + ".")
        w("The paper's solver was another (the multi-contact method of its reference [24]) on its own "
          "random scenarios; the comparison is of orders of magnitude, not of figures.\n")
    # Shipped.
    if shipped_path and os.path.exists(shipped_path):
        with open(shipped_path) as f:
            ships = [json.loads(line) for line in f if line.strip()]
        w("## The shipped scenarios (croc-cli/scenarios)\n")
        w("The NLP tries the scenario's duration candidates in order (croc's `search = \"first\"`); "
          "warm start: IPOPT from croc's adaptive curve at croc's durations.\n")
        w("| scenario | croc continuous | croc adaptive | NLP (naive guess) | durations tried | IPOPT from croc's curve |")
        w("| --- | --- | --- | --- | --- | --- |")
        for s in ships:
            if "error" in s:
                w(f"| {s['file']} | {s['croc']['continuous']} | {s['croc']['adaptive']} | not posed: {s['error']} | | |")
                continue
            last = s["nlp"][-1]
            verdict = "solved" if s["nlp_solved"] else (
                "fails: converges only to motions that break the constraints between collocation times"
                if last["converged"] else f"fails ({last['status']})")
            warm = s.get("warm")
            wtxt = (f"{warm['status']}, {warm['iterations']} it, violation at croc's curve "
                    f"{warm['guess_violation']:.0e}") if warm else "-"
            w(f"| {s['file']} | {s['croc']['continuous']} | {s['croc']['adaptive']} | {verdict} | "
              f"{len(s['nlp'])} | {wtxt} |")
        w("")
    w("## Reproducing\n")
    w("```sh\n"
      "cargo run --release -p croc-tests --bin measure -- ground-truth-cases target/nlp/cases.jsonl   # 3000 cases, seconds\n"
      "cargo build --release -p croc-cli\n"
      "python3 -m venv target/nlp-venv && target/nlp-venv/bin/pip install -r tests/measure/nlp/requirements.txt\n"
      "nice -n 19 target/nlp-venv/bin/python tests/measure/nlp/ground_truth.py run target/nlp/cases.jsonl target/nlp/results.jsonl --workers 2\n"
      "target/nlp-venv/bin/python tests/measure/nlp/ground_truth.py shipped croc-cli/scenarios target/release/croc target/nlp/shipped.jsonl\n"
      "target/nlp-venv/bin/python tests/measure/nlp/ground_truth.py explain target/nlp/cases.jsonl target/nlp/results.jsonl target/nlp/explained.jsonl --count 40\n"
      "target/nlp-venv/bin/python tests/measure/nlp/ground_truth.py report target/nlp/results.jsonl target/nlp/shipped.jsonl tests/results/GROUND_TRUTH.md --explained target/nlp/explained.jsonl --cases target/nlp/cases.jsonl\n"
      "```\n")
    text = "\n".join(lines)
    Path(out_path).write_text(text)
    print(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    a = sub.add_parser("run")
    a.add_argument("cases")
    a.add_argument("out")
    a.add_argument("--workers", type=int, default=1)
    a.add_argument("--limit", type=int, default=0)
    b = sub.add_parser("shipped")
    b.add_argument("directory")
    b.add_argument("croc")
    b.add_argument("out")
    c = sub.add_parser("report")
    c.add_argument("results")
    c.add_argument("shipped")
    c.add_argument("out")
    c.add_argument("--explained", default="")
    c.add_argument("--cases", default="", help="the cases file, to say how many of them were run")
    e = sub.add_parser("explain")
    e.add_argument("cases")
    e.add_argument("results")
    e.add_argument("out")
    e.add_argument("--count", type=int, default=40)
    d = sub.add_parser("smoke")
    d.add_argument("cases")
    d.add_argument("--count", type=int, default=20)
    args = ap.parse_args()
    if args.command == "run":
        if args.workers < 1:
            ap.error("--workers: at least 1")
        run(args.cases, args.out, args.workers, args.limit)
    elif args.command == "shipped":
        shipped(args.directory, args.croc, args.out)
    elif args.command == "report":
        report(args.results, args.shipped, args.out, args.explained, args.cases)
    elif args.command == "explain":
        explain(args.cases, args.results, args.out, args.count)
    else:
        sys.exit(smoke(args.cases, args.count))


if __name__ == "__main__":
    main()
