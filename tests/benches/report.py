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

    def faster(label, name, factor):
        b, n = t(name, 0), t(name, 1)
        r = b / n if b and n else None
        rows.append((label, f">= {factor}x the baseline", f"{r:.2f}x" if r else "-", r is not None and r >= factor))

    faster("3-phase transition from H, acceleration cost (walking step)", "solve from H: walking_step", 4)
    at_most("the same, absolute", "solve from H: walking_step", 3.5)
    faster("25-degree platform step from H", "solve from H: inclined_platform", 4)
    at_most("the same, absolute", "solve from H: inclined_platform", 5)
    faster("walking step, 6 points per phase", "solve from H: walking_step, 6 points per phase", 4)
    for name in [n for n in times if n.startswith("QP alone: ")]:
        faster(name, name, 2)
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
    w("## Targets (issue 9)")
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
    w("""- **Transitions (4x, 3.5 µs / 5 µs):** the aims leave a few nanoseconds per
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
- **QP alone (2x):** each pass is three multiply-adds and a running
  maximum per row, vectorised; the count of passes is the number of
  active-set changes. Halving it needs a warm start (the previous
  duration's active set in a search), not tried.
- **Cones:** the double description's pair loop (an incidence test per
  pair of rays, about 24,000 pairs for the inclined stance) and the
  incidence rebuild after each insertion dominate. Coplanar points of one
  normal and friction are first reduced to the vertices of their hull
  (two flat feet side by side: 8 points to 4), which leaves stances whose
  contacts differ in normal (the inclined step, the four contacts) at
  full size.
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
