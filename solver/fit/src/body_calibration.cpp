#include "usolver/fit/body_calibration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace usolver::fit {

namespace {

using detail::BodyPose;

struct Problem {
  const KinematicBody& templ;
  const float* xyz;
  const std::uint8_t* observed;
  std::vector<int> frames;  // the picked frames
  double robust_mm, data_weight;
  std::vector<Mat3> bone_prior;      // inverse covariance of b_j - template b_j
  std::vector<double> marker_weight;  // 1 / sigma^2 of o_m - template o_m

  int nb() const { return 3 * (templ.joints() - 1); }
  int body_parameters() const { return nb() + 3 * templ.markers(); }
  int bone(int j) const { return 3 * (j - 1); }
  int marker(int m) const { return nb() + 3 * m; }
  bool seen(int f, int m, Vec3& x) const {
    const std::size_t i = static_cast<std::size_t>(frames[f]) * templ.markers() + m;
    x = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    return observed[i] && x.allFinite();
  }

  double cost(const KinematicBody& body, const std::vector<BodyPose>& poses) const {
    double sum = 0;
    Vec3 x;
    for (std::size_t f = 0; f < frames.size(); ++f)
      for (int m = 0; m < templ.markers(); ++m)
        if (seen(static_cast<int>(f), m, x))
          sum += data_weight * detail::robust_cost((x - poses[f].marker(body, m)).squaredNorm(), robust_mm);
    for (int j = 1; j < templ.joints(); ++j) {
      const Vec3 d = body.bone_mm[j] - templ.bone_mm[j];
      sum += d.dot(bone_prior[j] * d);
    }
    for (int m = 0; m < templ.markers(); ++m) sum += marker_weight[m] * (body.marker_mm[m] - templ.marker_mm[m]).squaredNorm();
    return sum;
  }
};

// One pass: track the picked frames with `body`, then bundle-adjust poses and body from there.
void refine(Problem& pr, KinematicBody& body, const FitOptions& fit, const CalibrationOptions& options) {
  const KinematicBody& templ = pr.templ;
  const int J = templ.joints(), M = templ.markers(), F = static_cast<int>(pr.frames.size());
  const float* xyz_mm = pr.xyz;
  const std::uint8_t* observed = pr.observed;
  std::vector<BodyPose> poses;
  // Start: the body so far tracks the whole stretch (small steps from frame to frame), and the
  // picked frames keep their poses.
  {
    KinematicFitter fitter(body, fit);
    std::vector<float> y(static_cast<std::size_t>(J) * 9);
    for (int t = 0, next = 0; next < F; ++t) {
      fitter.fit(xyz_mm + static_cast<std::size_t>(t) * M * 3, observed + static_cast<std::size_t>(t) * M, y.data());
      if (t == pr.frames[next]) poses.push_back(fitter.pose()), ++next;
    }
  }

  // Gauss-Newton on the robust cost with the poses eliminated frame by frame (Schur complement).
  const int np = detail::pose_parameters(J), nB = pr.body_parameters();
  const auto chains = detail::ancestor_chains(templ.parents);
  std::vector<Eigen::MatrixXd> U(F, Eigen::MatrixXd(np, np)), W(F, Eigen::MatrixXd(np, nB));
  std::vector<Eigen::VectorXd> gp(F, Eigen::VectorXd(np));
  Eigen::MatrixXd V(nB, nB), S(nB, nB);
  Eigen::VectorXd gb(nB), rhs(nB);
  std::vector<std::pair<int, Mat3>> jp, jb;  // (column, d q / d parameter) of one marker
  double lambda = 1e-3;
  for (int it = 0; it < options.iterations; ++it) {
    // The robust scale starts wide and shrinks: a template body can be off by more than it, and
    // markers it cut at the start would never pull the body right.
    pr.robust_mm = std::max(fit.robust_mm, 300.0 * std::pow(0.6, it));
    double current = pr.cost(body, poses);
    V.setZero();
    gb.setZero();
    for (int f = 0; f < F; ++f) {
      U[f].setZero(), W[f].setZero(), gp[f].setZero();
      Vec3 x;
      for (int m = 0; m < M; ++m) {
        if (!pr.seen(f, m, x)) continue;
        const int Jm = templ.marker_joint[m];
        const Vec3 q = poses[f].marker(body, m), r = x - q;
        const double w = pr.data_weight * detail::robust_weight(r.squaredNorm(), pr.robust_mm);
        jp.clear(), jb.clear();
        jp.emplace_back(0, Mat3::Identity());
        for (int a : chains[Jm]) jp.emplace_back(3 + 3 * a, -detail::skew(q - poses[f].p[a]));
        jb.emplace_back(pr.marker(m), poses[f].R[Jm]);
        for (int a : chains[Jm])
          if (a > 0) jb.emplace_back(pr.bone(a), poses[f].R[templ.parents[a]]);
        for (const auto& [ci, Ci] : jp) {
          gp[f].segment<3>(ci) += w * Ci.transpose() * r;
          for (const auto& [ck, Ck] : jp) U[f].block<3, 3>(ci, ck) += w * Ci.transpose() * Ck;
          for (const auto& [ck, Ck] : jb) W[f].block<3, 3>(ci, ck) += w * Ci.transpose() * Ck;
        }
        for (const auto& [ci, Ci] : jb) {
          gb.segment<3>(ci) += w * Ci.transpose() * r;
          for (const auto& [ck, Ck] : jb) V.block<3, 3>(ci, ck) += w * Ci.transpose() * Ck;
        }
      }
    }
    for (int j = 1; j < J; ++j) {
      V.block<3, 3>(pr.bone(j), pr.bone(j)) += pr.bone_prior[j];
      gb.segment<3>(pr.bone(j)) -= pr.bone_prior[j] * (body.bone_mm[j] - templ.bone_mm[j]);
    }
    for (int m = 0; m < M; ++m) {
      V.block<3, 3>(pr.marker(m), pr.marker(m)).diagonal().array() += pr.marker_weight[m];
      gb.segment<3>(pr.marker(m)) -= pr.marker_weight[m] * (body.marker_mm[m] - templ.marker_mm[m]);
    }
    // Try steps with growing damping until one lowers the cost.
    for (; lambda < 1e6; lambda *= 10) {
      S = V;
      S.diagonal() += lambda * V.diagonal();
      rhs = gb;
      std::vector<Eigen::LDLT<Eigen::MatrixXd>> Ui(F);
      for (int f = 0; f < F; ++f) {
        Eigen::MatrixXd Uf = U[f];
        Uf.diagonal() += lambda * U[f].diagonal() + Eigen::VectorXd::Constant(np, 1e-6);
        Ui[f].compute(Uf);
        const Eigen::MatrixXd UiW = Ui[f].solve(W[f]);
        S.noalias() -= W[f].transpose() * UiW;
        rhs.noalias() -= UiW.transpose() * gp[f];
      }
      const Eigen::VectorXd db = S.ldlt().solve(rhs);
      KinematicBody next = body;
      for (int j = 1; j < J; ++j) next.bone_mm[j] += db.segment<3>(pr.bone(j));
      for (int m = 0; m < M; ++m) next.marker_mm[m] += db.segment<3>(pr.marker(m));
      std::vector<BodyPose> moved = poses;
      for (int f = 0; f < F; ++f) {
        const Eigen::VectorXd dp = Ui[f].solve(gp[f] - W[f] * db);
        moved[f].apply(next, dp.data());
      }
      const double c = pr.cost(next, moved);
      if (c < current) {
        body = std::move(next), poses = std::move(moved), current = c;
        lambda = std::max(lambda / 10, 1e-7);
        break;
      }
    }
  }
}

}  // namespace

KinematicBody calibrate_body(const KinematicBody& templ, const float* xyz_mm, const std::uint8_t* observed, int frames,
                             const FitOptions& fit, const CalibrationOptions& options) {
  const int J = templ.joints(), M = templ.markers();
  Problem pr{templ, xyz_mm, observed, {}, fit.robust_mm, 1.0 / (options.residual_mm * options.residual_mm), {}, {}};
  std::vector<int> usable;
  for (int t = 0; t < frames; ++t) {
    int seen = 0;
    for (int m = 0; m < M; ++m) seen += observed[static_cast<std::size_t>(t) * M + m] != 0;
    if (seen >= fit.min_markers) usable.push_back(t);
  }
  const int F = std::min<int>(options.max_frames, static_cast<int>(usable.size()));
  for (int i = 0; i < F; ++i) pr.frames.push_back(usable[static_cast<std::size_t>(i) * usable.size() / F]);
  if (F == 0) return templ;
  // A bone may change its length freely but its direction hardly: the direction is the rest
  // pose's convention, which markers cannot tell (turning a joint's frame and its children's
  // offsets together moves no marker), so leaving it free would only blur the rotations.
  pr.bone_prior.assign(J, Mat3::Zero());
  for (int j = 1; j < J; ++j) {
    const double length = templ.bone_mm[j].norm(), along = options.bone_sigma * length + 10.0;
    const Vec3 u = length > 1e-6 ? Vec3(templ.bone_mm[j] / length) : Vec3::Zero();
    pr.bone_prior[j] = u * u.transpose() / (along * along) +
                       (Mat3::Identity() - u * u.transpose()) / (options.bone_across_mm * options.bone_across_mm);
  }
  for (int m = 0; m < M; ++m) {
    const double s = std::max(m < static_cast<int>(templ.marker_sigma_mm.size()) ? templ.marker_sigma_mm[m] : 20.0, 5.0);
    pr.marker_weight.push_back(1 / (s * s));
  }

  KinematicBody body = templ;
  for (int pass = 0; pass < options.passes; ++pass) refine(pr, body, fit, options);
  return body;
}

}  // namespace usolver::fit
