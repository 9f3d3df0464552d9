"""Do the receivers keep up? usolver-live fed by usolver-replay at 240 Hz of one subject and at 120 Hz
of four, with every receiver attached at once: import usolver (counting in this process),
usolver-vmc (to a UDP port nobody reads), usolver-view (no browser: its receiving side) and
usolver-listen, and Blender's record.py recording the first subject; each says how many poses it took. Then usolver-listen's latency p99 without and with
usolver-view attached, in one run of each. Prints one table.
   PYTHONPATH=build/python /usr/bin/python3 bench/receivers_keep_up.py [build/bin]"""
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "build", "bin")
DEMO = os.path.join(os.path.dirname(__file__), "..", "replay", "data", "cmu_01_01.c3d")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "build", "python"))
import usolver  # noqa: E402


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def run(rate, subjects, frames, receivers=("python", "vmc", "view", "listen", "blender")):
    tmp = tempfile.mkdtemp(prefix="usolver-keep-up-")
    inp, out = "ipc://" + os.path.join(tmp, "in"), "ipc://" + os.path.join(tmp, "out")
    seconds = frames / (120.0 * rate) + 6
    live = subprocess.Popen([os.path.join(BIN, "usolver-live"), "--in", inp, "--out", out, "--no-online-calibration"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs = {}
    files = {}
    for name, args in (("vmc", ["usolver-vmc", "--from", out, "--to", "127.0.0.1:%d" % free_port(), "--json"]),
                       ("view", ["usolver-view", "--from", out, "--http", "127.0.0.1:%d" % free_port(), "--json"]),
                       ("listen", ["usolver-listen", "--from", out, "--json"])):
        if name in receivers:
            files[name] = open(os.path.join(tmp, name + ".json"), "w")
            procs[name] = subprocess.Popen([os.path.join(BIN, args[0]), *args[1:], "--duration", str(seconds)],
                                           stdout=files[name], stderr=subprocess.DEVNULL)
    if "blender" in receivers:  # records the first subject headless (record.py), every pose a keyframe
        files["blender"] = open(os.path.join(tmp, "blender.json"), "w")
        procs["blender"] = subprocess.Popen(
            ["blender", "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
             os.path.join(os.path.dirname(__file__), "..", "receivers", "blender", "record.py"), "--", "--from", out,
             "--seconds", str(seconds), "-o", os.path.join(tmp, "take.blend")], stdout=files["blender"], stderr=subprocess.DEVNULL)
    r = usolver.Receiver(out) if "python" in receivers else None
    time.sleep(4.0 if "blender" in receivers else 1.0)  # Blender takes a few seconds to start
    replay = subprocess.Popen([os.path.join(BIN, "usolver-replay"), DEMO, "--to", inp, "--rate", str(rate), "--subjects", str(subjects),
                               "--end", str(40 + frames - 1), "--wait", "10"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if r is not None:
            r.poll(timeout_ms=5)
        else:
            time.sleep(0.05)
    replay.wait()
    results = {}
    for name, p in procs.items():
        p.wait(timeout=30)
        files[name].close()
        with open(os.path.join(tmp, name + ".json")) as f:
            results[name] = json.loads([l for l in f.read().splitlines() if l.startswith("{")][-1])
    if r is not None:
        results["python"] = {"poses": r.counters.poses, "dropped": r.counters.dropped}
        r.close()
    live.send_signal(signal.SIGINT)
    live.wait(timeout=10)
    return results


def main():
    frames = 2400
    print("| stream | expected poses | import usolver | usolver-vmc | usolver-view | usolver-listen | Blender record.py (one subject) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for rate, subjects, label in ((2.0, 1, "240 Hz, 1 subject"), (1.0, 4, "120 Hz, 4 subjects")):
        res = run(rate, subjects, frames)
        cells = []
        for name in ("python", "vmc", "view", "listen", "blender"):
            got = res[name]["poses"] if name != "listen" else res[name]["frames"]
            cells.append("%d (dropped %d)" % (got, res[name].get("dropped", 0)) if name != "blender" else "%d of %d" % (got, frames))
        print("| %s | %d | %s |" % (label, frames * subjects, " | ".join(cells)))
    without = run(2.0, 1, frames, receivers=("listen",))["listen"]
    with_view = run(2.0, 1, frames, receivers=("listen", "view"))["listen"]
    print()
    print("usolver-listen at 240 Hz, without / with usolver-view attached: receive->publish p99 %.3f / %.3f ms, "
          "capture->listen p99 %.3f / %.3f ms" % (without["pipeline_latency_ms"]["p99"], with_view["pipeline_latency_ms"]["p99"],
                                                 without["end_to_end_latency_ms"]["p99"], with_view["end_to_end_latency_ms"]["p99"]))


if __name__ == "__main__":
    main()
