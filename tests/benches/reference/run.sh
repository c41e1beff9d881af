#!/usr/bin/env bash
# Regenerates tests/results/REFERENCE.md: croc-py against the reference
# implementation (hpp-bezier-com-traj, the C++ library of the paper) on the
# walking step, the 25-degree platform step and the 0-step capture, both
# installed as a user installs them (the PyPI wheels, and croc-py built from
# this tree by pip), timed in one process by compare.py.
#
#   bash tests/benches/reference/run.sh
#
# A benchmark, not a test: nothing else runs it, and it asserts no time.
# Needs network access for pip the first time; takes a few minutes (most of
# it building croc-py in release).
runner=tests/benches/reference/run.sh
. "$(dirname "$0")/common.sh"
prepare_venv
echo "comparing (alternating rounds)..." >&2
measure tests/results/REFERENCE.md "croc-py against the reference implementation" \
"The reference is hpp-bezier-com-traj 9.0.2 from PyPI (with hpp-centroidal-dynamics
and cdd), croc is croc-py built from this tree by pip; both are called from one
Python process (\`tests/benches/reference/compare.py\`), so the times include
each binding's call overhead, as a user pays it." \
    tests/benches/reference/compare.py
