#include "usolver/evaluation/evaluation.hpp"

#include "usolver/fit/calibration_schedule.hpp"
#include "usolver/fit/functional_joints.hpp"
#include "usolver/fit/guide_joints.hpp"
#include "usolver/fit/kinematic_fit.hpp"
#include "usolver/fit/oracle_actor.hpp"
#include "usolver/fit/rigid_pose.hpp"
#include "usolver/network/shipped_models.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>

#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/motion/metrics.hpp"
#include "usolver/motion/window_generator.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/core/data_dir.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::network {

using namespace usolver::motion;

namespace {

struct Score {
  double frames = 0, mpjpe = 0, mpjre = 0, mpmpe = 0, accel = 0, seconds = 0, bone_sd = 0, bone_sd_max = 0;
  int refused = 0;  // calibrations the plausibility gate refused
  std::vector<double> joint;  // per joint: sum over frames of its position error, mm
  // pred and truth: F frames of the skeleton `parents` describes.
  void add(const std::vector<float>& pred, const std::vector<float>& truth, int F, const std::vector<int>& parents,
           const BoundLayout& layout, const float* offsets) {
    const int J = static_cast<int>(parents.size());
    double mean_sd = 0;
    bone_sd_max = std::max(bone_sd_max, fit::bone_length_sd_mm(pred.data(), F, parents, &mean_sd));
    bone_sd += mean_sd * F;
    joint.resize(static_cast<std::size_t>(J), 0.0);
    for (int t = 0; t < F; ++t)
      for (int j = 0; j < J; ++j) {
        const std::size_t i = (static_cast<std::size_t>(t) * J + j) * kJointValues;
        joint[j] += (joint_position_mm(&pred[i]) - joint_position_mm(&truth[i])).norm();
      }
    frames += F;
    mpjpe += mpjpe_mm(pred.data(), truth.data(), F, J) * F;
    mpjre += mpjre_deg(pred.data(), truth.data(), F, J) * F;
    mpmpe += mpmpe_mm(pred.data(), truth.data(), F, J, layout, offsets) * F;
    accel += acceleration_error_mm(pred.data(), truth.data(), F, J) * F;
  }
  EvalResult result(std::string data, std::string noise, Protocol p) const {
    return result(std::move(data), std::move(noise), p == Protocol::offline ? "offline" : "live");
  }
  EvalResult result(std::string data, std::string noise, std::string protocol) const {
    const double n = std::max(frames, 1.0);
    std::vector<double> per_joint;
    for (double s : joint) per_joint.push_back(s / n);
    return {std::move(data), std::move(noise), std::move(protocol), frames, mpjpe / n, mpjre / n, mpmpe / n, accel / n, bone_sd / n,
            bone_sd_max, refused, seconds, std::move(per_joint)};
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
       {"mpmpe_mm", r.mpmpe_mm},   {"accel_error_mm", r.accel_error_mm}, {"bone_sd_mm", r.bone_sd_mm},
       {"bone_sd_max_mm", r.bone_sd_max_mm}, {"calibrations_refused", r.calibrations_refused}, {"solve_seconds", r.solve_seconds},
       {"joint_mpjpe_mm", r.joint_mpjpe_mm}};
}

CorruptionConfig clean_noise() {
  CorruptionConfig c;
  c.sigma_occlusion = c.sigma_shift = 0;
  return c;
}

Evaluation::Evaluation(const std::string& data_dir, int max_takes, std::uint64_t seed, bool hold_out)
    : seed_(seed),
      guide_(StreamingModel::load(shipped_model(kStreamingModel))),
      skeletons_(fit::load_skeleton_samples(fit::default_skeleton_samples_path())),
      layout_(load_marker_layout(default_marker_layout_path())) {
  const SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
  bound_ = bind_layout(layout_, profile.joints);
  test_ = MotionLibrary::load(data_dir, profile, load_data_split(default_data_split_path()), {Split::test}, 2);
  if (max_takes > 0 && static_cast<int>(test_.takes.size()) > max_takes) test_.takes.resize(static_cast<std::size_t>(max_takes));
  // (take, files under data_dir, C3D frame of AMC frame 1), as ../shared/data/README.md gives
  // them, and whether the shipped layout model was fitted with the take's calibration (then a
  // cross-actor figure takes profiles/layouts/cmu41-without-<take>.json; cmu-02_01's never was).
  struct Source {
    const char *name, *subject, *c3d, *asf, *amc;
    int solve_start;
    bool in_layout_model;
  };
  for (const Source& s : {Source{"cmu-01_01", "01", "real/cmu-01_01/01_01.c3d", "real/cmu-01_01/01.asf", "real/cmu-01_01/01_01.amc", 40, true},
                          Source{"cmu-05_13", "05", "real/cmu-05_13/05_13.c3d", "real/cmu-05_13/05.asf", "real/cmu-05_13/05_13.amc", 20, true},
                          Source{"cmu-02_01", "02", "real/cmu-02_01/02_01.c3d", "motion/cmu/02/02.asf", "motion/cmu/02/02_01.amc", 50, false}}) {
    const std::string dir = data_dir + "/";
    const C3dTake c3d = read_c3d(dir + s.c3d);
    const Take solve = read_amc(read_asf(dir + s.asf), dir + s.amc);
    RealTake r;
    r.name = s.name;
    r.subject = s.subject;
    r.paired = pair_capture_with_solve({c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid}, c3d.first_frame,
                                       solve, profile, s.solve_start);
    std::vector<std::string> missing;
    r.slotted = to_model_slots(r.paired.markers, layout_.names(), &missing);
    for (const auto& m : missing) missing_.push_back(r.name + ":" + m);
    r.rate_hz = c3d.rate_hz;
    r.held_out = hold_out && s.in_layout_model ? load_marker_layout(data_path("profiles/layouts/cmu41-without-" + r.name + ".json")) : layout_;
    SkeletonProfile bound = profile;
    bound.bind(solve.skeleton);
    r.oracle = fit::oracle_actor(solve, bound, {c3d.labels, static_cast<int>(c3d.frame_count), c3d.positions_mm, c3d.valid},
                                 solve_to_capture_shift(solve, c3d.first_frame, s.solve_start), layout_);
    r.oracle.name = "oracle " + r.name;
    real_.push_back(std::move(r));
  }
}

void Evaluation::check(const TakeSolver& solver) const {
  if (solver.info().markers != layout_.names())
    throw BadInputError("evaluation: the solver's marker slots are not the shipped layout's (" + layout_.name + ")");
  if (solver.info().joints != test_.profile.joints) throw BadInputError("evaluation: the solver's joints are not the skeleton profile's");
}

fit::TakeGuides Evaluation::guides(const ModelInfo& info, const MarkerLayout& prior, const MarkerTrajectories& slotted,
                                   const std::string& subject, int count) const {
  if (markers_only_) return {};
  if (!proportions_) return fit::streamed_take_guides(guide_, info, prior, slotted, 0, count);
  const fit::ProportionModel proportions = fit::learn_proportions(skeletons_, subject);
  return fit::streamed_take_guides(guide_, info, prior, slotted, 0, count, nullptr, &proportions);
}

namespace {
std::size_t take_count(std::size_t loaded, int takes) { return takes > 0 ? std::min(loaded, static_cast<std::size_t>(takes)) : loaded; }
}  // namespace

std::string Evaluation::synthetic_label(int takes) const {
  char turned[64] = "";
  if (limb_rotation_deg_ > 0) std::snprintf(turned, sizeof turned, ", limbs turned up to %.0f deg", limb_rotation_deg_);
  return "synthetic test (" + std::to_string(take_count(test_.takes.size(), takes)) + " takes, subjects 13 14 hdm05-mm" + turned + ")";
}

std::vector<EvalResult> Evaluation::synthetic(TakeSolver& solver, const std::string& noise_name, const CorruptionConfig& noise,
                                              bool live, int takes) const {
  check(solver);
  Score scores[2];
  for (std::size_t k = 0; k < take_count(test_.takes.size(), takes); ++k) {
    const WindowSample s = synthesize_take(test_.takes[k], test_.profile, layout_, seed_ + k, true, noise, limb_rotation_deg_);
    const MarkerTrajectories slotted{layout_.names(), s.frames, s.x, s.observed};
    both_protocols(solver, slotted, test_.takes[k].rate_hz, scores, [&](Score& sc, const std::vector<float>& y) {
      sc.add(y, s.y, s.frames, test_.profile.parents, bound_, s.marker_offsets_mm.data());
    }, live);
  }
  std::vector<EvalResult> out{scores[0].result(synthetic_label(takes), noise_name, Protocol::offline)};
  if (live) out.push_back(scores[1].result(synthetic_label(takes), noise_name, Protocol::live));
  return out;
}

std::vector<EvalResult> Evaluation::real(TakeSolver& solver, bool live) const {
  check(solver);
  const std::vector<float> offsets = flat_offsets_mm(bound_);
  std::vector<EvalResult> out;
  for (const RealTake& r : real_) {
    solver.use_layout(r.held_out);
    Score scores[2];
    both_protocols(solver, r.slotted, r.rate_hz, scores, [&](Score& sc, const std::vector<float>& y) {
      sc.add(y, r.paired.truth, r.paired.frames(), test_.profile.parents, bound_, offsets.data());
    }, live);
    out.push_back(scores[0].result(r.label(), "real", Protocol::offline));
    if (live) out.push_back(scores[1].result(r.label(), "real", Protocol::live));
  }
  solver.use_layout(layout_);
  return out;
}

Evaluation::CalibrationError Evaluation::calibration_error(const ModelInfo& info, const CorruptionConfig& noise, int takes,
                                                          double seconds) const {
  // Sums of squared marker and bone errors, of marker distances, and their counts.
  struct Sums {
    double marker_sq = 0, bone_sq = 0, distance = 0;
    std::size_t markers = 0, bones = 0;
    void add(const fit::KinematicBody& body, const WindowSample& s) {
      for (int m = 0; m < s.markers; ++m) {
        const Vec3 err = body.marker_mm[m] - Vec3(s.marker_offsets_mm[m * 3], s.marker_offsets_mm[m * 3 + 1], s.marker_offsets_mm[m * 3 + 2]);
        marker_sq += err.squaredNorm(), distance += err.norm(), ++markers;
      }
      for (int j = 1; j < s.joints; ++j)
        bone_sq += (body.bone_mm[j] - Vec3(s.bone_offsets_mm[j * 3], s.bone_offsets_mm[j * 3 + 1], s.bone_offsets_mm[j * 3 + 2])).squaredNorm(), ++bones;
    }
    double marker_rms() const { return std::sqrt(marker_sq / std::max<std::size_t>(1, 3 * markers)); }
    double bone_rms() const { return std::sqrt(bone_sq / std::max<std::size_t>(1, 3 * bones)); }
    double mean_distance() const { return distance / std::max<std::size_t>(1, markers); }
  } calibrated, templ;
  const fit::KinematicBody template_body = fit::template_body(info.joints, info.parents, info.rest_offsets_mm, layout_);
  CalibrationError e;
  for (std::size_t k = 0; k < take_count(test_.takes.size(), takes); ++k) {
    const WindowSample s = synthesize_take(test_.takes[k], test_.profile, layout_, seed_ + k, true, noise, limb_rotation_deg_);
    const MarkerTrajectories slotted{layout_.names(), s.frames, s.x, s.observed};
    const int count = seconds > 0 ? std::min(s.frames, static_cast<int>(seconds * test_.takes[k].rate_hz)) : -1;
    const fit::TakeGuides g = guides(info, layout_, slotted, test_.takes[k].subject);
    calibrated.add(fit::calibrate_take(info, layout_, slotted, 0, count, 60, nullptr, nullptr, &g).body, s);
    templ.add(template_body, s);
    ++e.takes;
  }
  e.marker_rms_mm = calibrated.marker_rms(), e.bone_rms_mm = calibrated.bone_rms(), e.marker_mean_distance_mm = calibrated.mean_distance();
  e.template_marker_rms_mm = templ.marker_rms(), e.template_bone_rms_mm = templ.bone_rms();
  e.template_marker_mean_distance_mm = templ.mean_distance();
  return e;
}

std::vector<EvalResult> Evaluation::calibrated(TakeSolver& solver, const std::string& noise_name, const CorruptionConfig& noise,
                                               int takes) const {
  check(solver);
  // Calibrates on the take's own markers, then solves it with that actor; a streaming model also
  // as usolver-live would: the template, then the actor calibrated on the stream so far after 3 s
  // and every 10 s (OnlineCalibrationOptions' defaults).
  bool scheduled = false;
  // A calibration the plausibility gate refuses (actor_plausibility.hpp) leaves the take to the
  // template, as usolver-live keeps a subject's current actor; it is counted.
  // Guided as usolver-calibrate is (the streaming model's joints over the stretch calibrated on).
  auto calibrate = [&](const MarkerLayout& prior, const MarkerTrajectories& slotted, const fit::TakeGuides& g, int count,
                       Score& score) -> std::optional<fit::Actor> {
    try {
      return fit::calibrate_take(solver.info(), prior, slotted, 0, count, 60, nullptr, nullptr, &g);
    } catch (const BadInputError&) {
      ++score.refused;
      return std::nullopt;
    }
  };
  auto solve = [&](const MarkerLayout& prior, const MarkerTrajectories& slotted, const std::string& subject, double rate_hz, Score& score,
                   Score& live, const std::function<void(Score&, const std::vector<float>&)>& add) {
    const fit::TakeGuides g = guides(solver.info(), prior, slotted, subject);
    const std::optional<fit::Actor> actor = calibrate(prior, slotted, g, -1, score);
    solver.use_layout(prior);  // the template, unless the actor below replaces it
    if (actor && !solver.use_actor(*actor)) return false;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<float> y = solver.solve(slotted, Protocol::offline, rate_hz);
    score.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    add(score, y);
    if (!solver.solves_actor_schedule()) return true;
    std::vector<std::pair<int, fit::Actor>> schedule;  // usolver-live's: the first actor after first_s, then every every_s
    const fit::CalibrationSchedule live_schedule;
    for (double at_s = live_schedule.first_s; at_s * rate_hz < slotted.frame_count; at_s += live_schedule.every_s) {
      const int frame = static_cast<int>(at_s * rate_hz);
      if (auto a = calibrate(prior, slotted, guides(solver.info(), prior, slotted, subject, frame), frame, live))
        schedule.emplace_back(frame, std::move(*a));
    }
    solver.use_layout(prior);  // the template again, as a stream starts
    const std::vector<float> streamed = solver.solve_with_actor_schedule(slotted, schedule);
    if (!streamed.empty()) add(live, streamed), scheduled = true;
    return true;
  };
  std::vector<EvalResult> out;
  Score synthetic, synthetic_live;
  for (std::size_t k = 0; k < take_count(test_.takes.size(), takes); ++k) {
    const WindowSample s = synthesize_take(test_.takes[k], test_.profile, layout_, seed_ + k, true, noise, limb_rotation_deg_);
    const MarkerTrajectories slotted{layout_.names(), s.frames, s.x, s.observed};
    if (!solve(layout_, slotted, test_.takes[k].subject, test_.takes[k].rate_hz, synthetic, synthetic_live, [&](Score& sc, const std::vector<float>& y) {
          sc.add(y, s.y, s.frames, test_.profile.parents, bound_, s.marker_offsets_mm.data());
        }))
      return {};
  }
  const char* live_protocol = "calibrated live (template, then online estimates)";
  out.push_back(synthetic.result(synthetic_label(takes), noise_name, "calibrated"));
  if (scheduled) out.push_back(synthetic_live.result(synthetic_label(takes), noise_name, live_protocol));
  const std::vector<float> offsets = flat_offsets_mm(bound_);
  for (const RealTake& r : real_) {
    Score score, live;
    solve(r.held_out, r.slotted, r.subject, r.rate_hz, score, live, [&](Score& sc, const std::vector<float>& y) {
      sc.add(y, r.paired.truth, r.paired.frames(), test_.profile.parents, bound_, offsets.data());
    });
    out.push_back(score.result(r.label(), "real", "calibrated"));
    if (scheduled) out.push_back(live.result(r.label(), "real", live_protocol));
  }
  solver.use_layout(layout_);  // forget the last actor
  return out;
}

namespace {

// The median distance, over every observed marker of every frame, between the capture and the
// body's markers as a kinematic fit of the whole take places them, mm.
double median_marker_residual_mm(const fit::KinematicBody& body, const MarkerTrajectories& take) {
  fit::KinematicFitter fitter(body);
  const int M = body.markers();
  std::vector<float> y(static_cast<std::size_t>(body.joints()) * kJointValues);
  std::vector<double> d;
  for (int t = 0; t < take.frame_count; ++t) {
    const float* x = take.positions_mm.data() + static_cast<std::size_t>(t) * M * 3;
    const std::uint8_t* seen = take.valid.data() + static_cast<std::size_t>(t) * M;
    if (!fitter.fit(x, seen, y.data())) continue;
    for (int m = 0; m < M; ++m)
      if (seen[m]) d.push_back((Vec3(x[3 * m], x[3 * m + 1], x[3 * m + 2]) - fitter.pose().marker(body, m)).norm());
  }
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

std::vector<Evaluation::ActorError> Evaluation::actor_error(TakeSolver& ik) const {
  check(ik);
  const ModelInfo& info = ik.info();
  const std::vector<float> offsets = flat_offsets_mm(bound_);
  auto mpjpe = [&](const RealTake& r) {
    Score s;
    s.add(ik.solve(r.slotted, Protocol::offline, r.rate_hz), r.paired.truth, r.paired.frames(), test_.profile.parents, bound_, offsets.data());
    return s.result(r.label(), "real", Protocol::offline).mpjpe_mm;
  };
  // Mean over the pairs of |a - b|, each into `each` when given.
  auto distances = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b, std::vector<double>* each) {
    double sum = 0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      const double d = (a[i] - b[i]).norm();
      if (each) each->push_back(d);
      sum += d;
    }
    return a.empty() ? 0.0 : sum / static_cast<double>(a.size());
  };
  const std::unique_ptr<TakeSolver> window_model = make_take_solver("usolver");
  std::vector<ActorError> out;
  for (const RealTake& r : real_) {
    ActorError e;
    e.take = r.name;
    e.oracle_rms_mm = r.oracle.rms_mm;
    const fit::KinematicBody templ = fit::template_body(info.joints, info.parents, info.rest_offsets_mm, r.held_out);
    const fit::KinematicBody oracle = fit::body_for(r.oracle, info.joints, info.parents, info.markers, templ, fit::actor_label(r.oracle));
    // The streaming model's poses of the take once, made rigid on the bones the proportions
    // predict and on the oracle's (--skeleton): usolver-calibrate's guides for each, whatever
    // calibrate_markers_only says.
    const std::vector<float> poses = fit::streamed_poses(guide_, r.slotted.positions_mm.data(), r.slotted.valid.data(), r.slotted.frame_count);
    const fit::ProportionModel proportions = fit::learn_proportions(skeletons_, r.subject);
    const fit::TakeGuides streamed = fit::take_guides_of_poses(info, r.held_out, poses, r.slotted.frame_count, nullptr, proportions_ ? &proportions : nullptr),
                          on_bones_streamed = fit::take_guides_of_poses(info, r.held_out, poses, r.slotted.frame_count, &oracle.bone_mm),
                          on_template = fit::take_guides_of_poses(info, r.held_out, poses, r.slotted.frame_count);
    auto calibrate = [&](const fit::TakeGuides* g, const std::vector<Vec3>* bones = nullptr) {
      return fit::calibrate_take(info, r.held_out, r.slotted, 0, -1, 60, nullptr, bones, g);
    };
    const fit::Actor calibrated = calibrate(&streamed);
    const fit::RestPose want = fit::centred_rest_pose(oracle), got = fit::centred_rest_pose(calibrated.body),
                        start = fit::centred_rest_pose(templ);
    e.mean_joint_mm = distances(got.joints, want.joints, &e.joint_mm);
    e.mean_marker_mm = distances(got.markers, want.markers, &e.marker_mm);
    e.template_mean_joint_mm = distances(start.joints, want.joints, nullptr);
    ik.use_layout(r.held_out);
    e.ik_template_mpjpe_mm = mpjpe(r);
    if (!ik.use_actor(calibrated)) throw BadInputError("--actor-error: the solver cannot use an actor (ik can)");
    e.ik_calibrated_mpjpe_mm = mpjpe(r);
    ik.use_actor(r.oracle);
    e.ik_oracle_mpjpe_mm = mpjpe(r);
    const fit::Actor on_bones = calibrate(&on_bones_streamed, &oracle.bone_mm);
    e.skeleton_mean_marker_mm = distances(fit::centred_rest_pose(on_bones.body).markers, want.markers, nullptr);
    ik.use_actor(on_bones);
    e.ik_skeleton_mpjpe_mm = mpjpe(r);
    const fit::Actor markers_only = calibrate(nullptr);
    e.markers_only_mean_joint_mm = distances(fit::centred_rest_pose(markers_only.body).joints, want.joints, nullptr);
    ik.use_actor(markers_only);
    e.ik_markers_only_mpjpe_mm = mpjpe(r);
    ik.use_actor(calibrate(nullptr, &oracle.bone_mm));
    e.ik_markers_only_skeleton_mpjpe_mm = mpjpe(r);
    const fit::TakeGuides window{guide_joints(*window_model, r.held_out, r.slotted, r.rate_hz), templ.bone_mm};  // on the template, as it publishes
    const fit::Actor window_guided = calibrate(&window);
    e.window_guided_mean_joint_mm = distances(fit::centred_rest_pose(window_guided.body).joints, want.joints, nullptr);
    ik.use_actor(window_guided);
    e.ik_window_guided_mpjpe_mm = mpjpe(r);
    const fit::Actor template_bones = calibrate(&on_template);
    e.template_bones_mean_joint_mm = distances(fit::centred_rest_pose(template_bones.body).joints, want.joints, nullptr);
    ik.use_actor(template_bones);
    e.ik_template_bones_mpjpe_mm = mpjpe(r);
    e.calibrated_marker_median_mm = median_marker_residual_mm(calibrated.body, r.slotted);
    e.markers_only_marker_median_mm = median_marker_residual_mm(markers_only.body, r.slotted);
    e.oracle_marker_median_mm = median_marker_residual_mm(oracle, r.slotted);
    // The joint centres the take's own motion gives, against the solve's joints in the same frames.
    const int J = static_cast<int>(info.joints.size()), F = std::min(r.paired.frames(), r.slotted.frame_count);
    for (const fit::FunctionalJoint& c : fit::functional_joints(templ, r.slotted.positions_mm.data(), r.slotted.valid.data(), r.slotted.frame_count)) {
      double sum = 0;
      int n = 0;
      for (int t = 0; t < F; ++t)
        if (c.world_mm[t].allFinite())
          sum += (c.world_mm[t] - joint_position_mm(&r.paired.truth[(static_cast<std::size_t>(t) * J + c.joint) * kJointValues])).norm(), ++n;
      if (n > 0) e.functional.push_back({info.joints[c.joint], c.pinned_axes, sum / n});
    }
    out.push_back(std::move(e));
  }
  ik.use_layout(layout_);
  return out;
}

}  // namespace usolver::network
