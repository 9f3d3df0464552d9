"""usolver-view in headless Chromium: the page draws every subject's skeleton, its joints equal the
stream's (usolver-listen --poses of the same frame), and usolver-view drops no pose."""
import json
import os
import subprocess
import time
import unittest

from stream_fixture import main, BIN, SOURCE, LiveStream, free_port

NODE_MODULES = os.path.join(os.environ["USOLVER_BUILD_DIR"], "view-npm", "node_modules")
SCREENSHOT = os.environ.get("USOLVER_VIEW_SCREENSHOT", "")


@unittest.skipIf(not os.path.exists("/usr/bin/chromium"), "needs Debian's chromium (scripts/setup.sh installs it)")
class View(unittest.TestCase):
    def test_the_page_holds_the_streams_joints(self):
        port = free_port()
        with LiveStream(end=999, subjects=2) as s:
            view = subprocess.Popen([os.path.join(BIN, "usolver-view"), "--from", s.out, "--markers", s.inp, "--http",
                                     "127.0.0.1:%d" % port, "--json", "--duration", "14"], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True)
            listen_path = os.path.join(s.dir.name, "poses.txt")  # a file: an unread pipe would stall listen
            listen_file = open(listen_path, "w")
            listen = subprocess.Popen([os.path.join(BIN, "usolver-listen"), "--from", s.out, "--poses", "--duration", "14"],
                                      stdout=listen_file, stderr=subprocess.DEVNULL)
            time.sleep(1.0)
            s.start_replay()
            shot = SCREENSHOT or os.path.join(s.dir.name, "view.png")
            peer = subprocess.run(["node", os.path.join(SOURCE, "tests", "receivers", "view_peer.js"), NODE_MODULES,
                                   "http://127.0.0.1:%d/" % port, "60", shot], capture_output=True, text=True, timeout=60)
            view_out, view_err = view.communicate(timeout=30)
            listen.wait(timeout=30)
            listen_file.close()
            with open(listen_path) as f:
                listen_out = f.read()
        self.assertEqual(peer.returncode, 0, peer.stderr[-3000:])
        page = json.loads(peer.stdout.strip().splitlines()[-1])
        self.assertEqual(page["errors"], [])
        self.assertGreaterEqual(page["frames"], 60)
        self.assertEqual(page["subjects_drawn"], 2)
        self.assertEqual(page["joints_drawn"], 46)
        self.assertIn("cmu_01_01-1", page["table"])
        stream = {}
        for line in listen_out.splitlines():  # "subject frame joint x y z" in mm
            parts = line.split()
            if len(parts) == 6:
                stream.setdefault((parts[0], int(parts[1])), []).append([float(v) for v in parts[3:]])
        for name, v in page["subjects"].items():
            self.assertGreater(v["markers"], 30)  # drawn over its markers
            self.assertIn((name, v["frame"]), stream, "%d poses from listen" % len(stream))
            want = stream[(name, v["frame"])]
            self.assertEqual(len(want), len(v["joints"]))
            for a, b in zip(want, v["joints"]):
                for x, y in zip(a, b):
                    self.assertLess(abs(x - y), 0.06)  # listen prints 0.1 mm
        summary = json.loads(view_out.strip().splitlines()[-1])
        self.assertEqual(summary["poses"], 2 * 960, view_err[-2000:])  # every pose of both subjects: none dropped here
        self.assertEqual(summary["dropped"], 0)


if __name__ == "__main__":
    main()
