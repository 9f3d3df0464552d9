// usolver-calibrate: an actor's bone offsets and marker offsets from a take of their markers
// alone (a range of motion is best), written as ACTOR.json for every later take of that actor.
#include <cstdio>

#include "usolver/fit/take_calibration.hpp"
#include "usolver/network/model_metadata.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/network/shipped_models.hpp"
#include "usolver/motion/skeleton_file.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/tools/guide_flags.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {

using namespace usolver;
using namespace usolver::motion;

struct Options {
  std::string in, out, model, layout = default_marker_layout_path(), name, skeleton;
  GuideFlags guide;
  std::int64_t start = -1, end = -1;  // C3D frame numbers, inclusive; -1 = the take's own
  int frames = 60;
};

int calibrate(const Options& o, const std::string& command) {
  const std::string model = o.model.empty() ? network::shipped_model(network::kWindowModel) : o.model;
  const network::ModelInfo info = network::read_model_info(model, network::read_safetensors(model));
  const MarkerLayout layout = load_marker_layout(o.layout);
  if (layout.names() != info.markers)
    throw BadInputError(o.layout + ": its markers are not the marker slots of " + model + " (" + info.layout + ")");

  const C3dTake c3d = read_c3d(o.in);
  for (const auto& w : c3d.warnings) spdlog::warn("{}: {}", o.in, w);
  const std::int64_t first = c3d.first_frame, last = c3d.first_frame + c3d.frame_count - 1;
  const std::int64_t start = o.start < 0 ? first : o.start, end = o.end < 0 ? last : o.end;
  if (start < first || end > last || start > end)
    throw BadInputError("--start " + std::to_string(start) + " --end " + std::to_string(end) + ": expected frames within " +
                        o.in + "'s " + std::to_string(first) + ".." + std::to_string(last));
  std::vector<std::string> missing;
  const MarkerTrajectories slotted =
      motion::to_model_slots({c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid}, info.markers, &missing);
  if (missing.size() == info.markers.size()) throw BadInputError(o.in + ": none of the layout's markers is in the capture");
  for (const auto& m : missing) spdlog::warn("{}: no marker {}; its offset stays the layout model's", o.in, m);

  const std::size_t M = info.markers.size();
  fit::BodyCalibration report;
  std::vector<Vec3> bones;
  if (!o.skeleton.empty()) bones = profile_bones_of_file(o.skeleton, load_skeleton_profile(default_skeleton_profile_path()));
  const std::vector<Vec3>* given = o.skeleton.empty() ? nullptr : &bones;
  const int from = static_cast<int>(start - first), count = static_cast<int>(end - start + 1);
  const fit::TakeGuides guides = calibration_guides(o.guide, info, layout, slotted, from, count, given);
  fit::Actor actor = fit::calibrate_take(info, layout, slotted, from, count, o.frames, &report, given, &guides);
  if (!o.skeleton.empty()) spdlog::info("bones from {} (the stage's skeleton); only the markers were calibrated", o.skeleton);
  if (report.frames.empty()) throw BadInputError(o.in + ": no frame in " + std::to_string(start) + ".." + std::to_string(end) + " sees enough markers to calibrate on");
  actor.name = o.name;
  actor.source = command + " (frames " + std::to_string(start) + ".." + std::to_string(end) + " of " + o.in + ", " +
                 std::to_string(report.frames.size()) + " picked, " + (o.guide.markers_only ? "markers only" : "guided by U-Solver's joints") + ")";

  std::printf("Calibrated %s frames %lld..%lld on %zu frames picked for pose variety; RMS residual %.1f mm\n\n", o.in.c_str(),
              static_cast<long long>(start), static_cast<long long>(end), report.frames.size(), report.rms_mm);
  std::printf("| marker | joint | offset mm (x, y, z) | change from the layout mm | RMS residual mm | frames | posterior / prior sigma (mean of the axes) |\n");
  std::printf("|---|---|---|---:|---:|---:|---|\n");
  std::vector<std::string> weak;
  for (std::size_t m = 0; m < M; ++m) {
    const auto& c = report.markers[m];
    const Vec3 o_m = actor.body.marker_mm[m];
    std::printf("| %s | %s | %.1f, %.1f, %.1f | %.1f | %.1f | %d | %.2f%s |\n", info.markers[m].c_str(),
                layout.markers[m].joint.c_str(), o_m.x(), o_m.y(), o_m.z(), (o_m - layout.markers[m].offset_mm).norm(),
                report.residuals[m].rms_mm, report.residuals[m].frames,
                (c.posterior_sigma_mm.array() / c.prior_sigma_mm.array()).mean(), c.poorly_constrained ? " **poorly constrained**" : "");
    if (c.poorly_constrained) weak.push_back("marker " + info.markers[m]);
  }
  std::printf("\n| bone | length mm | template mm | posterior / prior sigma of the length |\n|---|---:|---:|---|\n");
  for (std::size_t j = 1; j < info.joints.size(); ++j) {
    const auto& c = report.bones[j];
    const Vec3 rest(info.rest_offsets_mm[3 * j], info.rest_offsets_mm[3 * j + 1], info.rest_offsets_mm[3 * j + 2]);
    std::printf("| %s | %.1f | %.1f | %.2f%s |\n", info.joints[j].c_str(), actor.body.bone_mm[j].norm(), rest.norm(),
                c.posterior_sigma_mm.x() / c.prior_sigma_mm.x(), c.poorly_constrained ? " **poorly constrained**" : "");
    if (c.poorly_constrained) weak.push_back("bone " + info.joints[j]);
  }
  if (weak.empty()) {
    std::printf("\nEvery bone length and marker offset is pinned by the motion.\n");
  } else {
    std::string list;
    for (const auto& w : weak) list += (list.empty() ? "" : ", ") + w;
    std::printf("\nPoorly constrained (the motion hardly moved them; they stay near the layout model's): %s\n", list.c_str());
    spdlog::warn("{} of {} bones and markers are poorly constrained by this take; a range-of-motion take pins them", weak.size(),
                 info.joints.size() - 1 + M);
  }
  fit::save_actor(actor, o.out);
  spdlog::info("wrote {}", o.out);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Calibrates an actor (bone and marker offsets) from a take of their markers alone.", "usolver-calibrate"};
  std::string command = "usolver-calibrate";
  for (int i = 1; i < argc; ++i) command += " " + std::string(argv[i]);
  Options o;
  app.add_option("input", o.in, "C3D take of the actor (a range of motion is best)")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--output", o.out, "ACTOR.json to write")->required();
  app.add_option("--model", o.model, "model whose skeleton profile and marker slots the actor is in (default: the shipped one)")->check(CLI::ExistingFile);
  app.add_option("--layout", o.layout, "layout model: the priors on marker offsets (default: the shipped one)")->check(CLI::ExistingFile);
  app.add_option("--start", o.start, "first C3D frame to use (default: the take's first)")->check(CLI::NonNegativeNumber);
  app.add_option("--end", o.end, "last C3D frame to use (default: the take's last)")->check(CLI::NonNegativeNumber);
  app.add_option("--frames", o.frames, "frames picked for pose variety")->check(CLI::Range(2, 1000));
  app.add_option("--name", o.name, "the actor's name, for people");
  app.add_option("--skeleton", o.skeleton, "the actor's skeleton from the stage's own calibration (an ASF, or a BVH of the profile's "
                 "skeleton as usolver-solve writes it): its bones are kept, only the markers are calibrated")->check(CLI::ExistingFile);
  add_guide_flags(app, o.guide);
  return tool_main(app, argc, argv, [&] { return calibrate(o, command); });
}
