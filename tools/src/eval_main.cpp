// usolver-eval: MPJPE / MPJRE / MPMPE / acceleration error of a solver on the held-out synthetic
// test split (clean and at the paper's noise) and on the real paired takes cmu-01_01, cmu-05_13 and cmu-02_01;
// offline, live and (for a solver that takes an actor) calibrated on the take itself.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "usolver/core/data_dir.hpp"
#include "usolver/evaluation/evaluation.hpp"
#include "usolver/tools/solver_flags.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {

using namespace usolver;
using namespace usolver::network;

struct Options {
  std::string solver = "usolver", model, data = shared_data_dir(), json;
  std::uint64_t seed = 7;
  int max_takes = 0, batch = 16, threads = 2;
  bool per_joint = false, no_hold_out = false, refine = false, actor_error = false, free_joints = false, markers_only = false, template_bones = false;
  int calibration_error = -1;  // seconds to calibrate on (0: whole takes); -1: score the solver instead
  double limb_rotation = 0;    // degrees, RandomizationConfig::limb_rotation_deg
  fit::RefineOptions refine_options;
};

// The calibration's scoreboard: usolver-calibrate's actor against the oracle on every real paired
// take, per joint and per marker, and ik's MPJPE with the template, the calibration and the oracle.
int actor_error(const Options& o, const Evaluation& eval, TakeSolver& ik) {
  const auto rows = eval.actor_error(ik);
  const ModelInfo& info = ik.info();
  std::printf("usolver-calibrate's actor (whole take, the layout model fitted without it, guided by the streaming model's joints on the bones the skeletons' proportions, learnt without the take's subject, predict from them) against the actor the take's Vicon solve "
              "implies (usolver-data oracle-actor), at rest with the marker centroids aligned; ik's MPJPE against the Vicon solve with "
              "each actor\n\n");
  std::printf("| take | joints mean mm | markers mean mm | template's joints mean mm | --skeleton markers mean mm | "
              "ik, template (held-out layout) MPJPE mm | ik --calibrate MPJPE mm | ik --calibrate --skeleton MPJPE mm | "
              "ik, oracle actor MPJPE mm | oracle's own marker RMS mm |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& r : rows)
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", r.take.c_str(), r.mean_joint_mm, r.mean_marker_mm,
                r.template_mean_joint_mm, r.skeleton_mean_marker_mm, r.ik_template_mpjpe_mm, r.ik_calibrated_mpjpe_mm,
                r.ik_skeleton_mpjpe_mm, r.ik_oracle_mpjpe_mm, r.oracle_rms_mm);
  auto per = [&](const char* title, const std::vector<std::string>& names, auto values) {
    std::printf("\n%s, mm\n\n| take |", title);
    for (const auto& n : names) std::printf(" %s |", n.c_str());
    std::printf("\n|---|");
    for (std::size_t i = 0; i < names.size(); ++i) std::printf("---:|");
    std::printf("\n");
    for (const auto& r : rows) {
      std::printf("| %s |", r.take.c_str());
      for (double d : values(r)) std::printf(" %.0f |", d);
      std::printf("\n");
    }
  };
  per("Per joint", info.joints, [](const Evaluation::ActorError& r) { return r.joint_mm; });
  per("Per marker", info.markers, [](const Evaluation::ActorError& r) { return r.marker_mm; });
  std::printf("\nFor comparison: usolver-calibrate --markers-only (no network guiding the joints), guided on the template's bones "
              "instead of the proportions' (--template-bones), and guided by the shipped window model's joints instead of the streaming "
              "model's\n\n| take | markers only: joints mean mm | ik --calibrate --markers-only MPJPE mm | ik --calibrate --skeleton "
              "--markers-only MPJPE mm | template bones: joints mean mm | ik, template-bones actor MPJPE mm | window-guided: joints mean mm | "
              "ik, window-guided actor MPJPE mm |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& r : rows)
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", r.take.c_str(), r.markers_only_mean_joint_mm, r.ik_markers_only_mpjpe_mm,
                r.ik_markers_only_skeleton_mpjpe_mm, r.template_bones_mean_joint_mm, r.ik_template_bones_mpjpe_mm,
                r.window_guided_mean_joint_mm, r.ik_window_guided_mpjpe_mm);
  std::printf("\nHow well each actor explains the markers: median marker residual of ik's fit of the whole take, mm\n\n"
              "| take | usolver-calibrate's actor | markers-only actor | oracle actor |\n|---|---:|---:|---:|\n");
  for (const auto& r : rows)
    std::printf("| %s | %.1f | %.1f | %.1f |\n", r.take.c_str(), r.calibrated_marker_median_mm, r.markers_only_marker_median_mm,
                r.oracle_marker_median_mm);
  std::printf("\nFunctional joint centres (the take's own motion, sphere fits in the parent segment's frame): mean mm from the "
              "solve's joint over the take, (the axes the motion pinned)\n\n| take |");
  std::vector<std::string> found;
  for (const auto& name : info.joints)
    for (const auto& r : rows)
      if (std::any_of(r.functional.begin(), r.functional.end(), [&](const auto& f) { return f.joint == name; })) {
        found.push_back(name), std::printf(" %s |", name.c_str());
        break;
      }
  std::printf("\n|---|");
  for (std::size_t i = 0; i < found.size(); ++i) std::printf("---:|");
  for (const auto& r : rows) {
    std::printf("\n| %s |", r.take.c_str());
    for (const auto& name : found) {
      const auto f = std::find_if(r.functional.begin(), r.functional.end(), [&](const auto& c) { return c.joint == name; });
      if (f == r.functional.end()) std::printf(" - |");
      else std::printf(" %.0f (%d) |", f->mean_mm, f->pinned_axes);
    }
  }
  std::printf("\n");
  if (!o.json.empty()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : rows)
      out.push_back({{"take", r.take}, {"mean_joint_mm", r.mean_joint_mm}, {"mean_marker_mm", r.mean_marker_mm},
                     {"template_mean_joint_mm", r.template_mean_joint_mm}, {"joint_mm", r.joint_mm}, {"marker_mm", r.marker_mm},
                     {"ik_template_mpjpe_mm", r.ik_template_mpjpe_mm}, {"ik_calibrated_mpjpe_mm", r.ik_calibrated_mpjpe_mm},
                     {"ik_oracle_mpjpe_mm", r.ik_oracle_mpjpe_mm}, {"oracle_rms_mm", r.oracle_rms_mm},
                     {"skeleton_mean_marker_mm", r.skeleton_mean_marker_mm}, {"ik_skeleton_mpjpe_mm", r.ik_skeleton_mpjpe_mm},
                     {"calibrated_marker_median_mm", r.calibrated_marker_median_mm},
                     {"markers_only_marker_median_mm", r.markers_only_marker_median_mm}, {"oracle_marker_median_mm", r.oracle_marker_median_mm},
                     {"markers_only_mean_joint_mm", r.markers_only_mean_joint_mm}, {"ik_markers_only_mpjpe_mm", r.ik_markers_only_mpjpe_mm},
                     {"ik_markers_only_skeleton_mpjpe_mm", r.ik_markers_only_skeleton_mpjpe_mm},
                     {"window_guided_mean_joint_mm", r.window_guided_mean_joint_mm}, {"ik_window_guided_mpjpe_mm", r.ik_window_guided_mpjpe_mm},
                     {"template_bones_mean_joint_mm", r.template_bones_mean_joint_mm}, {"ik_template_bones_mpjpe_mm", r.ik_template_bones_mpjpe_mm}});
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (const auto& f : rows[i].functional)
        out[i]["functional_joints"].push_back({{"joint", f.joint}, {"pinned_axes", f.pinned_axes}, {"mean_mm", f.mean_mm}});
    std::ofstream file(o.json);
    if (!file) throw BadInputError(o.json + ": cannot write");
    file << nlohmann::json{{"joints", info.joints}, {"markers", info.markers}, {"actor_error", out}}.dump(1) << "\n";
  }
  return exit_ok;
}

// What a calibration leaves on synthetic takes (the errors an actor model is trained with).
int calibration_error(const Options& o, const Evaluation& eval, const ModelInfo& info) {
  const auto e = eval.calibration_error(info, motion::CorruptionConfig{}, o.max_takes, o.calibration_error);
  const std::string stretch = o.calibration_error > 0 ? "first " + std::to_string(o.calibration_error) + " s" : "whole take";
  std::printf("Calibration (usolver-calibrate's, %s) against the drawn actor, %d synthetic test takes at the paper's noise:\n\n", stretch.c_str(), e.takes);
  std::printf("| stretch | marker offset RMS per axis mm | marker offset mean error mm | bone offset RMS per axis mm |\n|---|---:|---:|---:|\n");
  std::printf("| %s | %.2f | %.2f | %.2f |\n", stretch.c_str(), e.marker_rms_mm, e.marker_mean_distance_mm, e.bone_rms_mm);
  std::printf("| the template (no calibration) | %.2f | %.2f | %.2f |\n", e.template_marker_rms_mm, e.template_marker_mean_distance_mm,
              e.template_bone_rms_mm);
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw BadInputError(o.json + ": cannot write");
    out << nlohmann::json{{"stretch_s", o.calibration_error}, {"takes", e.takes}, {"seed", o.seed}, {"marker_rms_mm", e.marker_rms_mm},
                          {"marker_mean_distance_mm", e.marker_mean_distance_mm}, {"bone_rms_mm", e.bone_rms_mm},
                          {"template_marker_rms_mm", e.template_marker_rms_mm}, {"template_marker_mean_distance_mm", e.template_marker_mean_distance_mm},
                          {"template_bone_rms_mm", e.template_bone_rms_mm}}.dump(1) << "\n";
  }
  return exit_ok;
}

int evaluate(const Options& o) {
  configure_torch(o.threads);
  const std::string model = o.model.empty() ? default_take_solver_model(o.solver) : o.model;
  const std::unique_ptr<TakeSolver> solver = make_take_solver(o.solver, model, o.batch, o.threads);
  if (o.free_joints && !solver->publish_free_joints()) throw BadInputError("--free-joints: the " + o.solver + " solver's pose is a fit: it has no free joints");
  if (o.refine && !solver->refine_with_markers(o.refine_options))
    throw BadInputError("--refine: the " + o.solver + " solver has no marker refinement (networks on the shipped layout do)");
  Evaluation eval(o.data, o.max_takes, o.seed, !o.no_hold_out);
  eval.turn_limbs(o.limb_rotation);
  eval.calibrate_markers_only(o.markers_only);
  eval.use_proportions(!o.template_bones);
  if (o.calibration_error >= 0) return calibration_error(o, eval, solver->info());
  if (o.actor_error) return actor_error(o, eval, *solver);
  std::vector<EvalResult> results = eval.synthetic(*solver, "clean", clean_noise());
  for (auto r : {eval.synthetic(*solver, "paper (0.1, 0.1, 0.3 m)", motion::CorruptionConfig{}), eval.real(*solver),
                 eval.calibrated(*solver, "paper (0.1, 0.1, 0.3 m)", motion::CorruptionConfig{})})
    results.insert(results.end(), r.begin(), r.end());

  std::printf("Solver: %s, model %s (%lld parameters, T = %d)\n\n", o.solver.c_str(), model.c_str(),
              static_cast<long long>(solver->parameter_count()), solver->info().config.frames);
  std::printf("| data | noise | protocol | frames | MPJPE mm | MPJRE deg | MPMPE mm | accel error mm/frame^2 | bone SD mm (mean, max) |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|\n");
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : results) {
    std::printf("| %s | %s | %s | %.0f | %.1f | %.1f | %.1f | %.2f | %.2f, %.2f |\n", r.data.c_str(), r.noise.c_str(), r.protocol.c_str(),
                r.frames, r.mpjpe_mm, r.mpjre_deg, r.mpmpe_mm, r.accel_error_mm, r.bone_sd_mm, r.bone_sd_max_mm);
    rows.push_back(r);
  }
  for (const auto& r : results)
    if (r.calibrations_refused > 0)
      std::printf("\n%s, %s: %d calibration(s) refused as implausible, solved as without an actor\n", r.data.c_str(), r.protocol.c_str(),
                  r.calibrations_refused);
  if (o.per_joint) {
    const auto& joints = solver->info().joints;
    std::printf("\nMPJPE per joint, mm (rows as above)\n\n| data | protocol |");
    for (const auto& j : joints) std::printf(" %s |", j.c_str());
    std::printf("\n|---|---|");
    for (std::size_t j = 0; j < joints.size(); ++j) std::printf("---:|");
    std::printf("\n");
    for (const auto& r : results) {
      std::printf("| %s, %s | %s |", r.data.substr(0, r.data.find(" (")).c_str(), r.noise.c_str(), r.protocol.c_str());
      for (double v : r.joint_mpjpe_mm) std::printf(" %.1f |", v);
      std::printf("\n");
    }
  }
  if (!eval.real_missing().empty()) {
    std::string m;
    for (const auto& s : eval.real_missing()) m += " " + s;
    std::printf("\nmarkers absent from the real capture (never observed):%s\n", m.c_str());
  }
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw BadInputError(o.json + ": cannot write");
    out << nlohmann::json{{"solver", o.solver}, {"model", model}, {"seed", o.seed}, {"results", rows}}.dump(1) << "\n";
  }
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Scores a solver: synthetic held-out test (clean, paper noise) and the real paired takes; offline, live and calibrated.", "usolver-eval"};
  Options o;
  app.add_option("--solver", o.solver, "which solver:" + take_solver_help())->check(CLI::IsMember(take_solver_list()))->capture_default_str();
  app.add_option("--model", o.model, "model file (default: the solver's shipped one; ik: the skeleton it declares)")->check(CLI::ExistingFile);
  app.add_option("--data", o.data, kSharedDataHelp)->check(CLI::ExistingDirectory);
  app.add_option("--json", o.json, "also write the results here");
  app.add_option("--seed", o.seed, "seed of the synthetic subjects and noise");
  app.add_option("--max-takes", o.max_takes, "score only the first N test takes (0 = all)");
  app.add_flag("--per-joint", o.per_joint, "also print MPJPE per joint");
  app.add_option("--limb-rotation", o.limb_rotation, "poses no training take holds: turn each synthetic take's shoulders by a random "
                 "rotation of up to DEG degrees and its hips by half of it")->check(CLI::Range(0.0, 180.0));
  add_free_joints_flag(app, o.free_joints);
  add_refine_flag(app, o.refine);
  app.add_option("--refine-hold", o.refine_options.hold, "--refine: how hard each joint is held to the network's rotation, "
                 "mm^2 per rad^2 (fit::RefineOptions::hold; 0: the markers alone decide, as ik)")
      ->check(CLI::Range(0.0, 1e9))->capture_default_str();
  app.add_option("--calibration-error", o.calibration_error,
                 "instead of scoring: how far usolver-calibrate's actor lies from the drawn one on synthetic takes, calibrated "
                 "on their first S s (0: the whole take)")->check(CLI::NonNegativeNumber);
  app.add_flag("--actor-error", o.actor_error, "instead of scoring: the calibration's scoreboard on the real paired takes, "
               "usolver-calibrate's actor against the oracle (per joint, per marker) and ik's MPJPE with each (use --solver ik)");
  app.add_flag("--no-hold-out", o.no_hold_out, "real takes with the shipped layout model, fitted with their own calibrations too "
               "(default: each with the model fitted without it, a cross-actor figure)");
  app.add_flag("--template-bones", o.template_bones, "the guided calibration starts from the template's bones, not those the "
               "skeletons' proportions predict from the take's limbs (docs/calibration.md \"Proportions\"), for comparison");
  app.add_flag("--markers-only", o.markers_only, "the calibrated protocol and --calibration-error calibrate from the markers alone "
               "(usolver-calibrate --markers-only) instead of guided by the streaming model, for comparison");
  app.add_option("--batch", o.batch, "windows per forward pass")->check(CLI::Range(1, 1024));
  app.add_option("--threads", o.threads, "LibTorch threads (a streaming model: stretches of each take solved in parallel)")->check(CLI::Range(1, 256));
  return tool_main(app, argc, argv, [&] { return evaluate(o); });
}
