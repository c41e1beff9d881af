"""Solve the shipped walking step and plot its centre-of-mass path.

    python croc-py/examples/walking_step.py [OUT.png]

Draws the CoM path seen from above, with its control points, and its height
against time with each phase's span shaded, into OUT.png (default
walking_step.png).
"""

import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import croc

out = sys.argv[1] if len(sys.argv) > 1 else "walking_step.png"

answer = croc.solve(croc.Scenario())  # the shipped flat-ground walking step
if not answer.feasible:
    sys.exit(f"the walking step came out {answer.status}")

t = np.linspace(0.0, answer.duration, 200)
c = answer.curve(t)

fig, (top, side) = plt.subplots(1, 2, figsize=(10, 4))
top.plot(c[:, 0], c[:, 1], label="CoM path")
top.plot(*answer.control_points[:, :2].T, "o--", alpha=0.5, label="control points")
top.set(xlabel="x (m)", ylabel="y (m)", title="top view", aspect="equal")
top.legend()

side.plot(t, c[:, 2])
for i, piece in enumerate(answer.phases):
    side.axvspan(piece["t_min"], piece["t_max"], alpha=0.1 * (1 + i % 2))
side.set(xlabel="t (s)", ylabel="z (m)", title=f"height (cost {answer.cost:.3g} m^2/s^3)")

fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"{answer.status}, durations {answer.durations.tolist()} s: wrote {out}")
