#include "usolver/solver/kinematic_solver.hpp"

#include "usolver/core/errors.hpp"
#include "usolver/fit/actor.hpp"
#include "usolver/fit/kinematic_fit.hpp"
#include "usolver/network/model_metadata.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/solver/detail/network_pose.hpp"

namespace usolver {
namespace {

using detail::observed_fraction;
using detail::PoseWriter;

class KinematicStream final : public SolverStream {
 public:
  KinematicStream(const fit::KinematicBody& body, network::ModelInfo info, const SkeletonDefinition& skeleton)
      : info_(std::move(info)), template_(body), fitter_(body), writer_(skeleton.parents), y_(info_.joints.size() * 9) {}
  bool push(const float* positions_mm, const std::uint8_t* observed, PoseFrame& out) noexcept override {
    fitter_.fit(positions_mm, observed, y_.data());  // too few markers: the previous pose, held
    writer_.write(y_.data(), observed_fraction(observed, template_.markers()), out);
    return true;
  }
  void reset() noexcept override { fitter_.reset(); }
  bool use_actor(const fit::Actor& actor) override {
    fitter_ = fit::KinematicFitter(fit::body_for(actor, info_.joints, info_.parents, info_.markers, template_, fit::actor_label(actor)));
    return true;
  }

 private:
  network::ModelInfo info_;  // joints, parents and slots the actor must match
  fit::KinematicBody template_;
  fit::KinematicFitter fitter_;
  PoseWriter writer_;
  std::vector<float> y_;
};

class KinematicSolver final : public PoseSolver {
 public:
  KinematicSolver(network::ModelInfo info, const motion::MarkerLayout& layout, const std::string& model_path)
      : info_(std::move(info)),
        solver_info_{"ik", model_path, "kinematic fit (robust Levenberg-Marquardt per frame) on the " + layout.name + " layout"},
        skeleton_(detail::skeleton_of(info_)),
        body_(fit::template_body(info_.joints, info_.parents, info_.rest_offsets_mm, layout)) {
    skeleton_.solver = "ik";
    skeleton_.version = skeleton_version(skeleton_);
  }
  const SolverInfo& info() const override { return solver_info_; }
  const std::vector<std::string>& marker_slots() const override { return info_.markers; }
  int window_frames() const override { return info_.config.frames; }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }
  std::unique_ptr<SolverStream> open_stream() const override { return std::make_unique<KinematicStream>(body_, info_, skeleton_); }
  bool publishes_rigid_pose() const override { return true; }
  // A window: tracked from its first frame to the target with a fresh stream.
  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    if (w.markers != static_cast<int>(info_.markers.size()) || target < 0 || target >= w.frames) return false;
    KinematicStream scratch(body_, info_, skeleton_);
    for (int t = 0; t <= target; ++t) scratch.push(w.position(t, 0), &w.observed[t * w.markers], out);
    return true;
  }

 private:
  network::ModelInfo info_;
  SolverInfo solver_info_;
  SkeletonDefinition skeleton_;
  fit::KinematicBody body_;
};

}  // namespace

std::unique_ptr<PoseSolver> make_kinematic_solver(const std::string& model_path, const std::string& layout_path) {
  network::ModelInfo info = network::read_model_info(model_path, network::read_safetensors(model_path));
  const motion::MarkerLayout layout = motion::load_marker_layout(layout_path);
  if (layout.names() != info.markers)
    throw BadInputError(layout_path + ": its markers are not the marker slots of " + model_path + " (" + info.layout + ")");
  return std::make_unique<KinematicSolver>(std::move(info), layout, model_path);
}

}  // namespace usolver
