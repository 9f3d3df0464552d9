// usolver-solve: solves a whole C3D take with a model and writes CSV (global joint transforms)
// or BVH (a skeleton and its motion, for Blender and other tools).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>

#include "usolver/motion/joint_values.hpp"
#include "usolver/motion/world_frame.hpp"
#include "usolver/network/take_solvers.hpp"
#include "usolver/motion/skeleton_file.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/capture/label_map.hpp"
#include "usolver/tools/guide_flags.hpp"
#include "usolver/tools/solver_flags.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {

using namespace usolver;
using namespace usolver::motion;
using namespace usolver::network;

void write_csv(const std::string& path, const C3dTake& c3d, const ModelInfo& info, const std::vector<float>& y) {
  std::ofstream out(path);
  if (!out) throw BadInputError(path + ": cannot write");
  const int J = info.config.joints;
  out << "frame,joint,x,y,z,qw,qx,qy,qz\n";
  char line[256];
  for (std::int64_t t = 0; t < c3d.frame_count; ++t)
    for (int j = 0; j < J; ++j) {
      const float* v = &y[(static_cast<std::size_t>(t) * J + j) * kJointValues];
      const Quat q = matrix_to_quaternion(joint_rotation(v));
      std::snprintf(line, sizeof line, "%lld,%s,%.2f,%.2f,%.2f,%.6f,%.6f,%.6f,%.6f\n", static_cast<long long>(c3d.first_frame + t),
                    info.joints[j].c_str(), v[6], v[7], v[8], q.w(), q.x(), q.y(), q.z());
      out << line;
    }
}

// BVH in the ASF axes (Y up), centimetres. Every solver's pose is rigid (take_solvers.hpp), so
// each OFFSET is the bone the solve's rotations carry: R_parent^T (p_joint - p_parent), the same
// in every frame (its per-axis median, against rounding).
void write_bvh(const std::string& path, const C3dTake& c3d, const ModelInfo& info, const std::vector<float>& y) {
  std::ofstream out(path);
  if (!out) throw BadInputError(path + ": cannot write");
  const int J = info.config.joints, F = static_cast<int>(c3d.frame_count);
  const Mat3 A = asf_to_c3d(1.0).A, At = A.transpose();  // world (C3D) -> BVH axes: At
  auto values = [&](int t, int j) { return &y[(static_cast<std::size_t>(t) * J + j) * kJointValues]; };
  auto pos = [&](int t, int j) { return joint_position_mm(values(t, j)); };
  std::vector<Vec3> offsets(J, Vec3::Zero());
  std::vector<double> axis(static_cast<std::size_t>(F));
  for (int j = 1; j < J && F > 0; ++j)
    for (int k = 0; k < 3; ++k) {
      for (int t = 0; t < F; ++t)
        axis[t] = (joint_rotation(values(t, info.parents[j])).transpose() * (pos(t, j) - pos(t, info.parents[j])))[k];
      std::nth_element(axis.begin(), axis.begin() + F / 2, axis.end());
      offsets[j][k] = axis[F / 2];
    }
  for (int j = 1; j < J; ++j) offsets[j] = At * offsets[j] / 10.0;
  std::vector<std::vector<int>> children(J);
  for (int j = 1; j < J; ++j) children[info.parents[j]].push_back(j);
  std::vector<int> order;  // depth-first, the order channels appear in
  out << "HIERARCHY\n";
  auto emit = [&](auto&& self, int j, int depth) -> void {
    const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
    out << pad << (j == 0 ? "ROOT " : "JOINT ") << info.joints[j] << "\n" << pad << "{\n";
    out << pad << "  OFFSET " << offsets[j].x() << " " << offsets[j].y() << " " << offsets[j].z() << "\n";
    out << pad << "  CHANNELS " << (j == 0 ? "6 Xposition Yposition Zposition " : "3 ") << "Zrotation Xrotation Yrotation\n";
    order.push_back(j);
    for (int c : children[j]) self(self, c, depth + 1);
    if (children[j].empty()) {
      const Vec3 tip = offsets[j].norm() > 1e-6 ? Vec3(offsets[j] * 0.25) : Vec3(0, 5, 0);
      out << pad << "  End Site\n" << pad << "  {\n" << pad << "    OFFSET " << tip.x() << " " << tip.y() << " " << tip.z() << "\n" << pad << "  }\n";
    }
    out << pad << "}\n";
  };
  emit(emit, 0, 0);
  out << "MOTION\nFrames: " << F << "\nFrame Time: " << 1.0 / c3d.rate_hz << "\n";
  char num[48];
  for (int t = 0; t < F; ++t) {
    std::string line;
    for (int j : order) {
      const Mat3 R = joint_rotation(values(t, j));
      const Mat3 parent = j == 0 ? Mat3::Identity() : joint_rotation(values(t, info.parents[j]));
      const Mat3 local = At * (parent.transpose() * R) * A;
      if (j == 0) {
        const Vec3 p = At * pos(t, 0) / 10.0;
        for (int k = 0; k < 3; ++k) std::snprintf(num, sizeof num, "%.4f ", p[k]), line += num;
      }
      const Vec3 e = local.eulerAngles(2, 0, 1) * 180.0 / M_PI;  // local = Rz Rx Ry
      for (int k = 0; k < 3; ++k) std::snprintf(num, sizeof num, "%.4f ", e[k]), line += num;
    }
    line.back() = '\n';
    out << line;
  }
}

struct Options {
  std::string in, out, solver = "usolver", model, labels, actor, skeleton;
  bool live = false, calibrate = false, no_calibrate = false, refine = false, no_refine = false;
  int threads = 2, batch = 32;
  GuideFlags guide;
};

// The actor the take is solved with: --actor's, or (the default) calibrated on the take itself,
// guided (guide_flags.hpp). None with --no-calibrate, for a solver whose slots are not the shipped
// layout's, or when the default calibration finds no plausible actor (the template then, as
// usolver-live keeps a subject's); an explicit --calibrate fails instead.
std::optional<fit::Actor> actor_of(const Options& o, const ModelInfo& info, const MarkerTrajectories& slotted, bool conditioned) {
  if (!o.actor.empty()) return fit::load_actor(o.actor);
  const bool explicit_calibration = o.calibrate || !o.skeleton.empty() || o.guide.markers_only || !o.guide.model.empty();
  if (o.no_calibrate) {
    if (explicit_calibration) throw BadInputError("--no-calibrate: --calibrate, --skeleton, --markers-only and --guide say how to calibrate");
    return std::nullopt;
  }
  const MarkerLayout layout = load_marker_layout(default_marker_layout_path());
  if (layout.names() != info.markers && !explicit_calibration) {
    spdlog::info("the {} solver's marker slots are not the {} layout's: solving without calibrating an actor", o.solver, layout.name);
    return std::nullopt;
  }
  std::vector<Vec3> bones;
  if (!o.skeleton.empty()) bones = profile_bones_of_file(o.skeleton, load_skeleton_profile(default_skeleton_profile_path()));
  const std::vector<Vec3>* given = o.skeleton.empty() ? nullptr : &bones;
  try {
    const fit::TakeGuides guides = calibration_guides(o.guide, info, layout, slotted, 0, -1, given);
    fit::Actor actor = fit::calibrate_take(info, layout, slotted, 0, -1, 60, nullptr, given, &guides);
    spdlog::info("calibrated the actor on {} itself{}: RMS residual {:.1f} mm", o.in, o.skeleton.empty() ? "" : " on the bones of " + o.skeleton,
                 actor.rms_mm);
    return actor;
  } catch (const BadInputError& e) {
    if (explicit_calibration || conditioned) throw;
    spdlog::warn("{}; solving on the template (--no-calibrate says so and skips the calibration)", e.what());
    return std::nullopt;
  }
}

int solve(const Options& o) {
  configure_torch(o.threads);
  const std::string& in = o.in;
  const std::string& out = o.out;
  const std::string& solver_name = o.solver;
  const bool csv = out.size() > 4 && out.substr(out.size() - 4) == ".csv";
  const bool bvh = out.size() > 4 && out.substr(out.size() - 4) == ".bvh";
  if (!csv && !bvh) throw BadInputError("-o: expected a file ending in .csv or .bvh, got '" + out + "'");
  const std::unique_ptr<TakeSolver> solver = make_take_solver(solver_name, o.model, o.batch, o.threads);
  const ModelInfo& info = solver->info();
  spdlog::info("solver {} on {}{}", solver_name, o.model.empty() ? default_take_solver_model(solver_name) : o.model,
               o.model.empty() ? " (its shipped model)" : "");
  C3dTake c3d = read_c3d(in);
  for (const auto& w : c3d.warnings) spdlog::warn("{}: {}", in, w);
  if (!o.labels.empty()) LabelMap::load(o.labels).apply(c3d.labels);
  std::vector<std::string> missing;
  const MarkerTrajectories slotted =
      to_model_slots({c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid}, info.markers, &missing);
  if (missing.size() == info.markers.size())
    throw BadInputError(in + ": none of the model's " + std::to_string(missing.size()) + " markers (e.g. " + missing[0] +
                        ") is in the capture");
  for (const auto& m : missing) spdlog::warn("{}: no marker {}; solved as always occluded", in, m);
  const std::optional<fit::Actor> actor = actor_of(o, info, slotted, solver->conditioned_on_actor());
  bool with_actor = false;
  if (actor && (with_actor = solver->use_actor(*actor)))
    spdlog::info("solving with the actor {}", o.actor.empty() ? "calibrated on the take" : o.actor);
  else if (actor)
    spdlog::warn("solver {} cannot use an actor (its marker slots are not the shipped layout's); solving without it", solver_name);
  // A network's frames refined onto the actor's markers: the default with an actor (docs/calibration.md,
  // "The default solve"); --refine asks for it even on the template.
  if (o.refine && !solver->refine_with_markers(fit::RefineOptions{}))
    throw BadInputError("--refine: the " + solver_name + " solver has no marker refinement (networks on the shipped layout do)");
  if (!o.refine && with_actor && !o.no_refine && solver->refine_with_markers(fit::RefineOptions{}))
    spdlog::info("each frame refined onto the actor's markers (--no-refine: the network's pose on the actor's bones only)");
  const auto t0 = std::chrono::steady_clock::now();
  const auto y = solver->solve(slotted, o.live ? Protocol::live : Protocol::offline, c3d.rate_hz);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (csv) write_csv(out, c3d, info, y);
  else write_bvh(out, c3d, info, y);
  spdlog::info("solved {} frames of {} with {} ({} protocol) in {:.2f} s ({:.0f} frames/s); wrote {}", c3d.frame_count, in,
               solver_name, o.live ? "live" : "offline", s, c3d.frame_count / s, out);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Solves a whole C3D take with U-Solver: CSV of global joint transforms, or BVH. By default the actor is calibrated "
               "on the take itself and each frame refined onto it (docs/calibration.md).", "usolver-solve"};
  Options o;
  app.add_option("input", o.in, "C3D take")->required()->check(CLI::ExistingFile);
  app.add_option("--labels", o.labels, "MAP.json: rename the take's markers onto the model's ({\"markers\": {...}}); "
                 "a name it does not know is reported once")->check(CLI::ExistingFile);
  app.add_option("-o,--output", o.out, "OUT.csv (frame,joint,x,y,z,qw,qx,qy,qz; mm, C3D frame) or OUT.bvh")->required();
  app.add_option("--solver", o.solver, "which solver:" + take_solver_help())->check(CLI::IsMember(take_solver_list()))->capture_default_str();
  app.add_option("--model", o.model, "model file (default: the solver's shipped one; ik: the skeleton it declares)")->check(CLI::ExistingFile);
  app.add_flag("--live", o.live, "each frame from the window that ends at it, as usolver-live solves");
  app.add_option("--threads", o.threads, "LibTorch threads (a streaming model: stretches of the take solved in parallel)")->check(CLI::Range(1, 256));
  app.add_option("--batch", o.batch, "windows per forward pass")->check(CLI::Range(1, 4096));
  auto* actor_opt = app.add_option("--actor", o.actor, "ACTOR.json from usolver-calibrate: solve with that actor instead of calibrating one "
                                   "(ik: its body; usolver-actor: its actor input; every network: its bones, which the published pose is "
                                   "forward kinematics on)")->check(CLI::ExistingFile);
  app.add_flag("--calibrate", o.calibrate, "calibrate the actor on the take itself first (the default; explicit: a take that gives no "
               "plausible actor is an error, not the template)")->excludes(actor_opt);
  app.add_flag("--no-calibrate", o.no_calibrate, "solve on the template (the model's reference skeleton and layout), no actor")
      ->excludes(actor_opt);
  app.add_option("--skeleton", o.skeleton, "the actor's skeleton from the stage's own calibration (an ASF, or a BVH of the profile's "
                 "skeleton); its bones are kept, only the markers are calibrated")->check(CLI::ExistingFile)->excludes(actor_opt);
  add_guide_flags(app, o.guide);
  add_refine_flag(app, o.refine);
  app.add_flag("--no-refine", o.no_refine, "with an actor: publish the network's pose on the actor's bones without refining each frame "
               "onto its markers")->excludes("--refine");
  return tool_main(app, argc, argv, [&] { return solve(o); });
}
