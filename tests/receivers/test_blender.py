"""Blender (Debian's blender, headless) as a receiver: record.py records a live stream into a .blend
whose Action reproduces the stream; and usolver-solve's BVH goes through Blender's own importer."""
import json
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import numpy as np

import usolver
from stream_fixture import main, BIN, DEMO, SOURCE, LiveStream

BLENDER = shutil.which("blender")
HERE = os.path.dirname(os.path.abspath(__file__))


def blender(*args, timeout=300):
    r = subprocess.run([BLENDER, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", *args],
                       capture_output=True, text=True, timeout=timeout,
                       env=dict(os.environ, USOLVER_PYTHON=os.path.join(os.environ["USOLVER_BUILD_DIR"], "python")))
    return r


def json_lines(text):
    return [json.loads(l) for l in text.splitlines() if l.startswith("{")]


@unittest.skipIf(BLENDER is None, "needs Debian's blender (CI installs it: .ci/run)")
class Blender(unittest.TestCase):
    def test_record_py_records_a_live_stream_headless(self):
        tmp = tempfile.mkdtemp(prefix="usolver-blender-")
        out = os.path.join(tmp, "take.blend")
        with LiveStream() as s, usolver.Receiver(s.out) as r:
            rec = subprocess.Popen([BLENDER, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
                                    os.path.join(SOURCE, "receivers", "blender", "record.py"), "--", "--from", s.out, "--seconds", "9",
                                    "-o", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                   env=dict(os.environ, USOLVER_PYTHON=os.path.join(os.environ["USOLVER_BUILD_DIR"], "python")))
            time.sleep(4.0)  # Blender starts and subscribes
            s.start_replay()
            expected = {}
            deadline = time.monotonic() + 8
            while time.monotonic() < deadline and len(expected) < 240:
                if r.poll(timeout_ms=20) == "pose":
                    p = r.latest_pose("cmu_01_01")
                    expected[str(p.frame_number)] = p.global_translation.tolist()
            joints = r.skeleton("cmu_01_01").joint_names
            stdout, stderr = rec.communicate(timeout=60)
        self.assertEqual(rec.returncode, 0, stderr[-3000:])
        summary = json_lines(stdout)[-1]
        self.assertEqual(summary["poses"], 240, summary)
        self.assertEqual(summary["keyframes"], 240)
        self.assertEqual(len(expected), 240)
        sample = {f: expected[f] for f in list(expected)[::24]}
        with open(os.path.join(tmp, "expected.json"), "w") as f:
            json.dump({"joints": joints, "poses": sample}, f)
        check = blender(out, "--python", os.path.join(HERE, "blender", "check_recording.py"), "--", os.path.join(tmp, "expected.json"))
        self.assertEqual(check.returncode, 0, check.stderr[-3000:])
        c = json_lines(check.stdout)[-1]
        self.assertEqual(c["bones"], joints)
        self.assertEqual(c["keyframe_counts"], [240])  # one keyframe per pose on every F-curve
        self.assertEqual(c["fcurves"], 23 * 7)
        self.assertEqual(c["action"], "usolver cmu_01_01")
        self.assertLess(c["worst_mm"], 0.5, c)  # the Action puts every joint where the stream did
        shutil.rmtree(tmp)

    def test_the_add_on_zip_installs_and_registers_its_panel(self):
        scripts = tempfile.mkdtemp(prefix="usolver-addon-")
        zip_path = os.path.join(os.environ["USOLVER_BUILD_DIR"], "usolver-blender.zip")
        expr = ("import bpy, sys; bpy.ops.preferences.addon_install(filepath=%r); bpy.ops.preferences.addon_enable(module='usolver_blender'); "
                "ok = hasattr(bpy.types, 'USOLVER_PT_panel') and hasattr(bpy.context.scene, 'usolver'); "
                "print('ADDON', ok, bpy.context.scene.usolver.endpoint); sys.exit(0 if ok else 1)" % zip_path)
        r = subprocess.run([BLENDER, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python-expr", expr],
                           capture_output=True, text=True, timeout=120, env=dict(os.environ, BLENDER_USER_SCRIPTS=scripts))
        self.assertEqual(r.returncode, 0, r.stdout[-2000:] + r.stderr[-2000:])
        self.assertIn("ADDON True tcp://127.0.0.1:5551", r.stdout)
        shutil.rmtree(scripts)

    def test_solves_bvh_through_blenders_importer_keeps_the_joints_of_its_csv(self):
        tmp = tempfile.mkdtemp(prefix="usolver-bvh-")
        results = {}
        for solver in ("ik", "usolver", "usolver-stream"):
            bvh, csv = os.path.join(tmp, solver + ".bvh"), os.path.join(tmp, solver + ".csv")
            for o in (bvh, csv):
                r = subprocess.run([os.path.join(BIN, "usolver-solve"), DEMO, "-o", o, "--solver", solver], capture_output=True,
                                   text=True, timeout=300)
                self.assertEqual(r.returncode, 0, r.stderr)
            imp = blender("--python", os.path.join(HERE, "blender", "import_bvh.py"), "--", bvh, "25")
            self.assertEqual(imp.returncode, 0, imp.stderr[-3000:])
            frames = json_lines(imp.stdout)
            rows = {}
            with open(csv) as f:
                next(f)
                for line in f:
                    frame, joint, x, y, z = line.split(",")[:5]
                    rows.setdefault(int(frame), {})[joint] = np.array([float(x), float(y), float(z)])
            first = min(rows)
            errors = []
            for fr in frames:  # joint-to-joint distances: free of the importer's axes; BVH cm -> mm
                want = rows[first + fr["frame"] - 1]
                got = {k: np.array(v) * 10.0 for k, v in fr["joints"].items()}
                names = [n for n in want if n in got]
                self.assertGreaterEqual(len(names), 20, names)
                for a in range(len(names)):
                    for b in range(a + 1, len(names)):
                        d_want = np.linalg.norm(want[names[a]] - want[names[b]])
                        d_got = np.linalg.norm(got[names[a]] - got[names[b]])
                        errors.append(abs(d_want - d_got))
            results[solver] = float(np.mean(errors))
        print(json.dumps({"bvh_joint_distance_error_mm": results}))
        for solver, e in results.items():
            self.assertLess(e, 1.0, (solver, results))
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
