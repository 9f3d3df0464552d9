#include "usolver/evaluation/evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>

#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/metrics.hpp"
#include "usolver/motion/window_generator.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::network {

using namespace usolver::motion;

namespace {

struct Score {
  double frames = 0, mpjpe = 0, mpjre = 0, mpmpe = 0, accel = 0, seconds = 0;
  void add(const std::vector<float>& pred, const std::vector<float>& truth, int F, int J, const BoundLayout& layout,
           const float* offsets) {
    frames += F;
    mpjpe += mpjpe_mm(pred.data(), truth.data(), F, J) * F;
    mpjre += mpjre_deg(pred.data(), truth.data(), F, J) * F;
    mpmpe += mpmpe_mm(pred.data(), truth.data(), F, J, layout, offsets) * F;
    accel += acceleration_error_mm(pred.data(), truth.data(), F, J) * F;
  }
  EvalResult result(std::string data, std::string noise, Protocol p) const {
    const double n = std::max(frames, 1.0);
    return {std::move(data), std::move(noise), p == Protocol::offline ? "offline" : "live", frames, mpjpe / n, mpjre / n,
            mpmpe / n, accel / n, seconds};
  }
};

// Solves both protocols (once for a causal solver: it is the same solve) and scores each.
template <typename ScoreFn>
void both_protocols(TakeSolver& solver, const MarkerTrajectories& slotted, double rate_hz, Score (&scores)[2], ScoreFn score,
                    bool live = true) {
  std::vector<float> y;
  double seconds = 0;
  for (Protocol p : {Protocol::offline, Protocol::live}) {
    if (p == Protocol::live && !live) break;
    if (y.empty() || !solver.causal()) {
      const auto t0 = std::chrono::steady_clock::now();
      y = solver.solve(slotted, p, rate_hz);
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    Score& s = scores[p == Protocol::live];
    score(s, y);
    s.seconds += seconds;
  }
}

}  // namespace

void to_json(nlohmann::json& j, const EvalResult& r) {
  j = {{"data", r.data},           {"noise", r.noise},         {"protocol", r.protocol},
       {"frames", r.frames},       {"mpjpe_mm", r.mpjpe_mm},   {"mpjre_deg", r.mpjre_deg},
       {"mpmpe_mm", r.mpmpe_mm},   {"accel_error_mm", r.accel_error_mm}, {"solve_seconds", r.solve_seconds}};
}

CorruptionConfig clean_noise() {
  CorruptionConfig c;
  c.sigma_occlusion = c.sigma_shift = 0;
  return c;
}

Evaluation::Evaluation(const std::string& data_dir, int max_takes, std::uint64_t seed)
    : seed_(seed), layout_(load_marker_layout(default_marker_layout_path())) {
  const SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
  bound_ = bind_layout(layout_, profile.joints);
  test_ = MotionLibrary::load(data_dir, profile, load_data_split(default_data_split_path()), {Split::test}, 2);
  if (max_takes > 0 && static_cast<int>(test_.takes.size()) > max_takes) test_.takes.resize(static_cast<std::size_t>(max_takes));
  const std::string dir = data_dir + "/real/cmu-01_01";
  const C3dTake c3d = read_c3d(dir + "/01_01.c3d");
  const Take solve = read_amc(read_asf(dir + "/01.asf"), dir + "/01_01.amc");
  real_ = pair_capture_with_solve({c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid}, c3d.first_frame,
                                  solve, profile, 40);  // AMC frame 1 = C3D frame 40
  real_slotted_ = to_model_slots(real_.markers, layout_.names(), &missing_);
  real_rate_hz_ = c3d.rate_hz;
}

void Evaluation::check(const TakeSolver& solver) const {
  if (solver.info().markers != layout_.names())
    throw BadInputError("evaluation: the solver's marker slots are not the shipped layout's (" + layout_.name + ")");
  if (solver.info().joints != test_.profile.joints) throw BadInputError("evaluation: the solver's joints are not the skeleton profile's");
}

namespace {
std::size_t take_count(std::size_t loaded, int takes) { return takes > 0 ? std::min(loaded, static_cast<std::size_t>(takes)) : loaded; }
}  // namespace

std::string Evaluation::synthetic_label(int takes) const {
  return "synthetic test (" + std::to_string(take_count(test_.takes.size(), takes)) + " takes, subjects 13 14 hdm05-mm)";
}

std::vector<EvalResult> Evaluation::synthetic(TakeSolver& solver, const std::string& noise_name, const CorruptionConfig& noise,
                                              bool live, int takes) const {
  check(solver);
  const int J = test_.profile.size();
  Score scores[2];
  for (std::size_t k = 0; k < take_count(test_.takes.size(), takes); ++k) {
    const WindowSample s = synthesize_take(test_.takes[k], test_.profile, layout_, seed_ + k, true, noise);
    const MarkerTrajectories slotted{layout_.names(), s.frames, s.x, s.observed};
    both_protocols(solver, slotted, test_.takes[k].rate_hz, scores, [&](Score& sc, const std::vector<float>& y) {
      sc.add(y, s.y, s.frames, J, bound_, s.marker_offsets_mm.data());
    }, live);
  }
  std::vector<EvalResult> out{scores[0].result(synthetic_label(takes), noise_name, Protocol::offline)};
  if (live) out.push_back(scores[1].result(synthetic_label(takes), noise_name, Protocol::live));
  return out;
}

std::vector<EvalResult> Evaluation::real(TakeSolver& solver, bool live) const {
  check(solver);
  const std::vector<float> offsets = flat_offsets_mm(bound_);
  Score scores[2];
  both_protocols(solver, real_slotted_, real_rate_hz_, scores, [&](Score& sc, const std::vector<float>& y) {
    sc.add(y, real_.truth, real_.frames(), test_.profile.size(), bound_, offsets.data());
  }, live);
  const std::string label = "real cmu-01_01 (Vicon markers vs Vicon solve)";
  std::vector<EvalResult> out{scores[0].result(label, "real", Protocol::offline)};
  if (live) out.push_back(scores[1].result(label, "real", Protocol::live));
  return out;
}

}  // namespace usolver::network
