#pragma once
// What a take cannot pin (the spine's segments, the clavicles, the hands), its actor's limbs
// predict: a ridge regression of every profile bone on the four limb lengths, learnt from the
// skeletons of the people in ../shared (their ASFs, solver/profiles/cmu_skeletons.json).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "usolver/motion/rotation.hpp"

namespace usolver::fit {

using motion::Vec3;

/// One person's skeleton reduced to the profile: each joint's rest position relative to its
/// parent, world axes at rest (C3D axes: X forward, Y left, Z up), mm (root: 0).
struct SkeletonSample {
  std::string subject;  ///< who: one person may have several files (leave-one-out drops them all)
  std::string source;   ///< the file it came from
  std::vector<Vec3> bones_mm;
};

struct SkeletonSamples {
  std::vector<std::string> joints;  ///< the profile's, in order
  std::vector<SkeletonSample> samples;
};

/// Reads a skeletons file (usolver-data skeletons writes one). Throws BadInputError naming the file
/// and what is wrong (a sample without every joint, a bone that is not [x, y, z]).
SkeletonSamples load_skeleton_samples(const std::string& path);
void save_skeleton_samples(const SkeletonSamples& samples, const std::string& source_note, const std::string& path);
std::string default_skeleton_samples_path();  ///< solver/profiles/cmu_skeletons.json

struct ProportionModel {
  /// The inputs: each a left and right joint whose bones' mean length is one limb length
  /// (thigh, shank, upper arm, forearm: what a take's motion pins).
  std::vector<std::pair<int, int>> limbs;
  Eigen::VectorXd mean_lengths_mm;             ///< over the samples learnt from
  std::vector<Eigen::MatrixXd> coefficients;   ///< per joint: 3 x (1 + limbs), on centred lengths
  int samples = 0;
  int joints() const { return static_cast<int>(coefficients.size()); }
};

/// Learns the regression from every sample but `exclude_subject`'s ("": none). `ridge_mm2`: the
/// shrinkage toward the samples' mean, per sample on each centred limb length (mm^2). With an
/// ASF's exact limbs 20 predicts best (usolver-data skeletons, leave-one-out); a take's limbs are
/// measured from a network's poses, 10-60 mm off, and 200 calibrated the three real takes and the
/// synthetic ones best of 20, 200 and 1000 (docs/calibration.md "Proportions"). Throws
/// BadInputError when a limb joint is not the samples' or fewer than limbs + 2 samples remain.
ProportionModel learn_proportions(const SkeletonSamples& samples, const std::string& exclude_subject = "", double ridge_mm2 = 200);

/// The limb lengths (mm) of `bones_mm` (the profile's bones), as the model reads them.
Eigen::VectorXd limb_lengths_mm(const ProportionModel& model, const std::vector<Vec3>& bones_mm);

/// Every bone of an actor with those limb lengths (mm), world axes at rest, mm (root: 0).
std::vector<Vec3> predict_bones(const ProportionModel& model, const Eigen::VectorXd& limb_lengths_mm);

/// The limb lengths a solver's poses give: per limb the median over frames of the distance between
/// its joint and its parent (mean of left and right). poses: frames * J * 9 (the window Y layout,
/// p_WJ mm world at 6..8); frames without both joints finite are skipped. NaN for a limb no frame shows.
Eigen::VectorXd limb_lengths_of_poses(const ProportionModel& model, const std::vector<int>& parents, const float* poses, int frames);

}  // namespace usolver::fit
