"""Writes tests/results/BENCHMARKS.md from croc-compare's measurements.

usage: python3 report.py BASELINE_REV times.tsv counts.tsv TREE > BENCHMARKS.md
(run.sh calls it; see there).
"""

import os
import re
import platform
import subprocess
import sys


def sh(*cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def cpu():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "?"


def memory_gib():
    try:
        with open("/proc/meminfo") as f:
            kib = int(f.readline().split()[1])
        return f"{kib / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        return "?"


def read_tsv(path, header):
    rows = {}
    if not os.path.exists(path):
        return rows
    with open(path) as f:
        lines = f.read().splitlines()
    for line in lines[1 if header else 0 :]:
        if not line.strip():
            continue
        name, *values = line.split("\t")
        rows[name] = values
    return rows


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def us(ns):
    if ns is None:
        return "-"
    return f"{ns / 1000:.2f}" if ns < 10_000 else f"{ns / 1000:.1f}"


def ratio(a, b):
    if a is None or b is None or b == 0:
        return "-"
    return f"{a / b:.2f}x"


def group(name):
    for prefix, title in [
        ("cone:", "Cones"),
        ("solve from H:", "One solve from given cone rows"),
        ("search from H:", "Duration search from given cone rows"),
        ("end to end", "End to end from raw contacts (cones without cache + search)"),
        ("QP alone:", "The QP alone on given rows"),
        ("batch:", "Batch throughput"),
    ]:
        if name.startswith(prefix):
            return title
    return "Other"


# Issue 20's aims, in instructions per call (x86-64, f64): they do not
# depend on the machine's load. The end-to-end aim is 15x the reference's
# count on its own platform step (14,343,797 instructions, measured with
# callgrind on the reference rebuilt from source, issue 20).
INSTRUCTION_AIMS = [
    ("cone: two flat feet", "cone: two flat feet", 40_000),
    ("cone: two feet offset in x", "cone: two feet offset in x", 100_000),
    ("cone: 25-degree incline + flat foot", "cone: inclined 25 deg + flat foot", 500_000),
    ("cone: four contacts", "cone: four contacts (two feet, two hands)", 600_000),
    ("walking step from H", "solve from H: walking_step", 50_000),
    ("platform step from H", "solve from H: inclined_platform", 100_000),
    ("zero-step from H", "solve from H: zero_step_capturable", 10_000),
    ("platform step end to end from contacts (>= 15x the reference)",
     "end to end (cones + search): inclined_platform", 14_343_797 // 15),
]

# The rows of each cone case (fixed by its stance: the algorithms must
# keep them exact), for the per-row figures.
CONE_ROWS = {
    "cone: two flat feet": 16,
    "cone: two feet offset in x": 38,
    "cone: inclined 25 deg + flat foot": 129,
    "cone: four contacts (two feet, two hands)": 153,
}


def instruction_targets(w, counts):
    """Issue 20's aims against this run's instruction counts."""
    w("## Instruction targets (issue 20)")
    w("")
    w("| target | aim (instructions) | baseline | this tree | met |")
    w("| --- | ---: | ---: | ---: | --- |")
    for label, name, aim in INSTRUCTION_AIMS:
        values = counts.get(name, [])
        base = num(values[0]) if len(values) > 0 else None
        new = num(values[1]) if len(values) > 1 else None
        met = new is not None and new <= aim
        cells = [label, f"<= {aim:,}", f"{base:,.0f}" if base else "-", f"{new:,.0f}" if new else "-",
                 "yes" if met else "**no**"]
        w("| " + " | ".join(cells) + " |")
    w("")
    w("Per row of each cone (this tree):")
    w("")
    for name, rows in CONE_ROWS.items():
        values = counts.get(name, [])
        new = num(values[1]) if len(values) > 1 else None
        if new:
            w(f"- {name}: {rows} rows, {new / rows:,.0f} instructions per row")
    w("")


# Issue 34's aims: the reference implementation's instructions per call
# (hpp-bezier-com-traj v6.0.0 rebuilt, callgrind on its own inputs, by an
# independent harness; the table) over croc's on the shipped case of
# the same task, at least this much. The solves from H are asked with rows
# on demand: the margin is not asked for (the decision).
REFERENCE_AIMS = [
    ("cone, two flat feet side by side", "cone: two flat feet", 1_630_000, 100),
    ("cone, two feet offset (38 rows)", "cone: two feet offset in x", 2_950_000, 40),
    ("cone, 25-degree incline + flat foot", "cone: inclined 25 deg + flat foot", 10_900_000, 30),
    ("cone, four contacts", "cone: four contacts (two feet, two hands)", 18_900_000, 40),
    ("walking step from H (rows on demand)", "solve from H: walking_step, rows on demand", 981_000, 20),
    ("platform step from H (rows on demand)", "solve from H: inclined_platform, rows on demand", 1_230_000, 15),
    ("platform step end to end from contacts", "end to end (cones + search): inclined_platform", 14_343_797, 25),
    ("zero-step from H (rows on demand)", "solve from H: zero_step_capturable, rows on demand", 37_700, 4),
]


def reference_targets(w, counts):
    """Issue 34's aims: ratios to the reference's instruction counts."""
    w("## Against the reference (issue 34)")
    w("")
    w("The reference's counts are the issue's (its own inputs, an independent")
    w("harness); croc's are this run's on the shipped case of the same task.")
    w("")
    w("| work | reference | croc | ratio | aim | met |")
    w("| --- | ---: | ---: | ---: | ---: | --- |")
    for label, name, reference, aim in REFERENCE_AIMS:
        values = counts.get(name, [])
        new = num(values[1]) if len(values) > 1 else None
        ratio = reference / new if new else None
        met = ratio is not None and ratio >= aim
        cells = [label, f"{reference:,}", f"{new:,.0f}" if new else "-",
                 f"{ratio:.1f}x" if ratio else "-", f">= {aim}x", "yes" if met else "**no**"]
        w("| " + " | ".join(cells) + " |")
    w("")
    short = []
    for label, name, reference, aim in REFERENCE_AIMS:
        values = counts.get(name, [])
        new = num(values[1]) if len(values) > 1 else None
        if new and reference / new < aim:
            short.append(f"- {label}: the aim allows {reference / aim:,.0f} instructions; "
                         f"this run {new:,.0f}, {new / (reference / aim):.1f}x that")
    if short:
        w("What each aim not met allows, against this run:")
        w("")
        for line in short:
            w(line)
        w("")


def targets(w, times):
    """The issue's targets against this run's measurements."""

    def t(name, column=1):
        values = times.get(name)
        return num(values[column]) if values and len(values) > column else None

    def find(prefix):
        return next((n for n in times if n.startswith(prefix)), None)

    rows = []

    def at_most(label, name, limit_us):
        v = t(name)
        met = v is not None and v <= limit_us * 1000
        rows.append((label, f"<= {limit_us} µs", f"{us(v)} µs", met))

    # (Issue 9's relative aims, 4x and 2x its own baseline 4d7153f, are not
    # repeated: the baseline here is another revision.)
    at_most("3-phase transition from H, acceleration cost (walking step)", "solve from H: walking_step", 3.5)
    at_most("25-degree platform step from H", "solve from H: inclined_platform", 5)
    at_most("cone: one rectangle (closed form)", "cone: one rectangle", 2)
    at_most("cone: two flat feet", "cone: two flat feet", 10)
    at_most("cone: two feet offset in x", "cone: two feet offset in x", 18)
    at_most("cone: inclined 25 deg + flat foot", "cone: inclined 25 deg + flat foot", 70)
    at_most("cone: four contacts", "cone: four contacts (two feet, two hands)", 120)
    at_most("zero-step, one rectangle, continuous", "solve from H: zero_step_capturable", 0.7)
    at_most("platform step end to end from contacts (no cache)", "end to end (cones + search): inclined_platform", 100)
    # Clarabel on the walking step's own rows (the same QP as the kernel's
    # feasibility QP) against the kernel's whole solve from H.
    qp = find("QP alone: walking step rows")
    c, n = (t(qp, 2) if qp else None), t("solve from H: walking_step")
    r = c / n if c and n else None
    rows.append(("solve from H against clarabel on the same rows", ">= 200x", f"{r:.0f}x" if r else "-", r is not None and r >= 200))
    q = t(qp) if qp else None
    r = n / (n - q) if n and q and n > q else None
    rows.append(("whole solve against its assembly pass (solve - QP alone)", "<= 3x", f"{r:.2f}x" if r else "-", r is not None and r <= 3))
    batch = [n for n in times if n.startswith("batch:")]
    if len(batch) == 2:
        a, b = t(batch[0]), t(batch[1])
        r = a / b if a and b else None
        rows.append(("croc batch, every core against one", ">= 1.8x", f"{r:.2f}x" if r else "-", r is not None and r >= 1.8))
    w("## Time targets (issue 9)")
    w("")
    w("| target | aim | measured | met |")
    w("| --- | --- | ---: | --- |")
    for label, aim, got, met in rows:
        w(f"| {label} | {aim} | {got} | {'yes' if met else '**no**'} |")
    w("")


def limits(w, times, counts):
    """What stands between the measurements and the targets not met, with
    this run's per-row figures (instruction counts divided by row counts)."""

    def count(name):
        values = counts.get(name)
        return num(values[1]) if values and len(values) > 1 else None

    def per_row(scenario):
        qp = next((n for n in times if n.startswith(f"QP alone: {scenario} rows (")), None)
        rows = int(re.search(r"\((\d+)\)", qp).group(1)) if qp else None
        solve, alone = count(f"solve from H: {scenario.replace(' ', '_')}"), count(qp) if qp else None
        if not (rows and solve and alone):
            return None
        return rows, (solve - alone) / rows, alone / rows

    w("## What limits the targets not met")
    w("")
    for scenario, aim_us in [("walking step", 3.5), ("inclined platform", 5)]:
        figures = per_row(scenario)
        solve = times.get(f"solve from H: {scenario.replace(' ', '_')}")
        if figures and solve and num(solve[1]):
            rows, assembly, qp = figures
            w(f"- **{scenario}, from H:** {rows} rows, {num(solve[1]) / rows:.1f} ns per row against")
            w(f"  the aim's {aim_us * 1000 / rows:.1f}; about {assembly:.0f} instructions per row outside the QP")
            w(f"  (forming, normalising and storing the row; the curve, its pieces,")
            w(f"  validation and the cost) and {qp:.0f} in the QP alone on the same rows")
            w(f"  (one pass over every row per active-set change, five or six here).")
    w("""- **Transitions (3.5 µs / 5 µs):** the aims leave a few nanoseconds per
  row for forming it and every QP pass over it. Forming a row is already the
  structured product (`m H_j W_i = a_i m h_f + m h_t x v_i`, 15 flops, plus
  11 for the constant part), one square root and one division; the loop is
  tight scalar SSE2 code, with the scans vectorised two lanes wide. What is
  left is width: forming rows four or eight at a time needs AVX2/AVX-512,
  which the x86-64 baseline target the kernel is built for does not have,
  or not forming most rows at all. The working sets tried (a 16-row
  candidate set, pruning blocks by their slack at the unconstrained
  minimum, a whole phase's wrench as one block) cost more passes than they
  saved: the dual active set needs the most violated of *all* rows at
  every step.
- **The QP alone:** each pass is three multiply-adds and a running
  maximum per row, vectorised; the count of passes is the number of
  active-set changes. Halving it needs a warm start (the previous
  duration's active set in a search), not tried.
- **Cones (issue 20):** the double description now finds the pairs of
  rays to join by a bit-sliced count over the incidence rows (64 rays per
  word operation, instead of a 128-bit test per positive-negative pair, of
  which 95% failed), keeps each ray in its slot (the incidence rows change
  for the rays that come and go; no copy of the kept rays, no second ray
  buffer), measures a ray whose error bound passed a threshold before
  polishing it (in f32 no row of two staggered feet is polished now), and
  checks its rows once against every generator of the stance. What is left
  is spread: per insertion a pass over every ray (a product with the new
  generator), per new ray its combination, adjacency test and bookkeeping
  (about 250 instructions), and at the end the soundness check (every row
  against every generator, about 16 instructions per pair vectorised) and
  the sort (about 240 instructions per row). The work is fixed by the
  stance: every generator of these stances is extreme, so each costs an
  insertion, and the rays peak at the final row count. Orders of insertion
  were measured (index, reversed, interleaved, round robin by contact,
  farthest first, random): the best order for one stance is among the
  worst for another, and the index order is best or near it on three of
  the four, so it stays. Two feet offset in x (coplanar, one normal) would
  need a closed form for a convex polygon, which no published derivation
  gives beyond the rectangle.
- **Transitions from H (issue 20):** a solve is the rows' assembly
  (forming, normalising and storing each row: the per-row figures above)
  and the QP's passes over every row; at 676 and 1,468 rows the aims leave
  about 75 instructions per row for both. Measured by callgrind on the
  walking step (2026-12-22, 159,905 in all): forming the 676 wrench rows
  68,400 (101 per row: 45 flops, the loads of the wrench point, the
  checks, five stores), the QP's six scans 45,200 (11 per row and pass),
  the answer's margin 9,300 (14 per row, four lanes), the curve's pieces
  and restrictions about 8,000, validation 3,700. Tried and not kept
  (walking step, instructions per solve against 160,540, the same answers
  on every scenario):
  - forming a run of rows with one capacity check (no bounds check per
    row): 2% worse;
  - forming a run of a phase's points field by field, so that the
    products vectorise: 183,800. libm's square root on x86-64 is an
    inline `sqrtsd` the vectoriser cannot see through (through the SSE2
    intrinsic it can), and a run is one phase's points, about ten rows,
    too few to repay a vector loop's set-up; two points side by side:
    164,600;
  - screening the QP's passes with each row's violation kept from the
    last full pass (a row whose kept violation plus `|n_j| |x - x0|` and
    rounding cannot beat the largest so far is skipped; the same choices
    bit for bit): the passes after the first compute 14% of the rows,
    but keeping the violations, the rows' largest norm and right-hand
    side costs 27 instructions per row and a screened pass 7: 158,100
    (-1.5%), the platform -2.2%, the zero-step +8%, for 4 bytes more per
    row of workspace. With the norms taken as 1 instead of measured,
    -7% and -9% at best.

  Meeting the aims needs not forming most rows, which the
  dual active set (the most violated of all rows at each step) does not
  allow without a bound on where the free point can be, and which the
  answer's margin (the smallest normalised slack of *every* contact row)
  and the workspace's rows (public, and read by the certificates) would
  have to do without too.
- **Zero-step (0.7 µs):** a fixed cost per call of about 20,000
  instructions (validation, the curve and its cost, about 100 rows at
  the per-row cost above) for a single phase.
- **End to end (100 µs):** the three cones are most of it (see the cones).
- **200x clarabel:** the QP alone is 300x to 650x faster than clarabel on
  the same rows; the target compares the whole solve, assembly included,
  so it is bounded by the assembly as the transitions are.
""")


def main():
    base, times_path, counts_path, tree = sys.argv[1:5]
    times = read_tsv(times_path, header=True)
    counts = read_tsv(counts_path, header=False)

    out = []
    w = out.append
    w("# Benchmarks")
    w("")
    w("Regenerated by `bash tests/benches/run.sh` (this file is its output: do not edit).")
    w("Every case runs on this tree's kernel and on the baseline's in one process,")
    w("in alternating rounds (median of 15 rounds of about 2 ms each), so a ratio")
    w("is measured under one machine load; the instruction counts (valgrind")
    w("callgrind, per call) are repeatable where the times are not. Clarabel runs")
    w("the same QP (same rows, same objective, default settings) in the same")
    w("process.")
    w("")
    w(f"- this tree: {tree}; baseline: {base}")
    w(f"- machine: {cpu()}, {os.cpu_count()} cores, {memory_gib()}; {sh('rustc', '-V')}")
    w(f"- {sh('date', '-u', '+%Y-%m-%d %H:%M UTC')}")
    w("")
    instruction_targets(w, counts)
    reference_targets(w, counts)
    targets(w, times)
    limits(w, times, counts)
    groups = {}
    for name, values in times.items():
        groups.setdefault(group(name), []).append((name, values))
    for title, cases in groups.items():
        w(f"## {title}")
        w("")
        with_clarabel = any(num(v[2]) for _, v in cases if len(v) > 2)
        header = "| case | baseline µs | this tree µs | speed-up | instructions baseline | this tree | ratio |"
        rule = "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"
        if with_clarabel:
            header += " clarabel µs | clarabel / this tree |"
            rule += " ---: | ---: |"
        w(header)
        w(rule)
        for name, values in cases:
            tb, tn = num(values[0]), num(values[1])
            tc = num(values[2]) if len(values) > 2 else None
            cb, cn = (num(v) for v in (counts.get(name, ["", ""]) + ["", ""])[:2])
            cells = [
                name,
                us(tb),
                us(tn),
                ratio(tb, tn),
                f"{cb:,.0f}" if cb else "-",
                f"{cn:,.0f}" if cn else "-",
                ratio(cb, cn) if cb and cn else "-",
            ]
            if with_clarabel:
                cells += [us(tc), ratio(tc, tn)]
            w("| " + " | ".join(cells) + " |")
        w("")
    print("\n".join(out))


if __name__ == "__main__":
    main()
