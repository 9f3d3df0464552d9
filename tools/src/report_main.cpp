// usolver-report: solves a C3D take and writes one self-contained HTML page to look at the solve:
// stick figures over the markers, a joint's trajectory, and, given a ground-truth solve (ASF/AMC),
// the metrics and the error per joint.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/metrics.hpp"
#include "usolver/motion/paired_take.hpp"
#include "usolver/motion/skeleton_profile.hpp"
#include "usolver/network/take_solvers.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/report/html_report.hpp"
#include "usolver/tools/tool_main.hpp"


namespace {

using namespace usolver;
using namespace usolver::motion;
using namespace usolver::network;

struct Options {
  std::string in, out, model, asf, amc, joint = "rwrist", actor;  // model "": the shipped one of the protocol
  std::int64_t truth_start = 0;  // C3D frame number of the AMC's frame 1; 0 = the capture's first
  std::vector<std::int64_t> frames;
  bool live = false;
  int threads = 2;
};

int write_report(Options o) {
  if (o.model.empty()) o.model = default_take_solver_model(o.live ? "usolver-stream" : "usolver");
  configure_torch(o.threads);
  const std::unique_ptr<TakeSolver> solver = make_take_solver("usolver", o.model, 16, o.threads);
  const ModelInfo& info = solver->info();
  const C3dTake c3d = read_c3d(o.in);
  MarkerTrajectories capture{c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid};
  report::SolvedTake take;
  take.title = o.in;
  take.rate_hz = c3d.rate_hz;
  take.joint_names = info.joints;
  take.parents = info.parents;

  // With a ground truth, the report covers the frames the two takes share.
  int first = 0, count = static_cast<int>(c3d.frame_count);
  const bool has_truth = !o.asf.empty();
  if (has_truth) {
    const Take solve = read_amc(read_asf(o.asf), o.amc);
    const SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
    if (profile.joints != info.joints) throw BadInputError(o.model + ": its joints are not the skeleton profile's");
    PairedTake paired;
    try {
      paired = pair_capture_with_solve(capture, c3d.first_frame, solve, profile, o.truth_start ? o.truth_start : c3d.first_frame);
    } catch (const BadInputError& e) {
      throw BadInputError(o.amc + " with " + o.in + " (--truth-start): " + e.what());
    }
    first = paired.first;
    count = paired.frames();
    capture = std::move(paired.markers);
    take.truth = std::move(paired.truth);
  }
  take.first_frame = c3d.first_frame + first;
  take.frames = count;
  take.markers = capture.marker_count();
  take.marker_positions_mm = capture.positions_mm;
  take.marker_observed = capture.valid;

  std::vector<std::string> missing;
  const auto slotted = to_model_slots(capture, info.markers, &missing);
  if (missing.size() == info.markers.size()) throw BadInputError(o.in + ": none of the model's markers is in the capture");
  // An actor model solves as --actor's actor, else as the one calibrated on this take; any
  // network's pose is drawn as published, on the actor's bones when there is one (take_solvers.hpp).
  std::string actor_fact;
  if (info.config.actor || !o.actor.empty()) {
    const fit::Actor a = o.actor.empty() ? fit::calibrate_take(info, load_marker_layout(default_marker_layout_path()), slotted)
                                         : fit::load_actor(o.actor);
    if (!solver->use_actor(a)) throw BadInputError(o.model + ": its marker slots are not the shipped layout's, so it cannot use an actor");
    actor_fact = o.actor.empty() ? "calibrated on this take (RMS " + std::to_string(a.rms_mm).substr(0, 4) + " mm)" : o.actor;
  }
  const auto t0 = std::chrono::steady_clock::now();
  take.solved = solver->solve(slotted, o.live ? Protocol::live : Protocol::offline, c3d.rate_hz);
  const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  take.facts = {{"capture", o.in + " (" + std::to_string(c3d.frame_count) + " frames at " + std::to_string(static_cast<int>(c3d.rate_hz)) + " Hz)"},
                {"frames shown", std::to_string(take.first_frame) + " .. " + std::to_string(take.first_frame + count - 1)},
                {"model", o.model + " (T = " + std::to_string(info.config.frames) + ")"},
                {"protocol", o.live ? "live: each frame from the window that ends at it" : "offline: whole windows"},
                {"solve time", std::to_string(solve_s).substr(0, 5) + " s on " + std::to_string(o.threads) + " threads"}};
  if (!actor_fact.empty()) take.facts.push_back({"actor", actor_fact});
  if (!missing.empty()) {
    std::string m;
    for (const auto& s : missing) m += (m.empty() ? "" : " ") + s;
    take.facts.push_back({"model markers absent from the capture", m});
  }
  if (has_truth) {
    take.facts.push_back({"ground truth", o.asf + " + " + o.amc});
    const int J = static_cast<int>(info.joints.size());
    take.metrics = {{"MPJPE", {mpjpe_mm(take.solved.data(), take.truth.data(), count, J), "mm"}},
                    {"MPJRE", {mpjre_deg(take.solved.data(), take.truth.data(), count, J), "deg"}},
                    {"acceleration error", {acceleration_error_mm(take.solved.data(), take.truth.data(), count, J), "mm/frame^2"}}};
    const MarkerLayout layout = load_marker_layout(default_marker_layout_path());
    if (layout.names() == info.markers) {
      const BoundLayout bound = bind_layout(layout, info.joints);
      const std::vector<float> offsets = flat_offsets_mm(bound);
      take.metrics.insert(take.metrics.begin() + 2,
                          {"MPMPE", {mpmpe_mm(take.solved.data(), take.truth.data(), count, J, bound, offsets.data()), "mm"}});
    }
  }

  report::ReportView view;
  const auto joint = std::find(info.joints.begin(), info.joints.end(), o.joint);
  if (joint == info.joints.end()) throw BadInputError("--joint: the model has no joint '" + o.joint + "'");
  view.trajectory_joint = static_cast<int>(joint - info.joints.begin());
  for (auto f : o.frames) {
    if (f < take.first_frame || f >= take.first_frame + count)
      throw BadInputError("--frames: frame " + std::to_string(f) + " is outside " + std::to_string(take.first_frame) + " .. " +
                          std::to_string(take.first_frame + count - 1));
    view.figure_frames.push_back(static_cast<int>(f - take.first_frame));
  }
  const std::string html = report::render_html_report(take, view);
  std::ofstream out(o.out);
  if (!out || !(out << html)) throw BadInputError(o.out + ": cannot write");
  spdlog::info("wrote {} ({} frames, {:.0f} KB; {}, {} protocol){}", o.out, count, html.size() / 1024.0, o.model,
               o.live ? "live" : "offline", has_truth ? fmt::format("; MPJPE {:.1f} mm", take.metrics[0].second.first) : "");
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Solves a C3D take and writes one self-contained HTML page to look at the solve.", "usolver-report"};
  Options o;
  app.add_option("capture", o.in, "C3D take")->required();
  app.add_option("-o,--output", o.out, "HTML file to write")->required();
  app.add_option("--model", o.model, "U-Solver model file (default: the shipped window model offline, the "
                                     "streaming model with --live, as usolver-live runs it)");
  auto* asf = app.add_option("--asf", o.asf, "ground-truth skeleton (ASF) of the same take");
  auto* amc = app.add_option("--amc", o.amc, "ground-truth motion (AMC) of the same take");
  asf->needs(amc);
  amc->needs(asf);
  app.add_option("--truth-start", o.truth_start, "C3D frame number of the AMC's frame 1 (CMU captures: 40; default: the capture's first)");
  app.add_option("--frames", o.frames, "C3D frame numbers for the stick figures (default: four spread over the take)")->delimiter(',');
  app.add_option("--joint", o.joint, "joint whose trajectory is plotted")->capture_default_str();
  app.add_option("--actor", o.actor, "the actor (usolver-calibrate's ACTOR.json): an actor model's input, every model's bones "
                 "(default: an actor model calibrates the take)")
      ->check(CLI::ExistingFile);
  app.add_flag("--live", o.live, "solve each frame from the window that ends at it, as usolver-live does");
  app.add_option("--threads", o.threads, "LibTorch threads (a streaming model: stretches of each take solved in parallel)")->check(CLI::Range(1, 64))->capture_default_str();
  return tool_main(app, argc, argv, [&] { return write_report(o); });
}
