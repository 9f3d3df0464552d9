"""usolver-vmc against liblo, a VMC/OSC implementation nobody here wrote: oscdump (liblo-tools) prints
every message of the bundles, and python3-liblo's server receives them, whose bone chain must
compose back to the pose usolver-live published (read at the same time with import usolver)."""
import os
import shutil
import socket
import subprocess
import time
import unittest

import numpy as np

try:
    import liblo
except ImportError:  # Debian's python3-liblo; the test then skips, as the other peers' do
    liblo = None

import usolver
from stream_fixture import main, BIN, LiveStream, free_port

BONES = ["Hips", "Spine", "Chest", "UpperChest", "Neck", "Head", "LeftShoulder", "LeftUpperArm", "LeftLowerArm", "LeftHand",
         "RightShoulder", "RightUpperArm", "RightLowerArm", "RightHand", "LeftUpperLeg", "LeftLowerLeg", "LeftFoot",
         "RightUpperLeg", "RightLowerLeg", "RightFoot"]
JOINT_OF = {"Hips": "root", "Spine": "lowerback", "Chest": "upperback", "UpperChest": "thorax", "Neck": "lowerneck", "Head": "head",
            "LeftShoulder": "lclavicle", "LeftUpperArm": "lhumerus", "LeftLowerArm": "lradius", "LeftHand": "lwrist",
            "RightShoulder": "rclavicle", "RightUpperArm": "rhumerus", "RightLowerArm": "rradius", "RightHand": "rwrist",
            "LeftUpperLeg": "lfemur", "LeftLowerLeg": "ltibia", "LeftFoot": "lfoot", "RightUpperLeg": "rfemur",
            "RightLowerLeg": "rtibia", "RightFoot": "rfoot"}


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw])


def qrot(q, v):
    return qmul(qmul(q, np.array([0.0, *v])), q * np.array([1, -1, -1, -1]))[1:]


def unity_to_raw_mm(p):  # the unity profile is p' = 0.001 (-y, z, x) of W
    return np.array([p[2], -p[0], p[1]]) * 1000.0


class Vmc(unittest.TestCase):
    def vmc(self, stream, port, *args):
        return subprocess.Popen([os.path.join(BIN, "usolver-vmc"), "--from", stream.out, "--to", "127.0.0.1:%d" % port, "--json", *args],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    @unittest.skipIf(shutil.which("oscdump") is None, "needs liblo's oscdump (Debian's liblo-tools; CI installs it: .ci/run)")
    def test_oscdump_reads_every_bone_of_every_pose(self):
        port = free_port(socket.SOCK_DGRAM)
        with LiveStream() as s:
            # oscdump's lines go to a file: a pipe nobody reads while waiting would stall it into dropping bundles.
            dump_path = os.path.join(s.dir.name, "oscdump.txt")
            with open(dump_path, "w") as dump_file:
                dump = subprocess.Popen(["oscdump", "-L", str(port)], stdout=dump_file, stderr=subprocess.DEVNULL)
                vmc = self.vmc(s, port, "--duration", "6")
                time.sleep(0.7)
                s.start_replay()
                out, err = vmc.communicate(timeout=30)
                time.sleep(0.3)
                dump.terminate()
                dump.wait(timeout=10)
            with open(dump_path) as f:
                lines = f.read().splitlines()
        self.assertEqual(vmc.returncode, 0, err)
        summary = __import__("json").loads(out.strip().splitlines()[-1])
        self.assertEqual(summary["bundles"], 240, summary)
        bones = [l for l in lines if "/VMC/Ext/Bone/Pos" in l]
        self.assertEqual(len(bones), 240 * len(BONES))
        self.assertEqual(sum("/VMC/Ext/Root/Pos" in l for l in lines), 240)
        self.assertEqual(sum("/VMC/Ext/OK" in l for l in lines), 240)
        self.assertEqual(sum("/VMC/Ext/T " in l for l in lines), 240)
        # "TIMETAG /VMC/Ext/Bone/Pos sfffffff "NAME" px py pz qx qy qz qw"
        first = [l.split()[3].strip('"') for l in bones[:len(BONES)]]
        self.assertEqual(sorted(first), sorted(BONES))  # in the skeleton's joint order
        self.assertEqual(bones[0].split()[2], "sfffffff")
        self.assertEqual(len(bones[0].split()), 4 + 7)
        hips = [float(v) for v in bones[0].split()[4:]]
        self.assertAlmostEqual(sum(q * q for q in hips[3:]), 1.0, places=4)  # a unit quaternion, x y z w
        self.assertTrue(0.5 < hips[1] < 1.5, hips)  # the hips about a metre up Unity's Y

    @unittest.skipIf(liblo is None, "needs python3-liblo (Debian's; CI installs it: .ci/run)")
    def test_the_bone_chain_composes_back_to_the_published_pose(self):
        port = free_port(socket.SOCK_DGRAM)
        bundles = []
        current = {}

        def on_bone(path, args):
            name, px, py, pz, qx, qy, qz, qw = args
            current[name] = (np.array([px, py, pz]), np.array([qw, qx, qy, qz]))
            if len(current) == len(BONES):
                bundles.append(dict(current))
                current.clear()

        server = liblo.Server(port, liblo.UDP)
        server.add_method("/VMC/Ext/Bone/Pos", "sfffffff", on_bone)
        with LiveStream() as s, usolver.Receiver(s.out) as r:
            vmc = self.vmc(s, port, "--duration", "6")
            time.sleep(0.7)
            s.start_replay()
            poses = []
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and (len(poses) < 240 or len(bundles) < 240):
                if r.poll(timeout_ms=1) == "pose":
                    p = r.latest_pose("cmu_01_01")
                    poses.append((p.global_translation.copy(), p.global_rotation.copy()))
                server.recv(0)
            vmc.communicate(timeout=30)
            skeleton = r.skeleton("cmu_01_01")
        server.free()
        self.assertEqual(len(bundles), 240)
        self.assertEqual(len(poses), 240)
        index = {n: i for i, n in enumerate(skeleton.joint_names)}
        parent_bone = {}
        for b in BONES:  # the nearest mapped ancestor, as usolver-vmc chains them
            j = skeleton.parents[index[JOINT_OF[b]]]
            while j >= 0 and skeleton.joint_names[j] not in JOINT_OF.values():
                j = skeleton.parents[j]
            parent_bone[b] = next((k for k, v in JOINT_OF.items() if j >= 0 and v == skeleton.joint_names[j]), None)
        worst = 0.0
        for bundle, (positions, rotations) in zip(bundles, poses):
            glob = {}
            for b in BONES:  # compose from the root: the root itself is at the origin, unrotated
                p, q = bundle[b]
                if parent_bone[b] is None:
                    glob[b] = (p, q)
                else:
                    pp, pq = glob[parent_bone[b]]
                    glob[b] = (pp + qrot(pq, p), qmul(pq, q))
            for b in BONES:
                j = index[JOINT_OF[b]]
                worst = max(worst, np.linalg.norm(unity_to_raw_mm(glob[b][0]) - positions[j]))
                # the rotation: the same turn of any vector in either frame
                v = np.array([0.3, -0.2, 0.9])
                raw = qrot(rotations[j], v)
                unity_v = np.array([-v[1], v[2], v[0]])
                turned = qrot(glob[b][1], unity_v)
                self.assertLess(np.linalg.norm(np.array([turned[2], -turned[0], turned[1]]) - raw), 1e-3)
        self.assertLess(worst, 0.05)  # mm: float32 on the wire


if __name__ == "__main__":
    main()
