#!/usr/bin/env bash
# Regenerates tests/results/COMPAT.md: croc.compat (the reference's Python
# API answered by croc) against the reference implementation itself
# (hpp-bezier-com-traj 9.0.2 from the package index), the same planner code
# run through both in one process by compat.py, on random zero-step and
# walking-step problems.
#
#   bash tests/benches/reference/run_compat.sh [--problems N] [--seed S]
#
# A measurement, not a test: nothing else runs it. Shares run.sh's venv
# (target/reference-venv); needs network access for pip the first time, and
# builds croc-py from this tree in release (a few minutes the first time).
runner=tests/benches/reference/run_compat.sh
. "$(dirname "$0")/common.sh"
prepare_venv
echo "comparing..." >&2
measure tests/results/COMPAT.md "croc.compat against the reference implementation" \
"The same planner code (\`tests/benches/reference/compat.py\`) runs once with the reference's
modules (\`hpp_bezier_com_traj\`, \`hpp_centroidal_dynamics\`, 9.0.2 from the package index) and
once with \`croc.compat.bezier_com_traj\` and \`croc.compat.centroidal_dynamics\` (croc-py built
from this tree by pip), in one process, on the same random problems." \
    tests/benches/reference/compat.py "$@"
