// usolver-eval: MPJPE / MPJRE / MPMPE / acceleration error of a model on the held-out synthetic
// test split (clean and at the paper's noise) and on the real paired take cmu-01_01, offline and live.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/metrics.hpp"
#include "usolver/motion/paired_take.hpp"
#include "usolver/motion/window_generator.hpp"
#include "usolver/network/take_solvers.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/transport/tool_main.hpp"

namespace {

using namespace usolver;
using namespace usolver::motion;
using namespace usolver::network;

struct Score {
  double frames = 0, mpjpe = 0, mpjre = 0, mpmpe = 0, accel = 0;
  void add(const std::vector<float>& pred, const std::vector<float>& truth, int F, int J, const BoundLayout& layout,
           const float* offsets) {
    frames += F;
    mpjpe += mpjpe_mm(pred.data(), truth.data(), F, J) * F;
    mpjre += mpjre_deg(pred.data(), truth.data(), F, J) * F;
    mpmpe += mpmpe_mm(pred.data(), truth.data(), F, J, layout, offsets) * F;
    accel += acceleration_error_mm(pred.data(), truth.data(), F, J) * F;
  }
  nlohmann::json json() const {
    const double n = std::max(frames, 1.0);
    return {{"frames", frames}, {"mpjpe_mm", mpjpe / n}, {"mpjre_deg", mpjre / n}, {"mpmpe_mm", mpmpe / n}, {"accel_error_mm", accel / n}};
  }
};

MarkerTrajectories trajectories(const WindowSample& s, const std::vector<std::string>& labels) {
  return {labels, s.frames, s.x, s.observed};
}

struct Options {
  std::string solver = "usolver", model = USOLVER_DEFAULT_MODEL, data = USOLVER_SOURCE_DIR "/../shared/data", json;
  std::uint64_t seed = 7;
  int max_takes = 0, batch = 16, threads = 2;
};

int evaluate(const Options& o) {
  configure_torch(o.threads);
  const std::unique_ptr<TakeSolver> solver = make_take_solver(o.solver, o.model, o.batch, o.threads);
  const ModelInfo& info = solver->info();
  const MarkerLayout layout = load_marker_layout(default_marker_layout_path());
  if (layout.names() != info.markers)
    throw BadInputError(o.model + ": its marker slots are not the shipped layout's (" + layout.name + ")");
  const BoundLayout bound = bind_layout(layout, info.joints);
  const SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
  if (profile.joints != info.joints) throw BadInputError(o.model + ": its joints are not the skeleton profile's");
  const int J = info.config.joints;
  const bool causal = solver->causal();  // one stream is both protocols' solve
  nlohmann::json results = nlohmann::json::array();
  auto report = [&](const std::string& data, const std::string& noise, Protocol p, const Score& s) {
    auto j = s.json();
    j["data"] = data, j["noise"] = noise, j["protocol"] = p == Protocol::offline ? "offline" : "live";
    results.push_back(j);
  };

  // (a) The held-out synthetic test split: each take as one stream, a random subject per take.
  const MotionLibrary test = MotionLibrary::load(o.data, profile, load_data_split(default_data_split_path()), {Split::test}, 2);
  CorruptionConfig clean;
  clean.sigma_occlusion = clean.sigma_shift = 0;
  for (const auto& [noise, corruption] : {std::pair{std::string("clean"), clean}, {"paper (0.1, 0.1, 0.3 m)", CorruptionConfig{}}}) {
    Score scores[2];
    int done = 0;
    for (std::size_t k = 0; k < test.takes.size() && (o.max_takes == 0 || done < o.max_takes); ++k, ++done) {
      const WindowSample s = synthesize_take(test.takes[k], test.profile, layout, o.seed + k, true, corruption);
      const auto slotted = trajectories(s, layout.names());
      std::vector<float> y;
      for (Protocol p : {Protocol::offline, Protocol::live}) {
        if (y.empty() || !causal) y = solver->solve(slotted, p, test.takes[k].rate_hz);
        scores[p == Protocol::live].add(y, s.y, s.frames, J, bound, s.marker_offsets_mm.data());
      }
    }
    report("synthetic test (" + std::to_string(done) + " takes, subjects 13 14 hdm05-mm)", noise, Protocol::offline, scores[0]);
    report("synthetic test (" + std::to_string(done) + " takes, subjects 13 14 hdm05-mm)", noise, Protocol::live, scores[1]);
  }

  // (b) The real paired take: real Vicon markers in, the Vicon solve as truth.
  const std::string real = o.data + "/real/cmu-01_01";
  const C3dTake c3d = read_c3d(real + "/01_01.c3d");
  const Take solve = read_amc(read_asf(real + "/01.asf"), real + "/01_01.amc");
  const PairedTake paired = pair_capture_with_solve({c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid},
                                                    c3d.first_frame, solve, profile, 40);  // AMC frame 1 = C3D frame 40
  std::vector<std::string> missing;
  const MarkerTrajectories slotted = to_model_slots(paired.markers, info.markers, &missing);
  const std::vector<float> offsets = flat_offsets_mm(bound);
  std::vector<float> y;
  for (Protocol pr : {Protocol::offline, Protocol::live}) {
    Score s;
    if (y.empty() || !causal) y = solver->solve(slotted, pr, c3d.rate_hz);
    s.add(y, paired.truth, paired.frames(), J, bound, offsets.data());
    report("real cmu-01_01 (Vicon markers vs Vicon solve)", "real", pr, s);
  }

  std::printf("Solver: %s, model %s (%lld parameters, T = %d)\n\n", o.solver.c_str(), o.model.c_str(),
              static_cast<long long>(solver->parameter_count()), info.config.frames);
  std::printf("| data | noise | protocol | frames | MPJPE mm | MPJRE deg | MPMPE mm | accel error mm/frame^2 |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|\n");
  for (const auto& r : results)
    std::printf("| %s | %s | %s | %.0f | %.1f | %.1f | %.1f | %.2f |\n", r["data"].get<std::string>().c_str(),
                r["noise"].get<std::string>().c_str(), r["protocol"].get<std::string>().c_str(), r["frames"].get<double>(),
                r["mpjpe_mm"].get<double>(), r["mpjre_deg"].get<double>(), r["mpmpe_mm"].get<double>(), r["accel_error_mm"].get<double>());
  if (!missing.empty()) {
    std::string m;
    for (const auto& s : missing) m += " " + s;
    std::printf("\nmarkers absent from the real capture (never observed):%s\n", m.c_str());
  }
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw BadInputError(o.json + ": cannot write");
    out << nlohmann::json{{"solver", o.solver}, {"model", o.model}, {"seed", o.seed}, {"results", results}}.dump(1) << "\n";
  }
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Scores a model: synthetic held-out test (clean, paper noise) and the real paired take, offline and live.", "usolver-eval"};
  Options o;
  std::string solvers;
  for (const auto& [name, what] : take_solver_names()) solvers += "\n  " + name + ": " + what;
  app.add_option("--solver", o.solver, "which solver:" + solvers)->capture_default_str();
  app.add_option("--model", o.model, "model file (ik: the skeleton it declares)")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--data", o.data, "the shared data folder")->check(CLI::ExistingDirectory);
  app.add_option("--json", o.json, "also write the results here");
  app.add_option("--seed", o.seed, "seed of the synthetic subjects and noise");
  app.add_option("--max-takes", o.max_takes, "score only the first N test takes (0 = all)");
  app.add_option("--batch", o.batch, "windows per forward pass")->check(CLI::Range(1, 1024));
  app.add_option("--threads", o.threads, "LibTorch threads (a streaming model: stretches of each take solved in parallel)")->check(CLI::Range(1, 256));
  return tool_main(app, argc, argv, [&] { return evaluate(o); });
}
