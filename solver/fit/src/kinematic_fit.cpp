#include "usolver/fit/kinematic_fit.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "usolver/fit/body_calibration.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::fit {

using detail::robust_cost;
using detail::robust_weight;
using detail::skew;

namespace {

Vec3 marker_at(const float* xyz, int m) { return {xyz[3 * m], xyz[3 * m + 1], xyz[3 * m + 2]}; }

Mat3 orthonormal(const Mat3& R) { return Eigen::Quaterniond(R).normalized().toRotationMatrix(); }

constexpr std::size_t kMaxChain = 32;  // joints from a marker's joint to the root

}  // namespace

KinematicFitter::KinematicFitter(KinematicBody body, FitOptions options)
    : body_(std::move(body)), options_(options), pose_(body_.joints()), saved_(body_.joints()), tracked_(body_.joints()) {
  const int J = body_.joints(), M = body_.markers();
  if (J == 0 || static_cast<int>(body_.bone_mm.size()) != J || static_cast<int>(body_.marker_mm.size()) != M)
    throw BadInputError("kinematic fit: the body's bones or marker offsets do not match its joints and markers");
  for (int m = 0; m < M; ++m)
    if (body_.marker_joint[m] < 0 || body_.marker_joint[m] >= J)
      throw BadInputError("kinematic fit: marker " + std::to_string(m) + " rides joint " + std::to_string(body_.marker_joint[m]) +
                          ", which the body does not have");
  chain_ = detail::ancestor_chains(body_.parents);
  for (const auto& chain : chain_)
    if (chain.size() > kMaxChain) throw BadInputError("kinematic fit: a chain of more than 32 joints");
  held_ = pose_.local;
  const int n = detail::pose_parameters(J);
  H_.setZero(n, n);
  g_.setZero(n);
  delta_.setZero(n);
  ldlt_ = Eigen::LDLT<Eigen::MatrixXd>(n);
  seen_.assign(M, 0);
  pose_.forward(body_);
}

// How far joint j's rotation has moved from where the frame started, as a world rotation vector.
Vec3 KinematicFitter::drift(int j) const {
  const Vec3 e = motion::matrix_to_axis_angle(pose_.local[j] * held_[j].transpose());
  return j == 0 ? e : Vec3(pose_.R[body_.parents[j]] * e);
}

double KinematicFitter::cost(const float* xyz, double c) const {
  double sum = 0;
  for (int m = 0; m < body_.markers(); ++m)
    if (seen_[m]) sum += robust_cost((marker_at(xyz, m) - pose_.marker(body_, m)).squaredNorm(), c);
  for (int j = 0; j < body_.joints() && hold_ > 0; ++j) sum += hold_ * drift(j).squaredNorm();
  return sum;
}

// One Gauss-Newton step of the robust cost (IRLS weights), Marquardt-damped by lambda.
void KinematicFitter::step(const float* xyz, double c, double lambda) {
  H_.setZero();
  g_.setZero();
  Mat3 A[kMaxChain];
  for (int m = 0; m < body_.markers(); ++m) {
    if (!seen_[m]) continue;
    const Vec3 q = pose_.marker(body_, m);
    const Vec3 r = marker_at(xyz, m) - q;
    const double w = robust_weight(r.squaredNorm(), c);
    const auto& chain = chain_[body_.marker_joint[m]];
    const int n = static_cast<int>(chain.size());
    for (int i = 0; i < n; ++i) A[i] = -skew(q - pose_.p[chain[i]]);  // d q / d w_a
    H_.block<3, 3>(0, 0).diagonal().array() += w;
    g_.segment<3>(0) += w * r;
    for (int i = 0; i < n; ++i) {
      const int ai = 3 + 3 * chain[i];
      H_.block<3, 3>(0, ai) += w * A[i];
      g_.segment<3>(ai) += w * A[i].transpose() * r;
      for (int k = 0; k <= i; ++k) H_.block<3, 3>(ai, 3 + 3 * chain[k]) += w * A[i].transpose() * A[k];
    }
  }
  for (int j = 0; j < body_.joints() && hold_ > 0; ++j) {
    H_.block<3, 3>(3 + 3 * j, 3 + 3 * j).diagonal().array() += hold_;
    g_.segment<3>(3 + 3 * j) -= hold_ * drift(j);
  }
  // Chains list a joint before its ancestors, so every block written (row joint <= column joint)
  // lies on or above the diagonal: the upper triangle holds the whole symmetric matrix.
  H_.diagonal() += lambda * H_.diagonal() + Eigen::VectorXd::Constant(H_.rows(), 1e-9);
  ldlt_.compute(H_.selfadjointView<Eigen::Upper>());
  delta_ = ldlt_.solve(g_);
  pose_.apply(body_, delta_.data());
}

// The rest pose, turned and moved onto the observed markers (Kabsch over the seen ones).
void KinematicFitter::start(const float* xyz) {
  std::fill(pose_.local.begin(), pose_.local.end(), Mat3::Identity());
  pose_.root.setZero();
  pose_.forward(body_);
  Vec3 mean_rest = Vec3::Zero(), mean_seen = Vec3::Zero();
  int n = 0;
  for (int m = 0; m < body_.markers(); ++m)
    if (seen_[m]) mean_rest += pose_.marker(body_, m), mean_seen += marker_at(xyz, m), ++n;
  mean_rest /= n, mean_seen /= n;
  Mat3 S = Mat3::Zero();
  for (int m = 0; m < body_.markers(); ++m)
    if (seen_[m]) S += (marker_at(xyz, m) - mean_seen) * (pose_.marker(body_, m) - mean_rest).transpose();
  Eigen::JacobiSVD<Mat3> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  pose_.local[0] = svd.matrixU() * D * svd.matrixV().transpose();
  pose_.root = mean_seen - pose_.local[0] * mean_rest;
  pose_.forward(body_);
}

// Levenberg-Marquardt on the robust cost. Annealing (from the rest pose) starts the robust scale
// at 2 m and shrinks it, so limbs far from their rest direction still pull before outliers are cut.
void KinematicFitter::solve(const float* xyz, int iterations, bool anneal) {
  double lambda = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    const double c = anneal ? std::max(options_.robust_mm, 2000.0 * std::pow(0.8, it)) : options_.robust_mm;
    const double before = cost(xyz, c);
    saved_ = pose_;
    step(xyz, c, lambda);
    if (cost(xyz, c) <= before) {
      lambda = std::max(lambda / 3, 1e-7);
      if (delta_.squaredNorm() < 1e-10) break;
    } else {
      pose_ = saved_;
      lambda *= 10;
      if (lambda > 1e6) break;
    }
  }
  for (auto& L : pose_.local) L = orthonormal(L);
  pose_.forward(body_);
}

int KinematicFitter::see(const float* xyz_mm, const std::uint8_t* observed) {
  int seen = 0;
  for (int m = 0; m < body_.markers(); ++m) {
    seen_[m] = observed[m] && marker_at(xyz_mm, m).allFinite();
    seen += seen_[m];
  }
  return seen;
}

bool KinematicFitter::refine(const float* xyz_mm, const std::uint8_t* observed, float* y, const RefineOptions& options) {
  if (see(xyz_mm, observed) < options_.min_markers) return false;
  tracked_ = pose_;  // assigned, not constructed: no allocation once sized
  const int J = body_.joints();
  for (int j = 0; j < J; ++j) {
    pose_.R[j] = motion::joint_rotation(y + j * motion::kJointValues);
    if (j == 0) pose_.root = motion::joint_position_mm(y);
  }
  for (int j = 0; j < J; ++j) pose_.local[j] = j == 0 ? pose_.R[0] : Mat3(pose_.R[body_.parents[j]].transpose() * pose_.R[j]);
  pose_.forward(body_);
  held_ = pose_.local;
  hold_ = options.hold;
  solve(xyz_mm, options.iterations, false);
  for (int j = 0; j < J; ++j) motion::write_joint_values(pose_.R[j], pose_.p[j], y + j * motion::kJointValues);
  pose_ = tracked_;
  return true;
}

bool KinematicFitter::fit(const float* xyz_mm, const std::uint8_t* observed, float* y) {
  const int seen = see(xyz_mm, observed);
  const bool enough = seen >= options_.min_markers;
  if (enough) {
    const bool fresh = !tracking_;
    if (fresh) start(xyz_mm);
    held_ = pose_.local;
    hold_ = fresh ? 0.0 : options_.hold;  // a fresh start has nothing to hold to
    solve(xyz_mm, fresh ? options_.start_iterations : options_.iterations, fresh);
    // Inliers: markers within three robust scales. Most of them lost means the pose is wrong
    // (a bad start, a jump in the data): the next frame starts afresh.
    double sq = 0;
    int inliers = 0;
    for (int m = 0; m < body_.markers(); ++m) {
      if (!seen_[m]) continue;
      const double r2 = (marker_at(xyz_mm, m) - pose_.marker(body_, m)).squaredNorm();
      if (r2 < 9 * options_.robust_mm * options_.robust_mm) sq += r2, ++inliers;
    }
    rms_mm_ = inliers ? std::sqrt(sq / inliers) : 0;
    tracking_ = 2 * inliers >= seen;
  }
  for (int j = 0; j < body_.joints(); ++j) motion::write_joint_values(pose_.R[j], pose_.p[j], y + j * motion::kJointValues);
  return enough;
}

void refine_take(const KinematicBody& body, const float* xyz_mm, const std::uint8_t* observed, int frames, float* y,
                 const RefineOptions& options) {
  KinematicFitter fitter(body);
  const int M = body.markers(), J = body.joints();
  for (int t = 0; t < frames; ++t)
    fitter.refine(xyz_mm + static_cast<std::size_t>(t) * M * 3, observed + static_cast<std::size_t>(t) * M,
                  y + static_cast<std::size_t>(t) * J * motion::kJointValues, options);
}

std::vector<float> fit_take(const KinematicBody& template_body, const float* xyz_mm, const std::uint8_t* observed, int frames,
                            double rate_hz, double calibration_s, FitOptions options) {
  const int M = template_body.markers(), J = template_body.joints();
  const int stretch = std::clamp(static_cast<int>(std::lround(calibration_s * rate_hz)), 1, std::max(frames, 1));
  KinematicFitter fitter(frames > 0 && calibration_s > 0 ? calibrate_body(template_body, xyz_mm, observed, stretch, options).body : template_body, options);
  std::vector<float> y(static_cast<std::size_t>(frames) * J * motion::kJointValues);
  for (int t = 0; t < frames; ++t)
    fitter.fit(xyz_mm + static_cast<std::size_t>(t) * M * 3, observed + static_cast<std::size_t>(t) * M,
               y.data() + static_cast<std::size_t>(t) * J * motion::kJointValues);
  return y;
}

}  // namespace usolver::fit
