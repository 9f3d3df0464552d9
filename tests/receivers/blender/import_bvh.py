"""Run by Blender: imports a BVH with Blender's own importer and prints, per sampled frame, every
joint's head position (Blender units) as JSON lines {"frame": f, "joints": {name: [x, y, z]}}.
   blender -b --factory-startup --python import_bvh.py -- TAKE.bvh STEP
Blender 3.4's importer opens the file with mode 'rU', which Python 3.11 refuses; the open it calls is
wrapped to drop the 'U' (docs/receivers.md says so for users)."""
import builtins
import json
import sys

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
path, step = args[0], int(args[1])
_open = builtins.open


def _open_without_u(file, mode="r", *a, **k):
    return _open(file, mode.replace("U", ""), *a, **k)


builtins.open = _open_without_u
try:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True, update_scene_duration=True)
finally:
    builtins.open = _open
arm = next(o for o in bpy.data.objects if o.type == "ARMATURE")
scene = bpy.context.scene
for f in range(scene.frame_start, scene.frame_end + 1, step):
    scene.frame_set(f)
    joints = {b.name: list(arm.matrix_world @ b.head) for b in arm.pose.bones}
    print(json.dumps({"frame": f, "joints": joints}))
