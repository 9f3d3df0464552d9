// Writes the seed corpus of every fuzz target into DIR/<target>/ from what the project ships:
// the demo capture (cut to a few frames, float and as stored), its frames as wire messages and as
// a recording, a pose, a skeleton and a status message, and the shipped streaming model.
// Usage: fuzz_seeds DIR
#include <filesystem>
#include <fstream>

#include "usolver/replay/c3d_marker_frame.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/replay/c3d_writer.hpp"
#include "usolver/capture/natnet_message.hpp"
#include "usolver/capture/qtm_packet.hpp"
#include "usolver/replay/demo_capture.hpp"
#include "usolver/replay/recording.hpp"
#include "usolver/core/data_dir.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"

namespace fs = std::filesystem;
using namespace usolver;

namespace {
void write(const fs::path& path, ByteView bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data), static_cast<std::streamsize>(bytes.size));
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const fs::path dir = argv[1];
  for (const char* t : {"c3d", "recording", "wire", "model", "actor", "natnet", "qtm"}) fs::create_directories(dir / t);
  // An actor file as usolver-calibrate writes them, cut to three joints and two markers.
  std::ofstream(dir / "actor/three-joints.json")
      << R"({"format": "usolver-actor", "version": 1, "units": "mm", "name": "seed", "skeleton": "cmu-asf-23", "layout": "cmu41",)"
      << R"( "rms_mm": 4.8, "source": "fuzz_seeds", "joints": [{"name": "root", "parent": ""},)"
      << R"( {"name": "lfemur", "parent": "root", "offset_mm": [0.0, 95.2, -70.1]},)"
      << R"( {"name": "ltibia", "parent": "lfemur", "offset_mm": [0.0, 0.0, -404.0], "poorly_constrained": true}],)"
      << R"( "markers": [{"name": "LFWT", "joint": "root", "offset_mm": [99.4, 124.9, -18.9], "residual_mm": 5.8},)"
      << R"( {"name": "LKNE", "joint": "lfemur", "offset_mm": [11.8, 204.8, -320.6], "residual_mm": 5.9, "poorly_constrained": true}]})";
  C3dTake take = read_c3d(demo_capture_path());
  C3dTake cut = take;
  cut.frame_count = 4;
  cut.positions_mm.resize(static_cast<std::size_t>(cut.frame_count) * cut.point_count * 3);
  cut.valid.resize(static_cast<std::size_t>(cut.frame_count) * cut.point_count);
  write_c3d((dir / "c3d/demo-4-frames.c3d").string(), cut);
  Encoder enc;
  RecordingWriter rec((dir / "recording/demo-8-frames.usrec").string());
  MarkerFrame frame;
  frame.subject = "cmu_01_01";
  for (int i = 0; i < 8; ++i) {
    fill_marker_frame(take, 40 + i, frame);
    const auto v = enc.encode(frame);
    if (i < 2) write(dir / ("wire/marker-" + std::to_string(i) + ".bin"), v);
    rec.write({static_cast<std::uint64_t>(i), topic(MessageKind::marker_frame, frame.subject), {v.data, v.data + v.size}});
  }
  rec.flush();
  PoseFrame pose;
  pose.subject = "cmu_01_01";
  pose.joints.resize(2);
  pose.confidence = {1.f, 0.5f};
  write(dir / "wire/pose.bin", enc.encode(pose));
  SkeletonDefinition skeleton;
  skeleton.subject = "cmu_01_01";
  skeleton.joint_names = {"root", "lowerback"};
  skeleton.parents = {-1, 0};
  skeleton.rest_offsets = {{0, 0, 0}, {0, 0, 100}};
  write(dir / "wire/skeleton.bin", enc.encode(skeleton));
  StatusReport status;
  status.solver = "usolver";
  write(dir / "wire/status.bin", enc.encode(status));
  fs::copy_file(data_path("models/usolver-cmu41-stream.safetensors"), dir / "model/usolver-cmu41-stream.safetensors",
                fs::copy_options::overwrite_existing);
  // NatNet and QTM RT: a frame of the demo capture's first subject frame in each bitstream, a model
  // definition, a server info; a QTM greeting, parameters and data packet in one stream.
  auto raw = [](const std::vector<std::uint8_t>& b) { return ByteView{b.data(), b.size()}; };
  NatNetFrame nf;
  nf.frame = 40;
  NatNetMarkerSet set{"cmu_01_01", {}};
  NatNetModelDef model;
  model.marker_sets.push_back({"cmu_01_01", {}});
  QtmFrame qf;
  qf.frame = 40;
  qf.residuals = true;
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < 8 && k < frame.names.size(); ++k) {
    const auto& p = frame.positions_mm[k];
    set.markers.push_back({p.x / 1000.f, p.z / 1000.f, -p.y / 1000.f});
    model.marker_sets[0].markers.push_back(frame.names[k]);
    nf.labeled.push_back({1, static_cast<std::uint16_t>(k + 1), set.markers.back(), 0.014f, 0x0a, 0.f});
    qf.markers.push_back({p.x, p.y, p.z});
    qf.residual.push_back(0.5f);
    labels.push_back("cmu_01_01:" + frame.names[k]);
  }
  nf.marker_sets.push_back(set);
  model.rigid_bodies.push_back({"cmu_01_01", 1, -1, {}, {}, {}, {}});
  for (const auto& [v, name] : {std::pair{NatNetVersion{3, 0}, "3.0"}, {NatNetVersion{4, 1}, "4.1"}}) {
    write(dir / (std::string("natnet/frame-") + name + ".bin"), raw(encode_natnet(nf, v)));
    write(dir / (std::string("natnet/modeldef-") + name + ".bin"), raw(encode_natnet(model, v)));
  }
  NatNetServerInfo info;
  info.application = "usolver-replay";
  info.natnet_version = {4, 1, 0, 0};
  write(dir / "natnet/serverinfo.bin", raw(encode_natnet(info)));
  std::vector<std::uint8_t> qtm = encode_qtm(QtmType::command, "QTM RT Interface connected");
  for (const auto& p : {encode_qtm(QtmType::xml, qtm_parameters_xml(labels, 120, true, true)), encode_qtm_frame(qf)})
    qtm.insert(qtm.end(), p.begin(), p.end());
  write(dir / "qtm/stream.bin", raw(qtm));
  return 0;
}
