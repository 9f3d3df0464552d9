"""usolver for Blender: a live usolver skeleton as an armature, recorded into an Action on request.

The 3D view's sidebar gets a "usolver" tab: the endpoint usolver-live publishes on, the subject,
Connect / Disconnect and Record. The armature is built from the subject's SkeletonDefinition (its
bone names, rest pose and the profile's units: raw is mm and Z up, as Blender is, so only the scale
changes) and driven from every pose; while recording, each pose is a keyframe of one Action.
Headless (blender -b), timers never fire: record.py drives Session.frame() itself.
"""
import os
import sys

bl_info = {
    "name": "usolver live skeleton",
    "author": "usolver",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > usolver",
    "description": "Drives an armature from usolver-live's solved skeletons and records them",
    "category": "Animation",
}

_here = os.path.dirname(os.path.abspath(__file__))
if _here not in sys.path:  # the add-on zip carries the Python receiver (import usolver) beside this file
    sys.path.insert(0, _here)

try:
    import bpy
    from mathutils import Matrix, Quaternion, Vector
except ImportError:  # imported outside Blender (the receiver's own tests)
    bpy = None

import usolver  # noqa: E402

_UNIT_TO_M = {"mm": 0.001, "cm": 0.01, "m": 1.0}
_LEAF_LENGTH_M = 0.05


class Session:
    """One subject of one endpoint, as an armature object named after the subject."""

    def __init__(self, endpoint, subject="", record=False):
        self.receiver = usolver.Receiver(endpoint, subject)
        self.subject, self.record = subject, record
        self.armature, self.version = None, None
        self.poses = self.keyframes = 0
        self.first_frame = None
        self.action = None
        self._rest = {}  # bone name -> armature-space rest matrix
        self._samples = []  # recorded poses: (frame, [(location, rotation) per bone])

    def close(self):
        self.receiver.close()

    # -- the armature ---------------------------------------------------------------------------
    def _build(self, skeleton):
        scale = _UNIT_TO_M.get(skeleton.length_unit, 0.001)
        if skeleton.up_axis != "Z" or skeleton.handedness != "right":
            raise RuntimeError("usolver for Blender needs the raw profile (Z up, right-handed), as Blender is; "
                               "subject %s is published in %s" % (skeleton.subject, skeleton.profile))
        name = skeleton.subject
        data = bpy.data.armatures.new(name)
        obj = bpy.data.objects.get(name)
        if obj is None or obj.type != "ARMATURE":
            obj = bpy.data.objects.new(name, data)
            bpy.context.scene.collection.objects.link(obj)
        else:
            obj.data = data
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.mode_set(mode="EDIT")
        heads = []
        for j, parent in enumerate(skeleton.parents):
            offset = Vector(tuple(float(v) * scale for v in skeleton.rest_offsets[j]))
            heads.append(offset if parent < 0 else heads[parent] + offset)
        children = [[] for _ in skeleton.parents]
        for j, parent in enumerate(skeleton.parents):
            if parent >= 0:
                children[parent].append(j)
        bones = []
        for j, joint in enumerate(skeleton.joint_names):
            b = data.edit_bones.new(joint)
            b.head = heads[j]
            toward = [heads[c] - heads[j] for c in children[j] if (heads[c] - heads[j]).length > 1e-4]
            if toward:  # toward its first child; a leaf continues its parent's direction
                b.tail = heads[j] + toward[0]
            else:
                parent = skeleton.parents[j]
                d = (heads[j] - heads[parent]) if parent >= 0 else Vector((0, 0, 1))
                b.tail = heads[j] + (d.normalized() if d.length > 1e-6 else Vector((0, 0, 1))) * _LEAF_LENGTH_M
            bones.append(b)
        for j, parent in enumerate(skeleton.parents):
            if parent >= 0:
                bones[j].parent = bones[parent]
        bpy.ops.object.mode_set(mode="POSE")
        for pb in obj.pose.bones:
            pb.rotation_mode = "QUATERNION"
        self._rest = {b.name: b.matrix_local.copy() for b in data.bones}
        self._scale = scale
        self.armature, self.version = obj, skeleton.version

    # -- a pose ---------------------------------------------------------------------------------
    def _basis(self, skeleton, pose):
        """Each bone's pose-space location and rotation that make the armature show the pose:
        joint j's frame at global_translation[j] with global_rotation[j] (both in W, the armature's
        space); the bone's rest orientation turns with its joint, whose rest rotation is identity."""
        s = self._scale
        posed, out = {}, []
        for j, name in enumerate(skeleton.joint_names):
            q = pose.global_rotation[j]
            t = pose.global_translation[j]
            rest = self._rest[name]
            world = Matrix.Translation(Vector((float(t[0]) * s, float(t[1]) * s, float(t[2]) * s))) @ \
                Quaternion((float(q[0]), float(q[1]), float(q[2]), float(q[3]))).to_matrix().to_4x4() @ \
                rest.to_3x3().to_4x4()
            posed[name] = world
            parent = skeleton.parents[j]
            if parent < 0:
                basis = rest.inverted() @ world
            else:
                pname = skeleton.joint_names[parent]
                basis = (self._rest[pname].inverted() @ rest).inverted() @ posed[pname].inverted() @ world
            loc, rot, _ = basis.decompose()
            out.append((loc, rot))
        return out

    def _show(self, skeleton, basis):
        for j, name in enumerate(skeleton.joint_names):
            pb = self.armature.pose.bones[name]
            pb.location, pb.rotation_quaternion = basis[j]

    def frame(self, budget=64):
        """Handles what arrived (at most `budget` messages): every pose of the subject is recorded
        when recording, the newest one shown."""
        newest = None
        for _ in range(budget):
            event = self.receiver.poll(timeout_ms=0)
            if event is None:
                break
            if event != "pose":
                continue
            subject = self.subject or self.receiver.last_subject
            if self.receiver.last_subject != subject:
                continue
            self.subject = subject
            pose = self.receiver.latest_pose(subject)
            skeleton = self.receiver.skeleton(subject)
            if skeleton is None or skeleton.version != pose.skeleton_version:
                continue  # the receiver has asked for it
            if self.version != skeleton.version:
                if self.record and self._samples:
                    self.finish()  # a new actor's bones: what came before is kept in its own Action
                self._build(skeleton)
            basis = self._basis(skeleton, pose)
            self.poses += 1
            if self.record:
                if self.first_frame is None:
                    self.first_frame = pose.frame_number
                self._samples.append((1 + pose.frame_number - self.first_frame, basis))
            newest = (skeleton, basis)
        if newest is not None:
            self._show(*newest)

    def finish(self):
        """Writes what was recorded into the armature's Action (one keyframe per pose, in bulk)."""
        if not self._samples or self.armature is None:
            return self.action
        arm = self.armature
        if arm.animation_data is None:
            arm.animation_data_create()
        action = bpy.data.actions.new("usolver " + self.subject)
        arm.animation_data.action = action
        frames = [f for f, _ in self._samples]
        for j, pb in enumerate(arm.pose.bones):
            for path, size, pick in (("location", 3, 0), ("rotation_quaternion", 4, 1)):
                for k in range(size):
                    fc = action.fcurves.new('pose.bones["%s"].%s' % (pb.name, path), index=k, action_group=pb.name)
                    fc.keyframe_points.add(len(frames))
                    co = []
                    for f, basis in self._samples:
                        co += (float(f), float(basis[j][pick][k]))
                    fc.keyframe_points.foreach_set("co", co)
                    fc.update()
        self.keyframes += len(self._samples)
        scene = bpy.context.scene
        scene.frame_start, scene.frame_end = 1, max(frames)
        self._samples = []
        self.action = action
        return action


# -- the panel ------------------------------------------------------------------------------------
_session = None


def _timer():
    if _session is None:
        return None
    _session.frame()
    return 1.0 / 240.0


if bpy is not None:
    class USOLVER_PG_settings(bpy.types.PropertyGroup):
        endpoint: bpy.props.StringProperty(name="Endpoint", default="tcp://127.0.0.1:5551")
        subject: bpy.props.StringProperty(name="Subject", default="", description="empty: the first one seen")
        record: bpy.props.BoolProperty(name="Record", default=False, description="keyframe every pose into the armature's Action")

    class USOLVER_OT_connect(bpy.types.Operator):
        bl_idname = "usolver.connect"
        bl_label = "Connect"

        def execute(self, context):
            global _session
            settings = context.scene.usolver
            if _session is not None:
                _session.close()
            _session = Session(settings.endpoint, settings.subject, settings.record)
            bpy.app.timers.register(_timer)
            return {"FINISHED"}

    class USOLVER_OT_disconnect(bpy.types.Operator):
        bl_idname = "usolver.disconnect"
        bl_label = "Disconnect"

        def execute(self, context):
            global _session
            if _session is not None:
                _session.finish()
                _session.close()
                _session = None
            return {"FINISHED"}

    class USOLVER_PT_panel(bpy.types.Panel):
        bl_label = "usolver"
        bl_space_type = "VIEW_3D"
        bl_region_type = "UI"
        bl_category = "usolver"

        def draw(self, context):
            settings = context.scene.usolver
            self.layout.prop(settings, "endpoint")
            self.layout.prop(settings, "subject")
            self.layout.prop(settings, "record")
            row = self.layout.row()
            row.operator("usolver.connect")
            row.operator("usolver.disconnect")
            if _session is not None:
                self.layout.label(text="%s: %d poses, %d keyframes" % (_session.subject or "waiting", _session.poses, _session.keyframes))

    _classes = (USOLVER_PG_settings, USOLVER_OT_connect, USOLVER_OT_disconnect, USOLVER_PT_panel)


def register():
    for c in _classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.usolver = bpy.props.PointerProperty(type=USOLVER_PG_settings)


def unregister():
    global _session
    if _session is not None:
        _session.close()
        _session = None
    del bpy.types.Scene.usolver
    for c in reversed(_classes):
        bpy.utils.unregister_class(c)
