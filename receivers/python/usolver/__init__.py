"""usolver's Python receiver: solved skeletons from usolver-live (or usolver-proxy) as plain objects.

    import usolver
    with usolver.Receiver("tcp://127.0.0.1:5551") as r:
        while True:
            event = r.poll(timeout_ms=100)
            if event == "pose":
                pose = r.latest_pose(r.last_subject)
                print(pose.subject, pose.frame_number, pose.global_translation[0])

The same rules as the C++ receiver (usolver::receiver): a pose whose skeleton version it does not
hold makes it ask the publisher for the skeletons again (at most once a second); a publisher's
restart (its Status.started_ns moving on) resets frame-number bookkeeping; a pose older than a
second on arrival is stale (counted, not handed on); frame numbers jumping ahead further than
max_gap_frames are a source restart, not a gap. Arrays are NumPy arrays when NumPy is installed,
else lists of tuples. Needs python3-zmq and python3-flatbuffers (Debian); the wire modules are
generated from transport/wire/schema at build (build/python), and installed with the package.
"""
from .receiver import Counters, Pose, Receiver, Skeleton, Status, decode

__all__ = ["Counters", "Pose", "Receiver", "Skeleton", "Status", "decode"]
__version__ = "0.1"
