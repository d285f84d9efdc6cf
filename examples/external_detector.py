#!/usr/bin/env python3
"""An external grasp detector for vgrasp (docs/external_detector.md), in Python with numpy only.

It is a baseline to copy, not a method: top-down grasps at the highest local maxima of the cloud,
the closing direction across the narrow side of the points around each maximum. Run it as

    vgrasp experiment --external ext-topdown="/usr/bin/python3 examples/external_detector.py" \
        --backgrounds tabletop --rounds 2

The protocol: one JSON object per line on stdin and stdout. vgrasp sends "hello" once (gripper,
workspace, stage), we answer {"type": "ready"}; then per observation it sends the files' paths
(depth .npy per camera with intrinsics and T_world_cam, the cloud as .npy and .pcd, the arm's
joints) and we answer {"type": "grasps", "id": ..., "grasps": [...]}, best first. End of input
means stop. Anything for people goes to stderr (vgrasp passes it through).
"""
import json
import sys

import numpy as np

CELL = 0.015        # m, grid of the local maxima
NEIGHBOURS = 0.03   # m, radius (xy) of the points that decide the closing direction
BELOW_TOP = 0.02    # m, how far the fingertips go below the top point
MAX_GRASPS = 30


def hand_pose(centre_xy, closing_xy, tip_z, depth):
    """T_world_hand (4x4) of a top-down grasp: x (approach) points down, y is the closing
    direction, z = x cross y; the origin (palm centre) is `depth` above the fingertips."""
    x = np.array([0.0, 0.0, -1.0])
    y = np.array([closing_xy[0], closing_xy[1], 0.0])
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, y, z
    T[:3, 3] = [centre_xy[0], centre_xy[1], tip_z + depth]
    return T


def detect(points, gripper, min_tip_height):
    grasps = []
    pts = points[points[:, 2] > 0.01]  # above the table
    if len(pts) == 0:
        return grasps
    order = np.argsort(-pts[:, 2], kind="stable")
    cells = np.floor(pts[order, :2] / CELL).astype(np.int64)
    _, first = np.unique(cells, axis=0, return_index=True)
    tops = pts[order[np.sort(first)]]  # the highest point of each cell, highest first
    aperture = gripper["max_aperture"]
    for top in tops[: 4 * MAX_GRASPS]:
        near = pts[(np.linalg.norm(pts[:, :2] - top[:2], axis=1) < NEIGHBOURS)
                   & (pts[:, 2] > top[2] - 0.04)]
        if len(near) < 10:
            continue
        xy = near[:, :2] - near[:, :2].mean(axis=0)
        _, vecs = np.linalg.eigh(np.cov(xy.T))
        for axis in (vecs[:, 0], vecs[:, 1]):  # the narrow side first
            along = xy @ axis
            width = float(along.max() - along.min())
            if width < aperture - 0.01:
                centre = near[:, :2].mean(axis=0) + axis * 0.5 * (along.max() + along.min())
                tip_z = max(float(top[2]) - BELOW_TOP, min_tip_height + 0.005)
                T = hand_pose(centre, axis, tip_z, gripper["depth"])
                grasps.append({"T_world_hand": T.tolist(), "width": width,
                               "score": float(top[2])})
                break
        if len(grasps) >= MAX_GRASPS:
            break
    return grasps


def main():
    hello = None
    for line in sys.stdin:
        msg = json.loads(line)
        if msg["type"] == "hello":
            hello = msg
            print(f"external_detector.py: stage {msg['stage']}", file=sys.stderr)
            reply = {"type": "ready"}
        elif msg["type"] == "observation":
            points = np.load(msg["cloud"]).astype(np.float64).reshape(-1, 3)
            grasps = detect(points, hello["gripper"], hello["min_tip_height"])
            reply = {"type": "grasps", "id": msg["id"], "grasps": grasps}
        else:
            reply = {"type": "error", "message": f"unknown message type {msg['type']!r}"}
        sys.stdout.write(json.dumps(reply) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
