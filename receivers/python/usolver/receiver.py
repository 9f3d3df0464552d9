"""The receiver: a ZeroMQ SUB socket on the publisher's endpoint, decoding the wire's flatbuffers."""
import time
from dataclasses import dataclass

import zmq

from .wire import PoseFrame as _PoseFrame
from .wire import Quat as _Quat
from .wire import SkeletonDefinition as _SkeletonDefinition
from .wire import Status as _Status
from .wire import Vec3 as _Vec3

try:  # NumPy when it is there: (J, 3) and (J, 4) arrays; plain lists of tuples otherwise
    import numpy as _np
except ImportError:  # pragma: no cover - exercised where NumPy is absent
    _np = None

SKELETON_REQUEST_INTERVAL_S = 1.0
_MAX_PUBLISHERS = 256


def _array(rows):
    return _np.array(rows, dtype=_np.float32) if _np is not None else rows


def _text(b):
    return b.decode("utf-8", "replace") if b is not None else ""


@dataclass
class Skeleton:
    """A subject's hierarchy (SkeletonDefinition): joint i's parent is parents[i] (-1: the root);
    rest_offsets[i] is its origin in its parent's frame at rest (the root's: in W), in length_unit."""
    subject: str
    version: int
    solver: str
    joint_names: list
    parents: list
    rest_offsets: object
    length_unit: str
    up_axis: str
    handedness: str
    profile: str


@dataclass
class Pose:
    """One solved frame (PoseFrame). Rotations are unit quaternions (w, x, y, z); global ones map
    the joint frame to W, local ones to the parent's frame; translations in the skeleton's unit."""
    subject: str
    skeleton_version: int
    frame_number: int
    capture_time_ns: int
    receive_time_ns: int
    publish_time_ns: int
    local_rotation: object
    local_translation: object
    global_rotation: object
    global_translation: object
    confidence: list
    quality: float


@dataclass
class Status:
    """A publisher's health report, about once a second."""
    publisher: str
    started_ns: int
    solver: str
    model: str
    frames_in: int
    frames_out: int
    rate_in_hz: float
    rate_out_hz: float
    dropped: int
    skipped: int
    rejected: int
    latency_p50_us: float
    latency_p99_us: float
    source: str
    source_state: str
    calibrations: list


@dataclass
class Counters:
    poses: int = 0
    dropped: int = 0              # gaps in a subject's frame numbers
    repeated: int = 0
    source_restarts: int = 0
    stale: int = 0                # poses over max_pose_age old on arrival, not handed on
    rejected: int = 0             # messages that were no valid wire message
    skeleton_updates: int = 0
    poses_without_skeleton: int = 0
    skeleton_requests: int = 0
    publisher_restarts: int = 0
    duplicate_publishers: int = 0
    reconnects: int = 0


def _identifier(payload):
    return bytes(payload[4:8]) if len(payload) >= 8 else b""


def decode(payload):
    """A wire message as a Skeleton, a Pose or a Status (publisher ""), or None when it is none."""
    try:
        kind = _identifier(payload)
        if kind == b"USKD":
            return _skeleton(_SkeletonDefinition.SkeletonDefinition.GetRootAs(payload, 0))
        if kind == b"UPSF":
            return _pose(_PoseFrame.PoseFrame.GetRootAs(payload, 0))
        if kind == b"USTS":
            return _status(_Status.Status.GetRootAs(payload, 0), "")
    except Exception:  # flatbuffers raises on bytes that are no table; a bad message is counted, never fatal
        return None
    return None


def _skeleton(s):
    n = s.JointNamesLength()
    offsets = []
    for i in range(s.RestOffsetsLength()):
        v = s.RestOffsets(i)
        offsets.append((v.X(), v.Y(), v.Z()))
    if s.ParentsLength() != n or len(offsets) != n:
        raise ValueError("a skeleton's joint, parent and offset counts differ")
    return Skeleton(_text(s.Subject()), s.Version(), _text(s.Solver()), [_text(s.JointNames(i)) for i in range(n)],
                    [s.Parents(i) for i in range(n)], _array(offsets), _text(s.LengthUnit()), _text(s.UpAxis()),
                    _text(s.Handedness()), _text(s.Profile()))


_JOINT_FLOATS = 14  # JointPose: local rotation (w x y z), local translation, global rotation, global translation


def _joints(p):
    """The joints as four (J, 4 | 3) arrays. With NumPy the vector of 56-byte structs is read in one
    go; without it, field by field."""
    n = p.JointsLength()
    if _np is not None and n:
        start = p._tab.Vector(p._tab.Offset(24))  # the joints field (PoseFrame's 11th)
        a = _np.frombuffer(p._tab.Bytes, dtype="<f4", count=n * _JOINT_FLOATS, offset=start).reshape(n, _JOINT_FLOATS)
        return a[:, 0:4].copy(), a[:, 4:7].copy(), a[:, 7:11].copy(), a[:, 11:14].copy()
    lr, lt, gr, gt = [], [], [], []
    for i in range(n):
        j = p.Joints(i)
        q = j.LocalRotation(_Quat.Quat())
        lr.append((q.W(), q.X(), q.Y(), q.Z()))
        v = j.LocalTranslation(_Vec3.Vec3())
        lt.append((v.X(), v.Y(), v.Z()))
        q = j.GlobalRotation(_Quat.Quat())
        gr.append((q.W(), q.X(), q.Y(), q.Z()))
        v = j.GlobalTranslation(_Vec3.Vec3())
        gt.append((v.X(), v.Y(), v.Z()))
    return lr, lt, gr, gt


def _pose(p):
    lr, lt, gr, gt = _joints(p)
    return Pose(_text(p.Subject()), p.SkeletonVersion(), p.FrameNumber(), p.CaptureTimeNs(), p.ReceiveTimeNs(),
                p.PublishTimeNs(), lr, lt, gr, gt, [p.Confidence(i) for i in range(p.ConfidenceLength())], p.Quality())


def _status(s, publisher):
    cals = []
    for i in range(s.CalibrationsLength()):
        c = s.Calibrations(i)
        cals.append({"subject": _text(c.Subject()), "state": _text(c.State()), "updates": c.Updates(),
                     "rms_mm": c.RmsMm(), "skeleton_version": c.SkeletonVersion(), "reason": _text(c.Reason())})
    return Status(publisher, s.StartedNs(), _text(s.Solver()), _text(s.Model()), s.FramesIn(), s.FramesOut(),
                  s.RateInHz(), s.RateOutHz(), s.Dropped(), s.Skipped(), s.Rejected(), s.LatencyP50Us(),
                  s.LatencyP99Us(), _text(s.Source()), _text(s.SourceState()), cals)


@dataclass
class _Subject:
    skeleton: Skeleton = None
    latest: Pose = None
    last_frame: int = None
    last_request: float = -1e9


class Receiver:
    """Subscribes to skeletons, poses and statuses on `endpoint` (connects). poll() handles one
    message and says what it was: "pose", "skeleton", "status", "rejected", "publisher_restarted",
    or None when nothing came within the timeout (an expected non-event, not an error)."""

    def __init__(self, endpoint="tcp://127.0.0.1:5551", subject="", max_pose_age_s=1.0, max_gap_frames=4096,
                 reconnect_after_s=2.0, context=None):
        self.endpoint, self.subject = endpoint, subject
        self.max_pose_age_s, self.max_gap_frames, self.reconnect_after_s = max_pose_age_s, max_gap_frames, reconnect_after_s
        self.counters = Counters()
        self.last_subject = ""
        self.statuses = {}          # publisher name ("live", "live-0", ...) -> its newest Status
        self._subjects = {}
        self._replaced = {}
        self._context = context or zmq.Context.instance()
        self._socket = None
        self._last_message = 0.0
        self._connect()

    def _connect(self):
        if self._socket is not None:
            self._socket.close(linger=0)
        s = self._context.socket(zmq.SUB)
        s.setsockopt(zmq.LINGER, 0)
        s.setsockopt(zmq.MAXMSGSIZE, 1 << 20)  # as the C++ receiver: no peer makes it allocate more
        for t in (b"skeleton/", b"pose/", b"status/"):
            s.setsockopt(zmq.SUBSCRIBE, t)
        s.connect(self.endpoint)
        self._socket = s
        self._last_message = 0.0

    def close(self):
        if self._socket is not None:
            self._socket.close(linger=0)
            self._socket = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def subjects(self):
        return list(self._subjects)

    def skeleton(self, subject):
        s = self._subjects.get(subject)
        return s.skeleton if s else None

    def latest_pose(self, subject):
        s = self._subjects.get(subject)
        return s.latest if s else None

    def _wanted(self, subject):
        return not self.subject or subject == self.subject

    def poll(self, timeout_ms=100):
        now = time.monotonic()
        if self._last_message and now - self._last_message >= self.reconnect_after_s:
            self._connect()  # a fresh socket also survives a half-open TCP peer
            self.counters.reconnects += 1
        if not self._socket.poll(timeout_ms, zmq.POLLIN):
            return None
        parts = self._socket.recv_multipart(zmq.NOBLOCK)
        received_ns = time.time_ns()
        self._last_message = time.monotonic()
        if len(parts) != 2:
            self.counters.rejected += 1
            return "rejected"
        topic, payload = parts[0].decode("utf-8", "replace"), parts[1]
        kind = _identifier(payload)
        try:
            if kind == b"UPSF":
                return self._on_pose(_pose(_PoseFrame.PoseFrame.GetRootAs(payload, 0)), received_ns)
            if kind == b"USKD":
                return self._on_skeleton(_skeleton(_SkeletonDefinition.SkeletonDefinition.GetRootAs(payload, 0)))
            if kind == b"USTS" and topic.startswith("status/"):
                return self._on_status(_status(_Status.Status.GetRootAs(payload, 0), topic[len("status/"):]))
        except Exception:
            pass
        self.counters.rejected += 1
        return "rejected"

    def _on_pose(self, pose, received_ns):
        if not self._wanted(pose.subject):
            return None
        s = self._subjects.setdefault(pose.subject, _Subject())
        self.last_subject = pose.subject
        if s.last_frame is not None:
            ahead = pose.frame_number - s.last_frame
            if ahead == 0:
                self.counters.repeated += 1
            elif 0 < ahead and ahead - 1 <= self.max_gap_frames:
                self.counters.dropped += ahead - 1
            else:
                self.counters.source_restarts += 1  # usolver-live never publishes a subject backwards
        s.last_frame = pose.frame_number
        if (self.max_pose_age_s and pose.publish_time_ns and pose.publish_time_ns < received_ns
                and received_ns - pose.publish_time_ns > self.max_pose_age_s * 1e9):
            self.counters.stale += 1
            return None
        self.counters.poses += 1
        if s.skeleton is None or s.skeleton.version != pose.skeleton_version:
            self.counters.poses_without_skeleton += 1
            now = time.monotonic()
            if now - s.last_request >= SKELETON_REQUEST_INTERVAL_S:  # ask the publisher again: a new subscription makes it resend
                topic = ("skeleton/" + pose.subject).encode()
                self._socket.setsockopt(zmq.UNSUBSCRIBE, topic)
                self._socket.setsockopt(zmq.SUBSCRIBE, topic)
                s.last_request = now
                self.counters.skeleton_requests += 1
        s.latest = pose
        return "pose"

    def _on_skeleton(self, skeleton):
        if not self._wanted(skeleton.subject):
            return None
        s = self._subjects.setdefault(skeleton.subject, _Subject())
        self.last_subject = skeleton.subject
        if s.skeleton is None or s.skeleton.version != skeleton.version:
            s.skeleton = skeleton
            self.counters.skeleton_updates += 1
        return "skeleton"

    def _on_status(self, status):
        name = status.publisher
        if len(self.statuses) >= _MAX_PUBLISHERS and name not in self.statuses:
            self.counters.rejected += 1
            return "rejected"
        current = self.statuses.get(name)
        if current is not None and current.started_ns and status.started_ns != current.started_ns:
            if status.started_ns < current.started_ns or self._replaced.get(name) == status.started_ns:
                self.counters.duplicate_publishers += 1  # a second publisher under one name, never a restart
                return "status"
            self._replaced[name] = current.started_ns
            self.statuses[name] = status
            self.counters.publisher_restarts += 1
            for s in self._subjects.values():
                s.last_frame = None  # a new run's frame numbers
            return "publisher_restarted"
        self.statuses[name] = status
        return "status"
