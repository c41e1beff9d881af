#!/usr/bin/env bash
# The ground truth's smoke run (CI): 20 random cases of CONSERVATIVENESS.md's
# baseline, written by the Rust side with croc's answers, posed as the full
# centroidal NLP (centroidal.py) and solved by IPOPT. Fails when a curve croc
# proves feasible is not feasible for the NLP as it stands (to 1e-6), or when
# IPOPT started from it does not converge. The full benchmark is
# ground_truth.py (tests/results/GROUND_TRUTH.md).
#
# The venv is made under target/ (once: remade when requirements.txt changes),
# with casadi, numpy and scipy pinned; the first run needs the package index.
set -euo pipefail
cd "$(dirname "$0")/../../.."
venv=target/nlp-venv
stamp="$venv/.requirements"
if [ ! -x "$venv/bin/python" ] || ! cmp -s tests/measure/nlp/requirements.txt "$stamp"; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r tests/measure/nlp/requirements.txt
  cp tests/measure/nlp/requirements.txt "$stamp"
fi
mkdir -p target/nlp
cargo run --quiet --release -p croc-tests --bin measure -- ground-truth-cases target/nlp/smoke.jsonl 20
"$venv/bin/python" tests/measure/nlp/ground_truth.py smoke target/nlp/smoke.jsonl --count 20
