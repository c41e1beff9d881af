"""A walking step and a zero-step capture of the Talos humanoid, its
contacts taken from the robot model as a planner holds them.

    python croc-py/examples/talos.py [OUT.png]

Needs pinocchio and example-robot-data's loaders
(`pip install -r croc-py/requirements-robot.txt`). From the model at its
half-sitting configuration it takes:

- the mass (the sum of the links') and the centre of mass;
- each sole's placement (the frames `left_sole_link`, `right_sole_link`, a
  pinocchio `SE3`) and its size: the extent of the foot's collision mesh
  in the sole's frame, whose bottom face is the sole.

The soles go to croc as they are, `{"rectangle": {"placement": se3, ...}}`:
no centre or normal is worked out by hand. Then:

1. a walking step: both feet, the left one alone, both with the right
   foot 0.25 m ahead (its placement moved in the world), the CoM from its
   half-sitting position to above the middle of the new stance;
2. a zero-step capture on both feet, the CoM pushed forward at 0.25 m/s:
   can Talos come to rest without a step? (At 0.5 m/s it cannot: its
   capture point is past the toes.)

Both are solved, the rectangles croc builds are checked against the
corners pinocchio gives, and the answers are plotted into OUT.png
(default talos.png): each phase's soles and the CoM path from above, and
the CoM height against time.
"""

import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin
import example_robot_data

import croc

out = sys.argv[1] if len(sys.argv) > 1 else "talos.png"

talos = example_robot_data.load("talos")
model, data = talos.model, talos.model.createData()
q = model.referenceConfigurations["half_sitting"]
mass = pin.computeTotalMass(model)
com = pin.centerOfMass(model, data, q)
pin.framesForwardKinematics(model, data, q)
pin.updateGeometryPlacements(model, data, talos.collision_model, talos.collision_data, q)


def sole(side):
    """The sole of foot `side` ("left", "right") as croc's rectangle: its
    placement in the world (the sole frame moved to the middle of the foot's
    outline) and its length (along the frame's x) and width (along y)."""
    frame = model.getFrameId(f"{side}_sole_link")
    oMsole = data.oMf[frame]
    # The foot's collision mesh, the one attached to the sole's parent joint.
    joint = model.frames[frame].parentJoint
    (foot,) = [
        (g, talos.collision_data.oMg[k])
        for k, g in enumerate(talos.collision_model.geometryObjects)
        if g.parentJoint == joint
    ]
    geometry, oMg = foot
    geometry.geometry.computeLocalAABB()
    box = geometry.geometry.aabb_local
    corners = np.array(
        [[x, y, z] for x in (box.min_[0], box.max_[0]) for y in (box.min_[1], box.max_[1]) for z in (box.min_[2], box.max_[2])]
    )
    # The mesh's bounding box in the sole's frame: its x and y extent is the
    # sole's outline (its bottom is the sole plane, z = 0).
    in_sole = np.array([oMsole.actInv(oMg.act(c)) for c in corners])
    low, high = in_sole.min(axis=0), in_sole.max(axis=0)
    assert abs(low[2]) < 1e-3, f"the {side} foot's mesh does not end at its sole ({low[2]:.4f} m)"
    middle = pin.SE3(np.eye(3), np.array([(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, 0.0]))
    return oMsole * middle, high[0] - low[0], high[1] - low[1]


def contact(placement, length, width):
    return {"rectangle": {"placement": placement, "length": length, "width": width}, "mu": 0.5}


(left, length, width), (right, _, _) = sole("left"), sole("right")
step = pin.SE3(np.eye(3), np.array([0.25, 0.0, 0.0])) * right  # the right foot moved 0.25 m ahead
print(f"Talos at half-sitting: {mass:.2f} kg, CoM {np.round(com, 4).tolist()} m, soles {length:.4f} x {width:.4f} m")

height = com[2] - left.translation[2]
kinematics = {"A": [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]], "b": [com[2] + 0.05, com[2] - 0.15]}
goal = (left.translation + step.translation) / 2 + [0.0, 0.0, height]
walk = croc.Scenario(
    robot={"mass": mass},
    problem={
        "kind": "transition",
        "constraints": ["init_pos", "init_vel", "init_acc", "end_pos", "end_vel", "end_acc"],
        "cost": "acceleration",
        "durations": [[0.4, 0.6, 0.4], [0.6, 0.8, 0.6], [0.8, 1.0, 0.8]],
    },
    init={"c": com},
    goal={"c": goal},
    phase=[
        {"contacts": [contact(left, length, width), contact(right, length, width)], "kinematics": kinematics},
        {"contacts": [contact(left, length, width)], "kinematics": kinematics},
        {"contacts": [contact(left, length, width), contact(step, length, width)], "kinematics": kinematics},
    ],
)
capture = croc.Scenario(
    robot={"mass": mass},
    problem={
        "kind": "zero_step",
        "constraints": ["init_pos", "init_vel"],
        "cost": "acceleration",
        "durations": [[0.6], [1.0], [1.5]],
    },
    init={"c": com, "dc": [0.25, 0.0, 0.0]},
    phase=[{"contacts": [contact(left, length, width), contact(right, length, width)]}],
)

# The rectangles croc built are the soles pinocchio places: each corner is
# the sole frame's (+-length/2, +-width/2, 0) in the world.
for placement, corners in zip([left, right], walk.contacts(0)):
    expected = [placement.act(np.array([sx * length / 2, sy * width / 2, 0.0])) for sx, sy in [(1, 1), (-1, 1), (-1, -1), (1, -1)]]
    distance = max(min(np.linalg.norm(c - e) for c in corners) for e in expected)
    assert distance < 1e-12, f"a sole's corner is {distance} m from pinocchio's"

walking, captured = croc.solve(walk), croc.solve(capture)
pushed = croc.solve(capture.replace(init={"dc": [0.5, 0.0, 0.0]}))
for name, answer in [
    ("walking step", walking),
    ("zero-step capture at 0.25 m/s", captured),
    ("zero-step capture at 0.5 m/s", pushed),
]:
    cost = "" if answer.cost is None else f", cost {answer.cost:.3g}"
    print(f"{name}: {answer.status}, durations {answer.durations.tolist()} s{cost}")
if not (walking.feasible and captured.feasible and pushed.status == "infeasible"):
    sys.exit("Talos's answers are not the expected ones (a feasible step and capture, an infeasible push)")

PHASE_COLOURS = plt.rcParams["axes.prop_cycle"].by_key()["color"][1:]
fig, (top, capture_top, heights) = plt.subplots(1, 3, figsize=(15, 4.8), gridspec_kw={"width_ratios": [1.3, 1, 1.2]})
for view, scenario, answer, title in [
    (top, walk, walking, "walking step, from above"),
    (capture_top, capture, captured, "zero-step capture, from above"),
]:
    drawn = []
    for i in range(scenario.phases):
        colour = PHASE_COLOURS[i % len(PHASE_COLOURS)]
        for k, corners in enumerate(scenario.contacts(i)):
            # A foot held over several phases: each later phase drawn a
            # little inside the one before, so that none hides another.
            earlier = sum(np.array_equal(corners, d) for d in drawn)
            drawn.append(corners)
            inset = corners.mean(axis=0) + (corners - corners.mean(axis=0)) * (1 - 0.08 * earlier)
            outline = np.vstack([inset, inset[:1]])
            view.plot(outline[:, 0], outline[:, 1], color=colour, lw=1.5, label=f"phase {i} soles" if k == 0 else None)
    if answer.feasible:
        c = answer.curve(np.linspace(0.0, answer.duration, 200))
        view.plot(c[:, 0], c[:, 1], color="black", lw=2, label="CoM path")
    view.plot(*com[:2], "k+", ms=10, label="CoM at half-sitting")
    view.set(title=f"{title}: {answer.status}", xlabel="x (m)", ylabel="y (m)")
    view.set_aspect("equal", adjustable="datalim")
    view.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.15), ncol=2, frameon=False)
for answer, label in [(walking, "walking step"), (captured, "zero-step capture")]:
    if answer.feasible:
        t = np.linspace(0.0, answer.duration, 200)
        heights.plot(t, answer.curve(t)[:, 2], label=f"{label} ({answer.durations.sum():.1f} s)")
heights.set(title="CoM height", xlabel="t (s)", ylabel="z (m)")
heights.legend(fontsize=8)
fig.suptitle(f"Talos ({mass:.1f} kg), contacts from its model's sole frames")
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
