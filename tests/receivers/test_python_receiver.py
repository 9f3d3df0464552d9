"""import usolver against a real usolver-live fed by a replayed real capture."""
import time
import unittest

import numpy as np

import usolver
from stream_fixture import main, LiveStream, drain


class PythonReceiver(unittest.TestCase):
    def test_every_pose_of_a_real_capture_with_its_skeleton(self):
        with LiveStream() as s, usolver.Receiver(s.out) as r:
            time.sleep(0.5)  # subscribed before the first pose
            s.start_replay()
            frames = []
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline and len(frames) < 240:
                if r.poll(timeout_ms=20) == "pose":
                    frames.append(r.latest_pose(r.last_subject).frame_number)
            self.assertEqual(frames, list(range(40, 280)))
            self.assertEqual(r.subjects, ["cmu_01_01"])
            sk = r.skeleton("cmu_01_01")
            self.assertEqual(len(sk.joint_names), 23)
            self.assertEqual(sk.joint_names[0], "root")
            self.assertEqual(sk.parents[0], -1)
            self.assertEqual(sk.length_unit, "mm")
            pose = r.latest_pose("cmu_01_01")
            self.assertEqual(pose.skeleton_version, sk.version)
            self.assertIsInstance(pose.global_translation, np.ndarray)
            self.assertEqual(pose.global_translation.shape, (23, 3))
            self.assertEqual(pose.global_rotation.shape, (23, 4))
            np.testing.assert_allclose(np.linalg.norm(pose.global_rotation, axis=1), 1.0, atol=1e-4)
            # One rigid skeleton: each joint sits its bone's length from its parent.
            for j, p in enumerate(sk.parents):
                if p >= 0:
                    self.assertAlmostEqual(np.linalg.norm(pose.global_translation[j] - pose.global_translation[p]),
                                           np.linalg.norm(sk.rest_offsets[j]), delta=0.05)
            self.assertEqual(r.counters.dropped, 0)
            self.assertEqual(r.counters.rejected, 0)
            drain(r, 3, until=lambda: "live" in r.statuses and r.statuses["live"].frames_in == 240)
            self.assertEqual(r.statuses["live"].solver, "usolver")
            self.assertEqual(r.statuses["live"].frames_in, 240)

    def test_a_late_joiner_gets_the_skeleton_and_a_restart_is_seen(self):
        with LiveStream(end=1000) as s:
            s.start_replay()
            time.sleep(2.0)  # the stream is on when the receiver joins
            with usolver.Receiver(s.out) as r:
                drain(r, 5, until=lambda: r.counters.poses > 100 and r.skeleton("cmu_01_01") is not None)
                self.assertIsNotNone(r.skeleton("cmu_01_01"))
                self.assertLessEqual(r.counters.poses_without_skeleton, 130)  # at most about a second's
                drain(r, 2, until=lambda: "live" in r.statuses)
                s.wait_replay()
                s.restart_live()
                s.start_replay()
                drain(r, 10, until=lambda: r.counters.publisher_restarts == 1 and r.counters.poses > 400)
                self.assertEqual(r.counters.publisher_restarts, 1)
                # The new run's first poses may come before its first Status: frames going back are a
                # source restart until the Status says the publisher restarted. Never more than that one.
                self.assertLessEqual(r.counters.source_restarts, 1)

    def test_bad_bytes_are_counted_never_raised(self):
        self.assertIsNone(usolver.decode(b"garbage!" * 4))
        self.assertIsNone(usolver.decode(b"\x10\x00\x00\x00UPSF" + b"\xff" * 8))


if __name__ == "__main__":
    main()
