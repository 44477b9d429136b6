# Turns BVH files into FBX, Collada and glTF binary (.glb) with Blender's own BVH importer and
# its FBX, Collada and glTF exporters, as an animator's pipeline would. Run headless:
#   blender -b --factory-startup --python-exit-code 1 -P blender_convert.py -- [--z-up] [--glb-only]
#       OUT_DIR IN.bvh...
# For each IN.bvh it writes OUT_DIR/STEM.fbx, OUT_DIR/STEM.dae and OUT_DIR/STEM.glb (with
# --z-up also OUT_DIR/STEM-zup.fbx, exported Z-up with +Y forward, to test the FBX axis rule,
# and OUT_DIR/STEM-units.fbx, whose UnitScaleFactor says a metre, to test the unit rule;
# with --glb-only the .glb alone, for timing Blender's BVH to glb conversion) and prints a line
#   converted STEM SECONDS
# with the seconds spent in Blender's import and exports for that file (Blender's start is not
# included; time the whole command for that).
#
# The settings are the ones that keep the motion comparable frame by frame with the BVH:
# - BVH import at scale 1 (one BVH unit becomes one Blender unit, a metre), Blender's default
#   axes (BVH Y-up to Blender Z-up), the scene's frame rate set from the BVH's Frame Time, so
#   frame i of the BVH is scene frame 1 + i, and the scene ends at the BVH's last frame.
# - FBX export of the armature only, Y-up (-Z forward, Blender's default), unit scale applied
#   (Blender writes UnitScaleFactor 1, centimetres, and scales the armature by 100), no leaf
#   bones, every frame baked, no key simplification (a simplified curve would move the joints
#   by up to its error).
# - glb export Y-up (the glTF rule), every frame sampled, no animation optimisation.
import os
import sys
import time

import bpy
from io_anim_bvh import import_bvh

# Debian's Blender 3.4.1 runs on Python 3.11, which removed open()'s 'U' mode, but its BVH
# importer still opens files with 'rU' ("ValueError: invalid mode: 'rU'"). Give that module an
# open() without the 'U'; nothing else of Blender is changed.
import_bvh.open = lambda path, mode='r', *rest, **named: open(path, mode.replace('U', ''),
                                                               *rest, **named)


def clear_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def export_fbx(path, axis_forward, axis_up, scale_options='FBX_SCALE_NONE'):
    bpy.ops.export_scene.fbx(filepath=path, object_types={'ARMATURE'}, add_leaf_bones=False,
                             apply_scale_options=scale_options,
                             bake_anim=True, bake_anim_use_all_actions=False,
                             bake_anim_use_nla_strips=False, bake_anim_force_startend_keying=True,
                             bake_anim_simplify_factor=0.0, apply_unit_scale=True,
                             axis_forward=axis_forward, axis_up=axis_up)


def convert(bvh_path, out_dir, z_up, glb_only):
    stem = os.path.splitext(os.path.basename(bvh_path))[0]
    clear_scene()
    start = time.perf_counter()
    bpy.ops.import_anim.bvh(filepath=bvh_path, global_scale=1.0, update_scene_fps=True,
                            update_scene_duration=True, rotate_mode='NATIVE')
    # The importer makes the scene one frame longer than the BVH (frame_end = start + count);
    # the FBX exporter bakes the scene's range, so end it at the action's last frame.
    scene = bpy.context.scene
    scene.frame_end = int(bpy.context.object.animation_data.action.frame_range[1])
    if not glb_only:
        export_fbx(os.path.join(out_dir, stem + ".fbx"), axis_forward='-Z', axis_up='Y')
        # Collada: Blender's own exporter, the armature's animation as a matrix per bone and
        # frame, Z-up as Blender is (the file says so in <up_axis>).
        bpy.ops.wm.collada_export(filepath=os.path.join(out_dir, stem + ".dae"),
                                  include_animations=True, sampling_rate=1,
                                  keep_keyframes=False)
    if z_up and not glb_only:
        export_fbx(os.path.join(out_dir, stem + "-zup.fbx"), axis_forward='Y', axis_up='Z')
        # The unit in the file's UnitScaleFactor (100: a metre) instead of the armature's scale.
        export_fbx(os.path.join(out_dir, stem + "-units.fbx"), axis_forward='-Z', axis_up='Y',
                   scale_options='FBX_SCALE_UNITS')
    bpy.ops.export_scene.gltf(filepath=os.path.join(out_dir, stem + ".glb"), export_format='GLB',
                              export_yup=True, export_animations=True,
                              export_force_sampling=True, export_optimize_animation_size=False,
                              export_frame_step=1)
    print("converted %s %.6f" % (stem, time.perf_counter() - start), flush=True)


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(args) < 2:
        raise SystemExit("usage: blender -b --factory-startup --python-exit-code 1 -P "
                         "blender_convert.py -- [--z-up] [--glb-only] OUT_DIR IN.bvh...")
    z_up = "--z-up" in args
    glb_only = "--glb-only" in args
    args = [arg for arg in args if arg not in ("--z-up", "--glb-only")]
    out_dir = args[0]
    os.makedirs(out_dir, exist_ok=True)
    for bvh_path in args[1:]:
        convert(bvh_path, out_dir, z_up, glb_only)


main()
