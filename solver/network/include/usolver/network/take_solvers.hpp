#pragma once
// The solvers usolver-solve and usolver-eval run on whole takes, by name: U-Solver from a model
// file, and the baselines it is compared with (docs/baselines.md).
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "usolver/fit/actor.hpp"
#include "usolver/fit/body_calibration.hpp"
#include "usolver/fit/kinematic_fit.hpp"
#include "usolver/fit/take_calibration.hpp"
#include "usolver/network/take_solver.hpp"

namespace usolver::network {

class TakeSolver {
 public:
  virtual ~TakeSolver() = default;
  /// Marker slots, joints, parents and reference skeleton of what it outputs.
  virtual const ModelInfo& info() const = 0;
  /// Every frame of `slotted` (in info().markers order) as frames * J * 9 (6D of R_WJ, p_WJ mm);
  /// rate_hz is the capture's frame rate. Every frame is one rigid skeleton: p_WJ is forward
  /// kinematics of the rotations on the subject's bones (the actor's once use_actor was given
  /// one, else the reference skeleton's), a network's own joints being the fit's targets
  /// (fit::rigid_take).
  virtual std::vector<float> solve(const motion::MarkerTrajectories& slotted, Protocol protocol, double rate_hz) = 0;
  /// True when each frame depends on earlier frames only, so offline and live are one solve.
  virtual bool causal() const = 0;
  virtual std::int64_t parameter_count() const = 0;  ///< learnt parameters (0 for a fit)
  /// Solves every later take with this actor (ik: its body, no calibration of its own; an actor
  /// model: its actor input; every network: its bones for the rigid output). False when the
  /// solver cannot use an actor (a model whose slots are not the shipped layout's); the caller
  /// says so. Throws BadInputError when the actor is not in the solver's skeleton.
  virtual bool use_actor(const fit::Actor&) { return false; }
  /// Refines every solved frame against the markers with the actor's body (fit::refine_take):
  /// networks on the shipped layout (false: the others, and ik). The network's rotations are
  /// held, so what the markers do not show stays the network's.
  virtual bool refine_with_markers(const fit::RefineOptions&) { return false; }
  /// As usolver-live solves a streaming model's stream: the template until schedule[0]'s frame,
  /// then each actor from its frame on (the online calibration's estimates as they arrive), in one
  /// stream. Each stretch is made rigid on its actor's bones (an actor model is told that actor)
  /// and, when refine_with_markers is on, refined onto the markers with its body; the template's
  /// stretch only made rigid, as live refines only once a subject has an actor. Empty for the
  /// solvers that cannot (see solves_actor_schedule).
  virtual std::vector<float> solve_with_actor_schedule(const motion::MarkerTrajectories&,
                                                       const std::vector<std::pair<int, fit::Actor>>&) {
    return {};
  }
  /// True where solve_with_actor_schedule solves (a streaming network on the shipped layout).
  virtual bool solves_actor_schedule() const { return false; }
  /// For comparison only: a network's own joints (free points whose bones stretch from frame to
  /// frame, what usolver published before one rigid skeleton out) instead of the rigid pose;
  /// false where the solver has no such joints (ik). --refine's pose stays rigid.
  virtual bool publish_free_joints() { return false; }
  /// True for a model conditioned on the actor (config.actor): without an actor it solves as
  /// the template, so a tool with no actor file calibrates the take first.
  virtual bool conditioned_on_actor() const { return false; }
  /// The layout model the solver's own calibration starts from (ik), or whose template an actor
  /// model solves as until it is given an actor; the others ignore it. Forgets the last actor.
  virtual void use_layout(const motion::MarkerLayout&) {}
};

/// What guides a take's calibration (fit::CalibrationOptions::guide_joints_mm): the joints of
/// `guide`'s offline solve of `slotted` on the template of `layout` (its published rigid pose),
/// frames * J * 3 floats, mm world. The guide keeps that layout afterwards.
std::vector<float> guide_joints(TakeSolver& guide, const motion::MarkerLayout& layout, const motion::MarkerTrajectories& slotted,
                                double rate_hz);

/// (name, what it is) of every solver make_take_solver knows.
const std::vector<std::pair<std::string, std::string>>& take_solver_names();
/// The names alone, and the lines "  name: what it is" for a tool's --help.
std::vector<std::string> take_solver_list();
std::string take_solver_help();

/// The shipped model a solver runs when given none (ik: the one whose skeleton it borrows).
std::string default_take_solver_model(const std::string& name);

/// "usolver" / "resnet": the network in `model_path` (empty: the default), `batch` windows a
/// pass on `threads` threads; "resnet-sg" adds the post-filter; "usolver-<ablation>" (Table 5:
/// no-man, tcn-man, joint-2d, no-temporal, no-spatial, no-acc, quaternion) a U-Solver file of
/// that ablation (default: solver/models/ablations/<ablation>). "ik": the kinematic fit
/// (usolver/fit) with the skeleton `model_path` declares (joints, parents, reference bone
/// offsets) and the shipped marker layout, calibrated on the first 2 s of each take. Throws
/// BadInputError for an unknown name, an unusable model file or one of another architecture or
/// ablation.
std::unique_ptr<TakeSolver> make_take_solver(const std::string& name, const std::string& model_path = {}, int batch = 16,
                                             int threads = 1);

}  // namespace usolver::network
