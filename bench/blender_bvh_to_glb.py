"""Blender's own BVH -> glb conversion, the yardstick of `mocapdb convert --to glb`
(bench/REPORT.md, "Convert"). Run headless:
    blender -b --factory-startup --python bench/blender_bvh_to_glb.py -- OUT_DIR IN.bvh...
Each file: an empty scene, Blender's BVH importer (scale 0.01: centimetres to metres, or the
scale given by MOCAPDB_BLENDER_SCALE), its glTF exporter (GLB, animations on). Prints the
seconds each file took inside Blender and the total; the process's start is timed outside."""

import builtins
import os
import sys
import time

import bpy

# Debian's Blender 3.4 runs on Python 3.11, which dropped open()'s 'U' mode; its BVH importer
# still asks for 'rU' ("ValueError: invalid mode: 'rU'"). The same file read in 'r' mode.
_open = builtins.open
builtins.open = lambda file, mode="r", *a, **k: _open(file, mode.replace("U", ""), *a, **k)

args = sys.argv[sys.argv.index("--") + 1:]
out_dir, inputs = args[0], args[1:]
scale = float(os.environ.get("MOCAPDB_BLENDER_SCALE", "0.01"))
total = 0.0
for path in inputs:
    started = time.perf_counter()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_anim.bvh(filepath=path, global_scale=scale, update_scene_fps=True,
                            update_scene_duration=True)
    name = os.path.splitext(os.path.basename(path))[0]
    bpy.ops.export_scene.gltf(filepath=os.path.join(out_dir, name + ".glb"), export_format="GLB",
                              export_animations=True)
    seconds = time.perf_counter() - started
    total += seconds
    print(f"blender: {name}: {seconds:.3f} s")
print(f"blender: {len(inputs)} files in {total:.3f} s inside Blender")
