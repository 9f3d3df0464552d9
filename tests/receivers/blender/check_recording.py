"""Run by Blender on a .blend that record.py wrote: the armature's Action must reproduce the stream.
   blender -b OUT.blend --python check_recording.py -- EXPECTED.json
EXPECTED.json: {"joints": [names], "poses": {"<frame>": [[x, y, z] mm per joint]}} (the stream, as the
test's own receiver saw it). Prints one JSON line: keyframes per F-curve, the worst joint distance."""
import json
import sys

import bpy

expected = json.load(open(sys.argv[sys.argv.index("--") + 1]))
arm = next(o for o in bpy.data.objects if o.type == "ARMATURE")
action = arm.animation_data.action
counts = sorted({len(fc.keyframe_points) for fc in action.fcurves})
first = min(int(f) for f in expected["poses"])
worst, checked = 0.0, 0
for frame_text, joints in expected["poses"].items():
    bpy.context.scene.frame_set(1 + int(frame_text) - first)
    for name, p in zip(expected["joints"], joints):
        head = arm.matrix_world @ arm.pose.bones[name].head
        d = ((head.x * 1000 - p[0]) ** 2 + (head.y * 1000 - p[1]) ** 2 + (head.z * 1000 - p[2]) ** 2) ** 0.5
        worst = max(worst, d)
        checked += 1
print(json.dumps({"bones": [b.name for b in arm.pose.bones], "keyframe_counts": counts, "fcurves": len(action.fcurves),
                  "action": action.name, "worst_mm": worst, "checked": checked}))
