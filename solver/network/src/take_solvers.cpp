#include "usolver/network/take_solvers.hpp"

#include <optional>

#include "usolver/core/data_dir.hpp"

#include "usolver/network/model_metadata.hpp"
#include "usolver/network/shipped_models.hpp"
#include "usolver/fit/actor_calibration.hpp"
#include "usolver/fit/kinematic_fit.hpp"
#include "usolver/fit/rigid_pose.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/motion/savitzky_golay.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::network {

namespace {

// The Table 5 ablations (docs/baselines.md), each run as "usolver-" + its name, and the
// NetworkConfig::ablation its file must have: "no-acc" is U-Solver trained without L_acc, a
// training option rather than a network config.
struct AblationSolver {
  std::string name, config_ablation, what;
};

const std::vector<AblationSolver>& ablation_solvers() {
  static const std::vector<AblationSolver> ablations{
      {"no-man", "no-man", "temporal attention without MAN"},
      {"tcn-man", "tcn-man", "MAN replaced by a 1-D convolution over 7 frames"},
      {"joint-2d", "joint-2d", "one attention over all T x N tokens in place of DeST's two"},
      {"no-temporal", "no-temporal", "no temporal attention (spatial attention and MAN)"},
      {"no-spatial", "no-spatial", "no spatial attention (temporal attention and MAN)"},
      {"no-acc", "", "trained without the acceleration loss"},
      {"quaternion", "quaternion", "a quaternion head instead of 6D"},
  };
  return ablations;
}

constexpr char kAblationPrefix[] = "usolver-";

// The ablation a solver name runs ("usolver-no-man" -> no-man's entry), or none.
const AblationSolver* ablation_of(const std::string& name) {
  if (name.rfind(kAblationPrefix, 0) != 0) return nullptr;
  const std::string rest = name.substr(sizeof(kAblationPrefix) - 1);
  for (const auto& a : ablation_solvers())
    if (a.name == rest) return &a;
  return nullptr;
}

// A network from a model file; `smooth` adds the Savitzky-Golay post-filter (causal in the live
// protocol, where no later frame exists yet); `ablation`, when given, is the one the file must be.
class NetworkTakeSolver final : public TakeSolver {
 public:
  NetworkTakeSolver(const std::string& path, const std::string& architecture, bool smooth, int batch, int threads,
                    const AblationSolver* ablation = nullptr)
      : model_(UsolverModel::load(path)), smooth_(smooth), batch_(batch), threads_(threads), path_(path) {
    const NetworkConfig& c = model_.info().config;
    // The bones poses are made rigid on until an actor is given: the model's reference skeleton.
    body_.parents = model_.info().parents;
    body_.bone_mm = fit::unflattened(model_.info().rest_offsets_mm);
    use_layout(motion::load_marker_layout(motion::default_marker_layout_path()));
    if (c.architecture != architecture)
      throw BadInputError(path + ": a " + c.architecture + " model, not the " + architecture + " this solver runs");
    if (ablation && c.ablation != ablation->config_ablation)
      throw BadInputError(path + ": " + (c.ablation.empty() ? "no ablation" : "the " + c.ablation + " ablation") + ", not the " +
                          ablation->name + " this solver runs");
  }
  const ModelInfo& info() const override { return model_.info(); }
  std::vector<float> solve(const motion::MarkerTrajectories& slotted, Protocol protocol, double) override {
    // A per-frame network gives every frame the same output whichever window holds it.
    const bool per_frame = model_.info().config.resnet();
    std::vector<float> y = solve_take(model_, slotted, per_frame ? Protocol::offline : protocol, batch_, threads_,
                                      model_.info().config.actor ? &actor_ : nullptr);
    if (smooth_)
      motion::savitzky_golay({15, 2, protocol == Protocol::live}, slotted.frame_count, model_.info().config.joints * motion::kJointValues, y);
    make_rigid(body_, slotted, 0, slotted.frame_count, y);
    return y;
  }
  bool causal() const override { return model_.info().config.causal || (model_.info().config.resnet() && !smooth_); }
  std::int64_t parameter_count() const override { return model_.parameter_count(); }
  bool conditioned_on_actor() const override { return model_.info().config.actor; }
  // An actor model solves as the actor given, else as the template of the layout model in use;
  // every network's poses are made rigid on the actor's bones.
  bool use_actor(const fit::Actor& actor) override {
    const ModelInfo& i = model_.info();
    if (template_.markers() == 0) return false;  // slots not the shipped layout's: its actors do not fit
    body_ = fit::body_for(actor, i.joints, i.parents, i.markers, template_, fit::actor_label(actor));
    actor_ = fit::actor_offsets(body_);
    return true;
  }
  std::vector<float> solve_with_actor_schedule(const motion::MarkerTrajectories& s,
                                               const std::vector<std::pair<int, fit::Actor>>& schedule) override {
    if (!solves_actor_schedule()) return {};
    const StreamingModel& stream = *model_.streaming();
    const ModelInfo& i = model_.info();
    const int M = s.marker_count(), J = i.config.joints, F = s.frame_count;
    std::vector<float> y(static_cast<std::size_t>(F) * J * 9, 0.f);
    StreamState state(stream);
    fit::KinematicBody body = template_;
    std::size_t next = 0;
    int stretch = 0;  // first frame solved with `body`
    auto finish_stretch = [&](int end) {
      make_rigid(body, s, stretch, end, y, next > 0);
      stretch = end;
    };
    if (i.config.actor) set_stream_actor(stream, state, fit::actor_offsets(body));
    for (int t = 0; t < F; ++t) {
      for (; next < schedule.size() && schedule[next].first <= t; ++next) {
        finish_stretch(t);
        body = fit::body_for(schedule[next].second, i.joints, i.parents, i.markers, template_, fit::actor_label(schedule[next].second));
        if (i.config.actor) set_stream_actor(stream, state, fit::actor_offsets(body));
      }
      solve_next_frame(stream, state, &s.positions_mm[static_cast<std::size_t>(t) * M * 3], &s.valid[static_cast<std::size_t>(t) * M],
                       &y[static_cast<std::size_t>(t) * J * 9]);
    }
    finish_stretch(F);
    return y;
  }
  bool solves_actor_schedule() const override { return model_.streaming() && template_.markers() > 0; }
  bool publish_free_joints() override {
    free_joints_ = true;
    return true;
  }
  bool refine_with_markers(const fit::RefineOptions& options) override {
    if (template_.markers() == 0) return false;
    refine_ = options;
    return true;
  }
  void use_layout(const motion::MarkerLayout& layout) override {
    const ModelInfo& i = model_.info();
    if (layout.names() != i.markers) {
      if (!i.config.actor) return;  // the reference bones alone, for the rigid output
      throw BadInputError(path_ + ": its marker slots are not those of layout " + layout.name + ", its template actor's");
    }
    body_ = template_ = fit::template_body(i.joints, i.parents, i.rest_offsets_mm, layout);
    actor_ = fit::actor_offsets(template_);
  }

 private:
  // Frames [first, end) of y made one rigid skeleton on `body`'s bones: refined against the
  // markers when refine_with_markers is on and `refine` (already forward kinematics), else fitted
  // to the network's own joints (fit::rigid_take).
  void make_rigid(const fit::KinematicBody& body, const motion::MarkerTrajectories& s, int first, int end, std::vector<float>& y,
                  bool refine = true) const {
    if (end <= first) return;
    const std::size_t M = static_cast<std::size_t>(s.marker_count()), J = body.parents.size(), t = static_cast<std::size_t>(first);
    float* frames = &y[t * J * motion::kJointValues];
    if (refine_ && refine) fit::refine_take(body, &s.positions_mm[t * M * 3], &s.valid[t * M], end - first, frames, *refine_);
    else if (!free_joints_) fit::rigid_take(body.parents, body.bone_mm, end - first, frames);
  }

  UsolverModel model_;
  bool smooth_;
  int batch_, threads_;
  std::string path_;
  fit::KinematicBody template_, body_;  // actor models: the layout model's template body, the actor's body
  ActorOffsets actor_;                  // and its offsets, the network's actor input
  std::optional<fit::RefineOptions> refine_;
  bool free_joints_ = false;  // publish_free_joints: the network's joints as they are
};

class KinematicTakeSolver final : public TakeSolver {
 public:
  explicit KinematicTakeSolver(const std::string& model_path)
      : info_(read_model_info(model_path, read_safetensors(model_path))), path_(model_path) {
    use_layout(motion::load_marker_layout(motion::default_marker_layout_path()));
  }
  const ModelInfo& info() const override { return info_; }
  std::vector<float> solve(const motion::MarkerTrajectories& slotted, Protocol, double rate_hz) override {
    // With an actor there is nothing left to calibrate; without, the take's first 2 s.
    return fit::fit_take(body_, slotted.positions_mm.data(), slotted.valid.data(), slotted.frame_count, rate_hz, actor_ ? 0.0 : 2.0);
  }
  bool causal() const override { return true; }
  std::int64_t parameter_count() const override { return 0; }
  bool use_actor(const fit::Actor& actor) override {
    body_ = fit::body_for(actor, info_.joints, info_.parents, info_.markers, template_, fit::actor_label(actor));
    actor_ = true;
    return true;
  }
  void use_layout(const motion::MarkerLayout& layout) override {
    if (layout.names() != info_.markers)
      throw BadInputError(path_ + ": its marker slots are not those of layout " + layout.name + ", which ik needs");
    template_ = body_ = fit::template_body(info_.joints, info_.parents, info_.rest_offsets_mm, layout);
    actor_ = false;
  }

 private:
  ModelInfo info_;
  std::string path_;
  fit::KinematicBody template_, body_;
  bool actor_ = false;
};

}  // namespace

const std::vector<std::pair<std::string, std::string>>& take_solver_names() {
  static const std::vector<std::pair<std::string, std::string>> names = [] {
    std::vector<std::pair<std::string, std::string>> out{
        {"usolver", "U-Solver, the network in --model (default: the shipped usolver-cmu41)"},
        {"usolver-stream", "U-Solver's streaming variant (default model: usolver-cmu41-stream), what usolver-live runs per frame"},
        {"usolver-actor", "U-Solver's streaming variant conditioned on the calibrated actor (default model: usolver-cmu41-actor); "
                          "solves as --actor's actor, or the layout model's template without one"},
        {"resnet", "Holden 2018's per-frame ResNet, trained here (default model: resnet-cmu41)"},
        {"resnet-sg", "the ResNet with a Savitzky-Golay post-filter (15 frames, order 2; causal when live)"},
        {"ik", "kinematic fit: per-frame robust Levenberg-Marquardt on the skeleton --model declares and the shipped "
               "layout, bones and marker offsets calibrated on each take's first 2 s"},
    };
    for (const auto& a : ablation_solvers())
      out.emplace_back(kAblationPrefix + a.name, "Table 5 ablation: " + a.what + " (default model: ablations/" + a.name + ")");
    return out;
  }();
  return names;
}

std::vector<std::string> take_solver_list() {
  std::vector<std::string> out;
  for (const auto& [name, what] : take_solver_names()) out.push_back(name);
  return out;
}

std::string take_solver_help() {
  std::string out;
  for (const auto& [name, what] : take_solver_names()) out += "\n  " + name + ": " + what;
  return out;
}

std::string default_take_solver_model(const std::string& name) {
  if (const auto* ablation = ablation_of(name)) return data_path("models/ablations/" + ablation->name + ".safetensors");
  return shipped_model(name.rfind("resnet", 0) == 0 ? kResnetModel
                       : name == "usolver-stream"  ? kStreamingModel
                       : name == "usolver-actor"   ? kActorModel
                                                   : kWindowModel);
}

std::vector<float> guide_joints(TakeSolver& guide, const motion::MarkerLayout& layout, const motion::MarkerTrajectories& slotted,
                                double rate_hz) {
  guide.use_layout(layout);
  const std::vector<float> y = guide.solve(slotted, Protocol::offline, rate_hz);
  std::vector<float> joints;
  joints.reserve(y.size() / motion::kJointValues * 3);
  for (std::size_t i = 0; i + motion::kJointValues <= y.size(); i += motion::kJointValues) {
    const motion::Vec3 p = motion::joint_position_mm(&y[i]);
    joints.insert(joints.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  return joints;
}

std::unique_ptr<TakeSolver> make_take_solver(const std::string& name, const std::string& model, int batch, int threads) {
  const std::string path = model.empty() ? default_take_solver_model(name) : model;
  if (name == "usolver" || name == "usolver-stream") return std::make_unique<NetworkTakeSolver>(path, "usolver", false, batch, threads);
  if (name == "usolver-actor") {
    auto solver = std::make_unique<NetworkTakeSolver>(path, "usolver", false, batch, threads);
    if (!solver->conditioned_on_actor())
      throw BadInputError(path + ": not conditioned on the actor (usolver-train --actor), which the usolver-actor solver runs");
    return solver;
  }
  if (name == "resnet" || name == "resnet-sg") return std::make_unique<NetworkTakeSolver>(path, "resnet", name == "resnet-sg", batch, threads);
  if (name == "ik") return std::make_unique<KinematicTakeSolver>(path);
  if (const auto* ablation = ablation_of(name))
    return std::make_unique<NetworkTakeSolver>(path, "usolver", false, batch, threads, ablation);
  std::string known;
  for (const auto& n : take_solver_list()) known += (known.empty() ? "" : ", ") + n;
  throw BadInputError("no solver named '" + name + "' (known: " + known + ")");
}

}  // namespace usolver::network
