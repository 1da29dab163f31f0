"""Plans a grasp of the bundled glass sample from numpy arrays and prints the top grasp.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/plan_glass.py
"""
import os

import numpy as np

import graspga

SAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "samples", "glass")

# Arrays as a robot stack has them: depth in metres (H x W), K (3 x 3, pixels), colour (H x W x 3).
depth = graspga.load_depth(os.path.join(SAMPLE, "depth.png"))
K = graspga.load_intrinsics(os.path.join(SAMPLE, "camera_info.yaml"))
rgb = graspga.load_rgb(os.path.join(SAMPLE, "rgb.png"))

planner = graspga.Planner(hand="barrett", seed=1)  # built once; any `graspga plan` option by name
try:
    result = planner.plan(depth, K=K, rgb=rgb)
except graspga.NoPregraspError as e:
    print("no grasp:", e, *e.result.diagnosis, sep="\n  ")
    raise SystemExit(e.exit_code)

best = result.grasps[0]
np.set_printoptions(precision=4, suppress=True)
print("status:", result.status, "(" + "; ".join(result.warnings) + ")" if result.warnings else "")
print("top grasp: Q = {:.1f} mm, {}".format(best.q_mm, "force closure, epsilon {:.3f}".format(best.closed.epsilon)
                                            if best.closed.force_closure else "no force closure"))
print("hand base in the camera frame (X_CB, metres):")
print(best.pose_camera)
print("DOF (rad):", {k: round(v, 3) for k, v in best.dof_values.items()})
print("closed DOF (rad):", {k: round(v, 3) for k, v in best.closed.dof_values.items()})
