"""A straightforward BVH loader in Python with numpy, written as the baseline of
bench/python/python_bench.py: the way popular Python BVH loaders work (the hierarchy parsed line
by line in Python, the frame lines split into floats), with the Euler-to-quaternion conversion
vectorized in numpy rather than looped per frame, so the baseline is as fast as such a loader
reasonably gets.

Conventions as mocapdb's (format/quaternion.h): quaternions w, x, y, z; channels c1 c2 c3
compose as R = R_c1 * R_c2 * R_c3; canonical w >= 0."""

import numpy as np

_AXES = {"X": 0, "Y": 1, "Z": 2}


def _hamilton(a, b):
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def load_bvh(path):
    """Returns (names, parents, offsets, frame_time, rotations (frames, joints, 4) float32,
    root (frames, 3) float32)."""
    with open(path) as handle:
        lines = handle.read().splitlines()
    names, parents, offsets, channels = [], [], [], []
    stack, i = [], 0
    while not lines[i].strip().upper().startswith("MOTION"):
        words = lines[i].split()
        i += 1
        if not words:
            continue
        keyword = words[0].upper()
        if keyword in ("ROOT", "JOINT"):
            parents.append(stack[-1] if stack else -1)
            names.append(" ".join(words[1:]))
            stack.append(len(names) - 1)
            channels.append([])
            offsets.append(None)
        elif keyword == "END":
            stack.append(None)
        elif keyword == "OFFSET" and stack[-1] is not None:
            offsets[stack[-1]] = [float(v) for v in words[1:4]]
        elif keyword == "CHANNELS":
            channels[stack[-1]] = words[2:]
        elif keyword == "}":
            stack.pop()
    frame_count = int(lines[i + 1].split(":")[1])
    frame_time = float(lines[i + 2].split(":")[1])
    data = np.array([line.split() for line in lines[i + 3:i + 3 + frame_count] if line.strip()],
                    dtype=np.float64)
    rotations = np.zeros((data.shape[0], len(names), 4))
    rotations[:, :, 0] = 1.0
    root = np.zeros((data.shape[0], 3))
    column = 0
    for joint, joint_channels in enumerate(channels):
        q = None
        for name in joint_channels:
            values = data[:, column]
            column += 1
            axis = _AXES[name[0].upper()]
            if name.lower().endswith("position"):
                if joint == 0:
                    root[:, axis] = values
                continue
            half = np.radians(values) * 0.5
            axis_q = np.zeros((values.shape[0], 4))
            axis_q[:, 0] = np.cos(half)
            axis_q[:, 1 + axis] = np.sin(half)
            q = axis_q if q is None else _hamilton(q, axis_q)
        if q is not None:
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            q[q[:, 0] < 0] *= -1.0
            rotations[:, joint] = q
    return (names, np.array(parents), np.array(offsets, dtype=np.float32), frame_time,
            rotations.astype(np.float32), root.astype(np.float32))
