"""Records a live usolver stream headless into a .blend: one armature, one Action, a keyframe per pose.

    blender -b --factory-startup -noaudio --python-exit-code 1 --python receivers/blender/record.py -- \
        --from tcp://127.0.0.1:5551 --seconds 10 -o take.blend [--subject NAME]

Blender's timers do not fire with -b, so this drives the add-on's Session.frame() itself. Prints a
JSON summary ({"poses", "keyframes", "subject", "bones", "output"}) on its last line.
"""
import argparse
import json
import os
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
# In a checkout the Python receiver is built into build/python; installed, it sits in the add-on.
for candidate in (os.environ.get("USOLVER_PYTHON", ""), os.path.join(here, "..", "..", "build", "python")):
    if candidate and os.path.isdir(os.path.join(candidate, "usolver")):
        sys.path.insert(0, os.path.abspath(candidate))
        break

import bpy  # noqa: E402

import usolver_blender  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
parser = argparse.ArgumentParser(prog="record.py")
parser.add_argument("--from", dest="endpoint", default="tcp://127.0.0.1:5551")
parser.add_argument("--seconds", type=float, required=True)
parser.add_argument("--subject", default="")
parser.add_argument("-o", dest="output", required=True)
args = parser.parse_args(argv)

bpy.ops.wm.read_factory_settings(use_empty=True)
session = usolver_blender.Session(args.endpoint, args.subject, record=True)
deadline = time.monotonic() + args.seconds
while time.monotonic() < deadline:
    session.frame(budget=256)
    time.sleep(0.001)
session.frame(budget=100000)
session.finish()
session.close()
if session.armature is None:
    print("record.py: no pose of %s arrived from %s in %.1f s" % (args.subject or "any subject", args.endpoint, args.seconds),
          file=sys.stderr)
    sys.exit(1)
bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.output))
print(json.dumps({"poses": session.poses, "keyframes": session.keyframes, "subject": session.subject,
                  "bones": len(session.armature.pose.bones), "output": os.path.abspath(args.output)}))
