#!/usr/bin/env bash
# Regenerates tests/results/BENCHMARKS.md: every benchmark case on this
# tree's kernel and on a baseline revision's, in one process, alternating
# rounds (croc-compare time), plus valgrind instruction counts per call of
# each case on both sides (repeatable where timings on a shared machine are
# not), plus clarabel on the same rows.
#
#   bash tests/benches/run.sh [BASELINE_REV]     (default: tests/benches/BASELINE)
#   bash tests/benches/run.sh --check            (CI: builds it, and checks that
#                                                 both kernels answer the QP cases alike)
#
# Needs valgrind (Debian: apt install valgrind) for the counts; without it
# the file has the timings only. Takes about five minutes.
set -euo pipefail
root=$(git rev-parse --show-toplevel)
cd "$root"
check=false
if [ "${1:-}" = "--check" ]; then check=true; shift; fi
base=${1:-$(cat tests/benches/BASELINE)}
if ! git cat-file -e "$base^{commit}" 2> /dev/null; then
    echo "baseline $base is not in this clone (a shallow clone?)" >&2
    if $check; then echo "benchmark check skipped" >&2; exit 0; fi
    exit 1
fi
base=$(git rev-parse --short "$base")
# What is measured: this tree as it is now.
tree=$(git rev-parse --short HEAD)
# (The file this writes does not count: a run after another changes only it.)
if [ -n "$(git status --porcelain --untracked-files=no -- . ':!tests/results/BENCHMARKS.md')" ]; then tree="$tree with uncommitted changes"; fi
out=target/compare
dir=target/baseline

# The baseline's sources, as a tree of their own. Cargo refuses two
# packages of one name and version in one build, so the baseline's
# versions get a pre-release tag.
rm -rf "$dir" && mkdir -p "$dir" "$out"
git archive "$base" | tar -x -C "$dir"
find "$dir" -name Cargo.toml -exec sed -i 's/"0\.1\.0"/"0.1.0-base"/g' {} +
# The archive's files carry the commit's times, older than a build of
# another baseline at the same path: cargo would keep that build. Fresh
# times make it rebuild what changed.
find "$dir" -type f -exec touch {} +

cargo build --release --manifest-path tests/benches/compare/Cargo.toml --target-dir "$out"
bin=$out/release/croc-compare
if $check; then
    "$bin" qp
    "$bin" list > /dev/null
    exit 0
fi

echo "timing (alternating rounds)..." >&2
"$bin" time > "$out/times.tsv"

: > "$out/counts.tsv"
if command -v valgrind > /dev/null; then
    echo "counting instructions..." >&2
    # Per call: the difference between 3 calls and 1, over 2 (set-up cancels).
    count() {
        valgrind --tool=callgrind --toggle-collect='*batch*' --callgrind-out-file=/dev/null \
            "$bin" count "$1" "$2" "$3" 2>&1 | sed -n 's/.*refs: *//p' | tr -d ,
    }
    # (Not the batch cases: their work runs on threads callgrind's toggle
    # does not follow; they are there for the threads' speed-up.)
    "$bin" list | grep -v '^batch:' | while IFS= read -r case; do
        line="$case"
        for side in base new; do
            one=$(count "$side" "$case" 1)
            three=$(count "$side" "$case" 3)
            line="$line	$(( (three - one) / 2 ))"
        done
        printf '%s\n' "$line" >> "$out/counts.tsv"
    done
fi

python3 tests/benches/report.py "$base" "$out/times.tsv" "$out/counts.tsv" "$tree" > tests/results/BENCHMARKS.md
echo "wrote tests/results/BENCHMARKS.md" >&2
