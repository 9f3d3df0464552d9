#pragma once
// usolver-eval's and usolver-compare's scoring: a take solver on the held-out synthetic test split
// (at a given noise) and on the real paired takes cmu-01_01, cmu-05_13 and cmu-02_01, in the protocols
// offline, live and calibrated (docs/network.md, docs/baselines.md).
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "usolver/motion/corruption.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/motion_library.hpp"
#include "usolver/motion/paired_take.hpp"
#include "usolver/fit/actor.hpp"
#include "usolver/fit/take_calibration.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/take_solvers.hpp"

namespace usolver::network {

struct EvalResult {
  std::string data, noise, protocol;
  double frames = 0, mpjpe_mm = 0, mpjre_deg = 0, mpmpe_mm = 0, accel_error_mm = 0;
  /// Bone-length variation of what the solver published: per take the standard deviation over
  /// frames of each bone's length, its mean over bones (weighted by frames) and its largest, mm.
  /// 0 for a rigid skeleton.
  double bone_sd_mm = 0, bone_sd_max_mm = 0;
  /// Calibrated protocols: calibrations the plausibility gate refused (fit::implausibility); such
  /// a take is solved as without an actor (a network: the template), as usolver-live keeps a
  /// subject on its current actor.
  int calibrations_refused = 0;
  double solve_seconds = 0;  ///< time spent in the solver, this protocol
  std::vector<double> joint_mpjpe_mm;  ///< per joint of the skeleton profile, in its order
};
/// Every field, as usolver-eval's and usolver-compare's JSON write it (`nlohmann::json j = r`).
void to_json(nlohmann::json& j, const EvalResult& r);

/// The test data, loaded once and scored against any number of solvers.
class Evaluation {
 public:
  /// data_dir is ../shared/data; max_takes limits the synthetic takes (0 = all 49); seed picks
  /// the synthetic subjects and noise. Throws BadInputError naming a missing or broken file.
  /// `hold_out` false: the real takes' layout model is the shipped one, fitted with their own
  /// calibrations too (not a cross-actor figure; for comparison only).
  Evaluation(const std::string& data_dir, int max_takes = 0, std::uint64_t seed = 7, bool hold_out = true);

  /// Every synthetic test take (or the first `takes`, when positive) as one stream with a random
  /// subject, corrupted by `noise`: the offline result, then (unless !live) the live one.
  std::vector<EvalResult> synthetic(TakeSolver& solver, const std::string& noise_name, const motion::CorruptionConfig& noise,
                                    bool live = true, int takes = 0) const;
  /// Each real capture's markers against its Vicon solve: offline, then (unless !live) live. A
  /// solver with a calibration of its own (ik) starts from the layout model fitted without that
  /// take (cross-actor: profiles/layouts/cmu41-without-<take>.json).
  std::vector<EvalResult> real(TakeSolver& solver, bool live = true) const;
  /// Protocol `calibrated`: each take solved with the actor usolver-calibrate's calibration finds
  /// on that take's own markers (never the ground truth), the synthetic takes at `noise` with the
  /// layout model as prior, each real take with the layout model fitted without it. Empty when
  /// the solver cannot use an actor.
  std::vector<EvalResult> calibrated(TakeSolver& solver, const std::string& noise_name, const motion::CorruptionConfig& noise,
                                     int takes = 0) const;

  /// What usolver-calibrate's calibration leaves on synthetic takes, against the drawn actor's
  /// truth: RMS per axis of every marker offset's error and of every bone offset's (the root's
  /// excepted), mm, pooled over the first `takes` takes (0 = all) at `noise`, calibrated on the
  /// first `seconds` s of each (0: the whole take). What an actor model is trained to expect.
  struct CalibrationError {
    int takes = 0;
    double marker_rms_mm = 0, bone_rms_mm = 0;  ///< per axis
    double marker_mean_distance_mm = 0;         ///< mean over markers of |error|
    /// The same of the template actor (the layout model's mean, the reference skeleton): what
    /// the calibration starts from, and what an uncalibrated solve assumes.
    double template_marker_rms_mm = 0, template_bone_rms_mm = 0, template_marker_mean_distance_mm = 0;
  };
  CalibrationError calibration_error(const ModelInfo& info, const motion::CorruptionConfig& noise, int takes = 0,
                                     double seconds = 0) const;

  /// The calibration's scoreboard on the real paired takes: usolver-calibrate's actor (on the
  /// whole take, the layout model fitted without it as prior, guided by the shipped streaming
  /// model's joints) against the oracle, the actor the take's Vicon solve implies
  /// (fit::oracle_actor): per joint and per marker the distance at rest, marker centroids aligned,
  /// mm; and `ik`'s MPJPE solving the take with the template (the held-out layout model), the
  /// calibrated actor and the oracle. The same from the markers alone and guided by the window
  /// model, for comparison.
  struct ActorError {
    std::string take;
    std::vector<double> joint_mm, marker_mm;  ///< per joint (info order) and per marker (slot order)
    double mean_joint_mm = 0, mean_marker_mm = 0;
    double template_mean_joint_mm = 0;        ///< the template actor's distance to the oracle, for scale
    double ik_template_mpjpe_mm = 0, ik_calibrated_mpjpe_mm = 0, ik_oracle_mpjpe_mm = 0;
    /// Skeleton given (usolver-calibrate --skeleton with the take's ASF): the markers calibrated on
    /// the oracle's bones, their mean distance to the oracle's and ik's MPJPE with that actor.
    double skeleton_mean_marker_mm = 0, ik_skeleton_mpjpe_mm = 0;
    double oracle_rms_mm = 0;                 ///< the oracle's own marker residual (the solve's)
    /// usolver-calibrate --markers-only: the actor's mean joint distance to the oracle, ik's MPJPE
    /// with it, and the same on the oracle's bones (--skeleton).
    double markers_only_mean_joint_mm = 0, ik_markers_only_mpjpe_mm = 0, ik_markers_only_skeleton_mpjpe_mm = 0;
    /// Guided by the shipped window model's published joints instead (usolver-calibrate cannot:
    /// it runs without LibTorch): the actor's mean joint distance to the oracle and ik's MPJPE.
    double window_guided_mean_joint_mm = 0, ik_window_guided_mpjpe_mm = 0;
    /// Guided on the template's bones instead of the proportions' (usolver-eval --template-bones):
    /// the actor's mean joint distance to the oracle and ik's MPJPE with it.
    double template_bones_mean_joint_mm = 0, ik_template_bones_mpjpe_mm = 0;
    /// How well each actor explains the markers: the median marker residual of ik's fit of the
    /// whole take with usolver-calibrate's actor, with the markers-only one and with the oracle, mm.
    double calibrated_marker_median_mm = 0, markers_only_marker_median_mm = 0, oracle_marker_median_mm = 0;
    /// The joint centres the take's own motion places (fit::functional_joints, the template as
    /// start): each one's mean distance from the solve's joint over the take.
    struct Functional {
      std::string joint;
      int pinned_axes = 0;
      double mean_mm = 0;
    };
    std::vector<Functional> functional;
  };
  std::vector<ActorError> actor_error(TakeSolver& ik) const;

  /// Poses no training take holds: the synthetic takes' shoulders turned by up to `deg` and their
  /// hips by half of it (RandomizationConfig::limb_rotation_deg); 0, the default: as captured.
  void turn_limbs(double deg) { limb_rotation_deg_ = deg; }

  /// The calibrated protocol and calibration_error calibrate from the markers alone
  /// (usolver-calibrate --markers-only) instead of guided, for comparison; the scoreboard shows both.
  void calibrate_markers_only(bool on) { markers_only_ = on; }
  /// The guided calibration's bones: predicted from the limbs by the skeletons' proportions
  /// (fit::ProportionModel, leave-one-out; the default), or the template's.
  void use_proportions(bool on) { proportions_ = on; }

  int synthetic_takes() const { return static_cast<int>(test_.takes.size()); }
  /// "synthetic test (N takes, subjects ...)", N = `takes` when positive and fewer than loaded.
  std::string synthetic_label(int takes = 0) const;
  /// Markers of the shipped layout that the real capture lacks (never observed).
  const std::vector<std::string>& real_missing() const { return missing_; }

 private:
  void check(const TakeSolver& solver) const;
  /// What guides usolver-calibrate's calibration of `slotted`'s first `count` frames (-1: all;
  /// fit::streamed_take_guides); empty with calibrate_markers_only.
  /// The guides' bones come from the shipped skeletons' proportions learnt without `subject`'s
  /// (as motion/manifest.csv names them), unless use_proportions(false).
  fit::TakeGuides guides(const ModelInfo& info, const motion::MarkerLayout& prior, const motion::MarkerTrajectories& slotted,
                         const std::string& subject, int count = -1) const;

  struct RealTake {
    std::string name;                  ///< e.g. cmu-01_01
    std::string subject;               ///< as motion/manifest.csv names them: 01
    motion::PairedTake paired;
    motion::MarkerTrajectories slotted;
    double rate_hz = 120;
    motion::MarkerLayout held_out;     ///< the layout model fitted without this take
    fit::Actor oracle;                 ///< the actor its Vicon solve implies (fit::oracle_actor)
    std::string label() const { return "real " + name + " (Vicon markers vs Vicon solve)"; }
  };

  std::uint64_t seed_;
  StreamingModel guide_;  ///< the shipped streaming model: usolver-calibrate's guide
  double limb_rotation_deg_ = 0;
  bool markers_only_ = false, proportions_ = true;
  fit::SkeletonSamples skeletons_;  ///< the shipped skeletons (solver/profiles/cmu_skeletons.json)
  motion::MarkerLayout layout_;
  motion::BoundLayout bound_;
  motion::MotionLibrary test_;
  std::vector<RealTake> real_;
  std::vector<std::string> missing_;
};

/// The noises the tables use: none, and the paper's (sigma_o = sigma_s = 0.1, beta = 0.3 m).
motion::CorruptionConfig clean_noise();

}  // namespace usolver::network
