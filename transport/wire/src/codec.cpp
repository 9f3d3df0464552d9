#include "usolver/wire/codec.hpp"

#include <flatbuffers/flatbuffers.h>

#include "marker_frame_generated.h"
#include "pose_frame_generated.h"
#include "skeleton_definition_generated.h"
#include "status_generated.h"

namespace usolver {
namespace {

constexpr std::uint16_t schema_version = 1;

wire::Timecode to_wire(const Timecode& t) {
  return wire::Timecode(t.hours, t.minutes, t.seconds, t.frames, t.subframe, t.subframes_per_frame,
                        t.rate_num, t.rate_den, t.drop_frame);
}

Timecode from_wire(const wire::Timecode& t) {
  return Timecode{t.hours(),    t.minutes(),    t.seconds(),  t.frames(),    t.subframe(),
                  t.subframes_per_frame(),      t.rate_num(), t.rate_den(),  t.drop_frame()};
}

wire::Quat to_wire(const Quatf& q) { return wire::Quat(q.w, q.x, q.y, q.z); }
wire::Vec3 to_wire(const Vec3f& v) { return wire::Vec3(v.x, v.y, v.z); }
Quatf from_wire(const wire::Quat& q) { return Quatf{q.w(), q.x(), q.y(), q.z()}; }
Vec3f from_wire(const wire::Vec3& v) { return Vec3f{v.x(), v.y(), v.z()}; }

std::string to_string(const flatbuffers::String* s) { return s ? s->str() : std::string(); }

void assign(std::string& out, const flatbuffers::String* s) {
  if (s)
    out.assign(s->c_str(), s->size());
  else
    out.clear();
}

ByteView view(const flatbuffers::FlatBufferBuilder& fbb) {
  return {fbb.GetBufferPointer(), fbb.GetSize()};
}

// Common prologue: identifier, then the Verifier over the whole buffer.
template <typename Table>
DecodeError verify(ByteView bytes, const char* identifier, const Table*& table) {
  if (bytes.size < 8 || !flatbuffers::BufferHasIdentifier(bytes.data, identifier))
    return DecodeError::wrong_identifier;
  flatbuffers::Verifier verifier(bytes.data, bytes.size);
  if (!verifier.VerifyBuffer<Table>(identifier)) return DecodeError::verification_failed;
  table = flatbuffers::GetRoot<Table>(bytes.data);
  if (table->schema_version() > schema_version) return DecodeError::newer_schema;
  return DecodeError::none;
}

}  // namespace

std::string_view to_string(DecodeError error) noexcept {
  switch (error) {
    case DecodeError::none: return "ok";
    case DecodeError::wrong_identifier: return "wrong file identifier (not this message kind)";
    case DecodeError::verification_failed: return "failed flatbuffers verification (truncated or corrupt)";
    case DecodeError::missing_field: return "a required field is missing";
    case DecodeError::length_mismatch: return "per-item arrays have different lengths";
    case DecodeError::too_many_markers: return "too many markers in one frame";
    case DecodeError::newer_schema: return "schema version newer than this build";
    case DecodeError::bad_hierarchy: return "a joint's parent does not precede it (-1 for the root)";
  }
  return "unknown error";
}

struct Encoder::Impl {
  flatbuffers::FlatBufferBuilder fbb{4096};
  std::vector<flatbuffers::Offset<flatbuffers::String>> strings;
  std::vector<wire::Vec3> vec3s;
  std::vector<wire::JointPose> joints;
};

Encoder::Encoder() : impl_(std::make_unique<Impl>()) {}
Encoder::~Encoder() = default;
Encoder::Encoder(Encoder&&) noexcept = default;
Encoder& Encoder::operator=(Encoder&&) noexcept = default;

ByteView Encoder::encode(const MarkerFrame& f) {
  auto& fbb = impl_->fbb;
  fbb.Clear();
  auto subject = fbb.CreateString(f.subject);
  impl_->strings.clear();
  for (const auto& n : f.names) impl_->strings.push_back(fbb.CreateString(n));
  auto names = fbb.CreateVector(impl_->strings);
  impl_->vec3s.clear();
  for (const auto& p : f.positions_mm) impl_->vec3s.push_back(to_wire(p));
  auto positions = fbb.CreateVectorOfStructs(impl_->vec3s);
  auto validity = fbb.CreateVector(reinterpret_cast<const std::uint8_t*>(f.validity.data()),
                                   f.validity.size());
  wire::MarkerFrameBuilder b(fbb);
  b.add_schema_version(schema_version);
  b.add_subject(subject);
  b.add_frame_number(f.frame_number);
  b.add_capture_time_ns(f.capture_time_ns);
  b.add_frame_rate_hz(f.frame_rate_hz);
  wire::Timecode tc;
  if (f.timecode) {
    tc = to_wire(*f.timecode);
    b.add_timecode(&tc);
  }
  b.add_names(names);
  b.add_positions(positions);
  b.add_validity(flatbuffers::Offset<flatbuffers::Vector<wire::MarkerValidity>>(validity.o));
  fbb.Finish(b.Finish(), wire::MarkerFrameIdentifier());
  return view(fbb);
}

ByteView Encoder::encode(const SkeletonDefinition& d) {
  auto& fbb = impl_->fbb;
  fbb.Clear();
  auto subject = fbb.CreateString(d.subject);
  auto solver = fbb.CreateString(d.solver);
  impl_->strings.clear();
  for (const auto& n : d.joint_names) impl_->strings.push_back(fbb.CreateString(n));
  auto names = fbb.CreateVector(impl_->strings);
  auto parents = fbb.CreateVector(d.parents);
  impl_->vec3s.clear();
  for (const auto& p : d.rest_offsets) impl_->vec3s.push_back(to_wire(p));
  auto offsets = fbb.CreateVectorOfStructs(impl_->vec3s);
  auto unit = fbb.CreateString(d.length_unit);
  auto up = fbb.CreateString(d.up_axis);
  auto hand = fbb.CreateString(d.handedness);
  auto profile = fbb.CreateString(d.profile);
  fbb.Finish(wire::CreateSkeletonDefinition(fbb, schema_version, subject, d.version, solver, names,
                                            parents, offsets, unit, up, hand, profile),
             wire::SkeletonDefinitionIdentifier());
  return view(fbb);
}

ByteView Encoder::encode(const PoseFrame& p) {
  auto& fbb = impl_->fbb;
  fbb.Clear();
  auto subject = fbb.CreateString(p.subject);
  impl_->joints.clear();
  for (const auto& j : p.joints)
    impl_->joints.emplace_back(to_wire(j.local_rotation), to_wire(j.local_translation),
                               to_wire(j.global_rotation), to_wire(j.global_translation));
  auto joints = fbb.CreateVectorOfStructs(impl_->joints);
  auto confidence = fbb.CreateVector(p.confidence);
  wire::PoseFrameBuilder b(fbb);
  b.add_schema_version(schema_version);
  b.add_subject(subject);
  b.add_skeleton_version(p.skeleton_version);
  b.add_frame_number(p.frame_number);
  wire::Timecode tc;
  if (p.timecode) {
    tc = to_wire(*p.timecode);
    b.add_timecode(&tc);
  }
  b.add_capture_time_ns(p.capture_time_ns);
  b.add_receive_time_ns(p.receive_time_ns);
  b.add_solve_start_ns(p.solve_start_ns);
  b.add_publish_time_ns(p.publish_time_ns);
  b.add_lookahead_frames(p.lookahead_frames);
  b.add_joints(joints);
  b.add_confidence(confidence);
  b.add_quality(p.quality);
  fbb.Finish(b.Finish(), wire::PoseFrameIdentifier());
  return view(fbb);
}

ByteView Encoder::encode(const StatusReport& s) {
  auto& fbb = impl_->fbb;
  fbb.Clear();
  auto solver = fbb.CreateString(s.solver);
  auto model = fbb.CreateString(s.model);
  std::vector<flatbuffers::Offset<wire::SubjectCalibration>> cals;
  for (const auto& c : s.calibrations)
    cals.push_back(wire::CreateSubjectCalibration(fbb, fbb.CreateString(c.subject), fbb.CreateString(c.state), c.updates, c.rms_mm,
                                                  c.skeleton_version, fbb.CreateString(c.reason)));
  auto calibrations = fbb.CreateVector(cals);
  auto source = fbb.CreateString(s.source);
  auto source_state = fbb.CreateString(s.source_state);
  fbb.Finish(wire::CreateStatus(fbb, schema_version, s.time_ns, solver, model, s.rate_in_hz,
                                s.rate_out_hz, s.frames_in, s.frames_out, s.dropped, s.skipped,
                                s.rejected, s.duplicates, s.latency_p50_us, s.latency_p99_us,
                                s.started_ns, s.source_restarts, s.refused, calibrations, s.subjects_dropped,
                                source, source_state, s.source_silent_ms, s.source_packets, s.source_malformed),
             wire::StatusIdentifier());
  return view(fbb);
}

DecodeError decode(ByteView bytes, MarkerFrame& out) {
  const wire::MarkerFrame* m = nullptr;
  if (auto e = verify(bytes, wire::MarkerFrameIdentifier(), m); e != DecodeError::none) return e;
  if (!m->subject() || !m->names() || !m->positions() || !m->validity())
    return DecodeError::missing_field;
  const auto n = m->names()->size();
  if (m->positions()->size() != n || m->validity()->size() != n) return DecodeError::length_mismatch;
  if (n > max_markers_per_frame) return DecodeError::too_many_markers;
  assign(out.subject, m->subject());
  out.frame_number = m->frame_number();
  out.capture_time_ns = m->capture_time_ns();
  out.frame_rate_hz = m->frame_rate_hz();
  out.timecode = m->timecode() ? std::optional<Timecode>(from_wire(*m->timecode())) : std::nullopt;
  out.names.resize(n);
  out.positions_mm.resize(n);
  out.validity.resize(n);
  for (flatbuffers::uoffset_t i = 0; i < n; ++i) {
    assign(out.names[i], m->names()->Get(i));
    out.positions_mm[i] = from_wire(*m->positions()->Get(i));
    const auto v = static_cast<std::uint8_t>(m->validity()->Get(i));
    // An unknown validity code from a newer sender is treated as "not seen".
    out.validity[i] = v <= 2 ? static_cast<MarkerValidity>(v) : MarkerValidity::occluded;
  }
  return DecodeError::none;
}

DecodeError decode(ByteView bytes, SkeletonDefinition& out) {
  const wire::SkeletonDefinition* s = nullptr;
  if (auto e = verify(bytes, wire::SkeletonDefinitionIdentifier(), s); e != DecodeError::none)
    return e;
  if (!s->joint_names() || !s->parents() || !s->rest_offsets()) return DecodeError::missing_field;
  const auto n = s->joint_names()->size();
  if (s->parents()->size() != n || s->rest_offsets()->size() != n)
    return DecodeError::length_mismatch;
  out.subject = to_string(s->subject());
  out.version = s->version();
  out.solver = to_string(s->solver());
  out.joint_names.resize(n);
  out.parents.resize(n);
  out.rest_offsets.resize(n);
  for (flatbuffers::uoffset_t i = 0; i < n; ++i) {
    assign(out.joint_names[i], s->joint_names()->Get(i));
    out.parents[i] = s->parents()->Get(i);
    if (out.parents[i] < -1 || out.parents[i] >= static_cast<int>(i))
      return DecodeError::bad_hierarchy;
    out.rest_offsets[i] = from_wire(*s->rest_offsets()->Get(i));
  }
  out.length_unit = to_string(s->length_unit());
  out.up_axis = to_string(s->up_axis());
  out.handedness = to_string(s->handedness());
  out.profile = to_string(s->profile());
  return DecodeError::none;
}

DecodeError decode(ByteView bytes, PoseFrame& out) {
  const wire::PoseFrame* p = nullptr;
  if (auto e = verify(bytes, wire::PoseFrameIdentifier(), p); e != DecodeError::none) return e;
  if (!p->joints() || !p->confidence()) return DecodeError::missing_field;
  const auto n = p->joints()->size();
  if (p->confidence()->size() != n) return DecodeError::length_mismatch;
  assign(out.subject, p->subject());
  out.skeleton_version = p->skeleton_version();
  out.frame_number = p->frame_number();
  out.timecode = p->timecode() ? std::optional<Timecode>(from_wire(*p->timecode())) : std::nullopt;
  out.capture_time_ns = p->capture_time_ns();
  out.receive_time_ns = p->receive_time_ns();
  out.solve_start_ns = p->solve_start_ns();
  out.publish_time_ns = p->publish_time_ns();
  out.lookahead_frames = p->lookahead_frames();
  out.joints.resize(n);
  out.confidence.resize(n);
  for (flatbuffers::uoffset_t i = 0; i < n; ++i) {
    const auto* j = p->joints()->Get(i);
    out.joints[i] = JointPose{from_wire(j->local_rotation()), from_wire(j->local_translation()),
                              from_wire(j->global_rotation()), from_wire(j->global_translation())};
    out.confidence[i] = p->confidence()->Get(i);
  }
  out.quality = p->quality();
  return DecodeError::none;
}

DecodeError decode(ByteView bytes, StatusReport& out) {
  const wire::Status* s = nullptr;
  if (auto e = verify(bytes, wire::StatusIdentifier(), s); e != DecodeError::none) return e;
  out.time_ns = s->time_ns();
  out.solver = to_string(s->solver());
  out.model = to_string(s->model());
  out.rate_in_hz = s->rate_in_hz();
  out.rate_out_hz = s->rate_out_hz();
  out.frames_in = s->frames_in();
  out.frames_out = s->frames_out();
  out.dropped = s->dropped();
  out.skipped = s->skipped();
  out.rejected = s->rejected();
  out.duplicates = s->duplicates();
  out.latency_p50_us = s->latency_p50_us();
  out.latency_p99_us = s->latency_p99_us();
  out.started_ns = s->started_ns();
  out.source_restarts = s->source_restarts();
  out.refused = s->refused();
  out.subjects_dropped = s->subjects_dropped();
  out.source = to_string(s->source());
  out.source_state = to_string(s->source_state());
  out.source_silent_ms = s->source_silent_ms();
  out.source_packets = s->source_packets();
  out.source_malformed = s->source_malformed();
  out.calibrations.clear();
  if (s->calibrations())
    for (const auto* c : *s->calibrations())
      if (c)
        out.calibrations.push_back(
            {to_string(c->subject()), to_string(c->state()), c->updates(), c->rms_mm(), c->skeleton_version(), to_string(c->reason())});
  return DecodeError::none;
}

}  // namespace usolver
