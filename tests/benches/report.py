"""Writes tests/results/BENCHMARKS.md from croc-compare's measurements.

usage: python3 report.py BASELINE_REV times.tsv counts.tsv TREE > BENCHMARKS.md
(run.sh calls it; see there).
"""

import os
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
