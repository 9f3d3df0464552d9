"""A live stream for the receivers' tests: usolver-replay (frames 40-279 of the demo capture at its
120 Hz, or the rate asked) into usolver-live, on ipc endpoints in a temporary folder. Every process is
bounded in time and stopped at the end."""
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

BIN = os.environ["USOLVER_BIN_DIR"]
SOURCE = os.environ["USOLVER_SOURCE_DIR"]
DEMO = os.path.join(SOURCE, "replay", "data", "cmu_01_01.c3d")


class LiveStream:
    def __init__(self, start=40, end=279, rate=1.0, subjects=1, live_args=()):
        self.dir = tempfile.TemporaryDirectory(prefix="usolver-receivers-")
        self.inp = "ipc://" + os.path.join(self.dir.name, "in.ipc")
        self.out = "ipc://" + os.path.join(self.dir.name, "out.ipc")
        self.replay_args = [os.path.join(BIN, "usolver-replay"), DEMO, "--to", self.inp, "--start", str(start), "--end", str(end),
                            "--rate", str(rate), "--subjects", str(subjects), "--wait", "10"]
        self.log = open(os.path.join(self.dir.name, "live.log"), "ab")
        self.live = subprocess.Popen([os.path.join(BIN, "usolver-live"), "--in", self.inp, "--out", self.out, *live_args],
                                     stdout=subprocess.DEVNULL, stderr=self.log)
        self.replay = None

    def start_replay(self):
        self.replay = subprocess.Popen(self.replay_args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def wait_replay(self, timeout=60):
        return self.replay.wait(timeout=timeout)

    def restart_live(self, live_args=()):
        self.stop_live()
        self.live = subprocess.Popen([os.path.join(BIN, "usolver-live"), "--in", self.inp, "--out", self.out, *live_args],
                                     stdout=subprocess.DEVNULL, stderr=self.log)

    def stop_live(self):
        if self.live.poll() is None:
            self.live.send_signal(signal.SIGINT)
            try:
                self.live.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.live.kill()
                self.live.wait()

    def close(self):
        if self.replay is not None and self.replay.poll() is None:
            self.replay.kill()
            self.replay.wait()
        self.stop_live()
        self.log.close()
        self.dir.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def free_port(kind=socket.SOCK_STREAM):
    """A loopback port nothing listens on now (TCP by default, SOCK_DGRAM for UDP)."""
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def drain(receiver, seconds, until=None):
    """Polls `receiver` for up to `seconds` (or until until() is true); returns the events seen."""
    events = []
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not (until and until()):
        e = receiver.poll(timeout_ms=20)
        if e is not None:
            events.append(e)
    return events


def main():
    """unittest's main, with ctest's skip code (77) when every test skipped (a peer not installed).
    With USOLVER_REQUIRE_PEERS=1 (CI, .ci/run, which installs every peer) any skip fails instead:
    there the test against the real peer is what is asked for, not its absence."""
    result = unittest.main(exit=False, verbosity=2).result
    if result.failures or result.errors:
        sys.exit(1)
    if result.skipped and os.environ.get("USOLVER_REQUIRE_PEERS") == "1":
        for test, why in result.skipped:
            print("USOLVER_REQUIRE_PEERS=1, but %s skipped: %s" % (test.id(), why), file=sys.stderr)
        sys.exit(1)
    sys.exit(77 if result.testsRun and len(result.skipped) == result.testsRun else 0)
