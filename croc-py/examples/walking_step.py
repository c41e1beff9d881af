"""Solve a scenario (the shipped walking step by default) and plot it.

    python croc-py/examples/walking_step.py [OUT.png] [SCENARIO.toml]

Draws into OUT.png (default walking_step.png):

- from above, each phase's contacts and support polygon (the convex hull
  of its contact points), coloured by phase, with the CoM path and the
  curve's control points;
- from the side (x, z), the same;
- x, y and z, the velocity and the acceleration against time, each phase's
  span shaded and labelled.
"""

import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import croc

out = sys.argv[1] if len(sys.argv) > 1 else "walking_step.png"
scenario = croc.Scenario.load(sys.argv[2]) if len(sys.argv) > 2 else croc.Scenario()
answer = croc.solve(scenario)
if not answer.feasible:
    sys.exit(f"the scenario came out {answer.status}")

PHASE_COLOURS = plt.rcParams["axes.prop_cycle"].by_key()["color"][1:]
# Support polygons of successive phases overlap (the stance foot is in all
# three of a step): each is hatched in its own direction as well as tinted,
# so that one drawn over another still shows both.
PHASE_HATCHES = ["//", "\\\\", "||", "--", "xx", ".."]


def hull(points):
    """The convex hull of 2-D points, counter-clockwise (monotone chain)."""
    pts = sorted(set(map(tuple, np.round(points, 12))))
    if len(pts) < 3:
        return np.array(pts)

    def turn(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def half(seq):
        chain = []
        for p in seq:
            while len(chain) >= 2 and turn(chain[-2], chain[-1], p) <= 0:
                chain.pop()
            chain.append(p)
        return chain[:-1]

    return np.array(half(pts) + half(pts[::-1]))


def phase_name(i):
    count = len(scenario.contacts(i))
    support = {0: "flight", 1: "one contact"}.get(count, f"{count} contacts")
    return f"phase {i}: {support}"


t = np.linspace(0.0, answer.duration, 400)
c, dc, ddc = answer.curve(t), answer.dcurve(t), answer.ddcurve(t)

fig = plt.figure(figsize=(12, 9))
grid = fig.add_gridspec(3, 2, height_ratios=[1.3, 1, 1])
top, side = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
position, velocity, acceleration = (fig.add_subplot(grid[1, :]), fig.add_subplot(grid[2, 0]), fig.add_subplot(grid[2, 1]))

# The views: contacts and support polygons per phase, then the CoM.
for i in range(scenario.phases):
    colour = PHASE_COLOURS[i % len(PHASE_COLOURS)]
    contacts = scenario.contacts(i)
    for k, corners in enumerate(contacts):
        outline = np.vstack([corners, corners[:1]])
        top.plot(outline[:, 0], outline[:, 1], color=colour, lw=1.0)
        side.plot(outline[:, 0], outline[:, 2], color=colour, lw=1.0)
    if contacts:
        polygon = hull(np.vstack(contacts)[:, :2])
        top.fill(polygon[:, 0], polygon[:, 1], facecolor=colour, alpha=0.12, edgecolor="none")
        top.fill(
            polygon[:, 0],
            polygon[:, 1],
            facecolor="none",
            edgecolor=colour,
            hatch=PHASE_HATCHES[i % len(PHASE_HATCHES)],
            lw=1.5,
            ls=(2 * i, (4, 2)),
            label=f"{phase_name(i)} (support polygon)",
        )
for view, (a, b), names in [(top, (0, 1), ("x (m)", "y (m)")), (side, (0, 2), ("x (m)", "z (m)"))]:
    view.plot(c[:, a], c[:, b], color="black", lw=2, label="CoM path")
    cp = answer.control_points
    view.plot(cp[:, a], cp[:, b], "o--", color="grey", ms=4, alpha=0.7, label="control points")
    view.set(xlabel=names[0], ylabel=names[1])
    # True scale, the axes' box fitted to the data: widening the limits
    # instead (adjustable="datalim") put a 0.5 m step in a 2 m wide side view.
    view.set_aspect("equal", adjustable="box")
top.set_title("from above: contacts, support polygons and the CoM")
side.set_title("from the side (true scale)")
# Beside the views, not over them: inside, any corner may hold a foot.
top.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.18), ncol=2, frameon=False)

# Against time, the phases shaded and named.
for ax, values, unit, title in [
    (position, c, "m", "position"),
    (velocity, dc, "m/s", "velocity"),
    (acceleration, ddc, "m/s²", "acceleration"),
]:
    for k, axis in enumerate("xyz"):
        ax.plot(t, values[:, k], label=axis)
    for i, piece in enumerate(answer.phases):
        colour = PHASE_COLOURS[i % len(PHASE_COLOURS)]
        ax.axvspan(piece["t_min"], piece["t_max"], color=colour, alpha=0.12)
        if ax is position:
            ax.text((piece["t_min"] + piece["t_max"]) / 2, 1.0, phase_name(i), transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=9)
    ax.set(xlabel="t (s)", ylabel=unit)
    ax.set_title(title, loc="left")
    ax.legend(fontsize=8, loc="upper right")
z = c[:, 2]
position.set_ylim(min(c.min(), 0.0) - 0.05, z.max() + 0.1)

fig.suptitle(
    f"{answer.status}, durations {np.round(answer.durations, 3).tolist()} s, "
    f"cost {answer.cost:.3g} m²/s³ (∫|ddc|² dt)"
)
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"{answer.status}, durations {answer.durations.tolist()} s: wrote {out}")
