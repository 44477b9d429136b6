"""BVH text for tests and benchmarks: a chain skeleton whose every joint moves.

The corpus of `mocapdb generate` keeps hips, fingers and thumbs constant, as CMU data does, and a
constant joint is stored once, so such motions never give one strided (frames, joints, 4) view.
This writer makes motions in which every joint varies, to test and time that view.
"""

import math


def chain_bvh(joints: int, frames: int, frame_time: float = 1.0 / 120.0, seed: int = 1) -> str:
    """A BVH text: a root with position and ZYX rotation channels, then a chain of
    `joints - 1` joints with ZYX rotations, every angle a distinct smooth wave."""
    lines = ["HIERARCHY", "ROOT Hips", "{", "  OFFSET 0 0 0",
             "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation"]
    for j in range(1, joints):
        indent = "  " * j
        lines += [f"{indent}JOINT J{j}", f"{indent}{{", f"{indent}  OFFSET 0 {1.5 + j % 3} 0",
                  f"{indent}  CHANNELS 3 Zrotation Yrotation Xrotation"]
    indent = "  " * joints
    lines += [f"{indent}End Site", f"{indent}{{", f"{indent}  OFFSET 0 1 0", f"{indent}}}"]
    for j in range(joints - 1, -1, -1):
        lines.append("  " * j + "}")
    lines += ["MOTION", f"Frames: {frames}", f"Frame Time: {frame_time:.7f}"]
    for f in range(frames):
        t = f * frame_time
        values = [10.0 * math.sin(0.5 * t + seed), 90.0, 20.0 * t]
        for j in range(joints):
            phase = 0.37 * j + 0.11 * seed
            values += [30.0 * math.sin(2.1 * t + phase), 20.0 * math.sin(1.3 * t + 2 * phase),
                       25.0 * math.cos(1.7 * t + phase)]
        lines.append(" ".join(f"{v:.5f}" for v in values))
    return "\n".join(lines) + "\n"
