#include "usolver/fit/body_calibration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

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
  std::vector<Vec3> marker_weight;  // per axis, 1 / sigma^2 of o_m - template o_m
  int real_markers;     // markers from here on are guides (calibrate_body), weighed by guide_weight
  double guide_weight;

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
          sum += data_weight * (m >= real_markers ? guide_weight : 1.0) * detail::robust_cost((x - poses[f].marker(body, m)).squaredNorm(), robust_mm);
    for (int j = 1; j < templ.joints(); ++j) {
      const Vec3 d = body.bone_mm[j] - templ.bone_mm[j];
      sum += d.dot(bone_prior[j] * d);
    }
    for (int m = 0; m < templ.markers(); ++m)
      sum += (marker_weight[m].array() * (body.marker_mm[m] - templ.marker_mm[m]).array().square()).sum();
    return sum;
  }
};

// The robust problem linearised at (body, poses): per frame the pose block U, the pose-body
// block W and the pose gradient; the body block V and gradient gb, priors included.
struct Normal {
  std::vector<Eigen::MatrixXd> U, W;
  std::vector<Eigen::VectorXd> gp;
  Eigen::MatrixXd V;
  Eigen::VectorXd gb;
};

void linearize(const Problem& pr, const KinematicBody& body, const std::vector<BodyPose>& poses,
               const std::vector<std::vector<int>>& chains, Normal& n) {
  const KinematicBody& templ = pr.templ;
  const int J = templ.joints(), M = templ.markers(), F = static_cast<int>(pr.frames.size());
  const int np = detail::pose_parameters(J), nB = pr.body_parameters();
  n.U.assign(F, Eigen::MatrixXd::Zero(np, np));
  n.W.assign(F, Eigen::MatrixXd::Zero(np, nB));
  n.gp.assign(F, Eigen::VectorXd::Zero(np));
  n.V.setZero(nB, nB);
  n.gb.setZero(nB);
  std::vector<std::pair<int, Mat3>> jp, jb;  // (column, d q / d parameter) of one marker
  for (int f = 0; f < F; ++f) {
    Vec3 x;
    for (int m = 0; m < M; ++m) {
      if (!pr.seen(f, m, x)) continue;
      const int Jm = templ.marker_joint[m];
      const Vec3 q = poses[f].marker(body, m), r = x - q;
      const double w = pr.data_weight * (m >= pr.real_markers ? pr.guide_weight : 1.0) * detail::robust_weight(r.squaredNorm(), pr.robust_mm);
      jp.clear(), jb.clear();
      jp.emplace_back(0, Mat3::Identity());
      for (int a : chains[Jm]) jp.emplace_back(3 + 3 * a, -detail::skew(q - poses[f].p[a]));
      jb.emplace_back(pr.marker(m), poses[f].R[Jm]);
      for (int a : chains[Jm])
        if (a > 0) jb.emplace_back(pr.bone(a), poses[f].R[templ.parents[a]]);
      for (const auto& [ci, Ci] : jp) {
        n.gp[f].segment<3>(ci) += w * Ci.transpose() * r;
        for (const auto& [ck, Ck] : jp) n.U[f].block<3, 3>(ci, ck) += w * Ci.transpose() * Ck;
        for (const auto& [ck, Ck] : jb) n.W[f].block<3, 3>(ci, ck) += w * Ci.transpose() * Ck;
      }
      for (const auto& [ci, Ci] : jb) {
        n.gb.segment<3>(ci) += w * Ci.transpose() * r;
        for (const auto& [ck, Ck] : jb) n.V.block<3, 3>(ci, ck) += w * Ci.transpose() * Ck;
      }
    }
  }
  for (int j = 1; j < J; ++j) {
    n.V.block<3, 3>(pr.bone(j), pr.bone(j)) += pr.bone_prior[j];
    n.gb.segment<3>(pr.bone(j)) -= pr.bone_prior[j] * (body.bone_mm[j] - templ.bone_mm[j]);
  }
  for (int m = 0; m < M; ++m) {
    n.V.block<3, 3>(pr.marker(m), pr.marker(m)).diagonal() += pr.marker_weight[m];
    n.gb.segment<3>(pr.marker(m)) -= pr.marker_weight[m].cwiseProduct(body.marker_mm[m] - templ.marker_mm[m]);
  }
}

// The body block with the poses eliminated (Schur complement), damped by lambda; rhs its gradient.
Eigen::MatrixXd reduced(const Normal& n, double lambda, Eigen::VectorXd* rhs, std::vector<Eigen::LDLT<Eigen::MatrixXd>>* Ui) {
  const int F = static_cast<int>(n.U.size());
  Eigen::MatrixXd S = n.V;
  S.diagonal() += lambda * n.V.diagonal();
  if (rhs) *rhs = n.gb;
  if (Ui) Ui->assign(F, {});
  for (int f = 0; f < F; ++f) {
    Eigen::MatrixXd Uf = n.U[f];
    Uf.diagonal() += lambda * n.U[f].diagonal() + Eigen::VectorXd::Constant(Uf.rows(), 1e-6);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(Uf);
    const Eigen::MatrixXd UiW = ldlt.solve(n.W[f]);
    S.noalias() -= n.W[f].transpose() * UiW;
    if (rhs) rhs->noalias() -= UiW.transpose() * n.gp[f];
    if (Ui) (*Ui)[f] = std::move(ldlt);
  }
  return S;
}

// Tracks frames 0..until-1 with `body` (small steps from frame to frame) and returns the poses of
// pr.frames (sorted); `descriptor`, when given, gets every fitted frame's local rotations, and
// `every`, when given, every frame's pose (root and local rotations, whatever the frame's fit).
std::vector<BodyPose> track(const Problem& pr, const KinematicBody& body, const FitOptions& fit, int until,
                            std::vector<std::vector<float>>* descriptor = nullptr, std::vector<BodyPose>* every = nullptr) {
  const int J = pr.templ.joints(), M = pr.templ.markers();
  KinematicFitter fitter(body, fit);
  std::vector<float> y(static_cast<std::size_t>(J) * 9);
  std::vector<BodyPose> poses;
  for (int t = 0, next = 0; t < until; ++t) {
    const bool ok = fitter.fit(pr.xyz + static_cast<std::size_t>(t) * M * 3, pr.observed + static_cast<std::size_t>(t) * M, y.data());
    if (next < static_cast<int>(pr.frames.size()) && t == pr.frames[next]) poses.push_back(fitter.pose()), ++next;
    if (every) {
      every->emplace_back(0);  // root and local rotations only: forward() when picked
      every->back().root = fitter.pose().root;
      every->back().local = fitter.pose().local;
    }
    if (descriptor) {
      auto& d = (*descriptor)[t];
      d.clear();
      if (!ok) continue;
      for (int j = 1; j < J; ++j)
        for (int k = 0; k < 9; ++k) d.push_back(static_cast<float>(fitter.pose().local[j](k % 3, k / 3)));
    }
  }
  return poses;
}

// One pass: the picked frames' poses with `body` (`tracked`, or tracked here when empty), then
// bundle-adjust poses and body from there.
std::vector<BodyPose> refine(Problem& pr, KinematicBody& body, const FitOptions& fit, const CalibrationOptions& options,
                             std::vector<BodyPose> tracked) {
  const KinematicBody& templ = pr.templ;
  const int J = templ.joints(), M = templ.markers(), F = static_cast<int>(pr.frames.size());
  std::vector<BodyPose> poses = tracked.empty() ? track(pr, body, fit, pr.frames.back() + 1) : std::move(tracked);
  const auto chains = detail::ancestor_chains(templ.parents);
  Normal n;
  Eigen::VectorXd rhs;
  std::vector<Eigen::LDLT<Eigen::MatrixXd>> Ui;
  double lambda = 1e-3;
  for (int it = 0; it < options.iterations; ++it) {
    // The robust scale starts wide and shrinks: a template body can be off by more than it, and
    // markers it cut at the start would never pull the body right.
    pr.robust_mm = std::max(fit.robust_mm, 300.0 * std::pow(0.6, it));
    double current = pr.cost(body, poses);
    linearize(pr, body, poses, chains, n);
    // Try steps with growing damping until one lowers the cost.
    for (; lambda < 1e6; lambda *= 10) {
      const Eigen::MatrixXd S = reduced(n, lambda, &rhs, &Ui);
      const Eigen::VectorXd db = S.ldlt().solve(rhs);
      KinematicBody next = body;
      for (int j = 1; j < J; ++j) next.bone_mm[j] += db.segment<3>(pr.bone(j));
      for (int m = 0; m < M; ++m) next.marker_mm[m] += db.segment<3>(pr.marker(m));
      std::vector<BodyPose> moved = poses;
      for (int f = 0; f < F; ++f) {
        const Eigen::VectorXd dp = Ui[f].solve(n.gp[f] - n.W[f] * db);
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
  return poses;
}

// Greedy farthest-point picks over the template's track: each next frame is the one whose pose
// differs most from every frame picked so far. Frames that see fewer than three quarters of the
// best frame's markers are used only when too few others are left. `poses` gets the picked
// frames' poses in that track (the stretch is tracked once).
std::vector<int> pick_varied_frames(const Problem& pr, const FitOptions& fit, int stretch, int count, std::vector<BodyPose>& poses) {
  const int M = pr.templ.markers();
  std::vector<std::vector<float>> d(static_cast<std::size_t>(stretch));
  std::vector<BodyPose> every;
  every.reserve(static_cast<std::size_t>(stretch));
  track(pr, pr.templ, fit, stretch, &d, &every);
  std::vector<int> seen(stretch, 0);
  int best_seen = 0;
  for (int t = 0; t < stretch; ++t) {
    for (int m = 0; m < M; ++m) seen[t] += pr.observed[static_cast<std::size_t>(t) * M + m] != 0;
    if (!d[t].empty()) best_seen = std::max(best_seen, seen[t]);
  }
  std::vector<int> candidates;
  for (int need : {(3 * best_seen + 3) / 4, fit.min_markers}) {
    candidates.clear();
    for (int t = 0; t < stretch; ++t)
      if (!d[t].empty() && seen[t] >= need) candidates.push_back(t);
    if (static_cast<int>(candidates.size()) >= count) break;
  }
  if (candidates.empty()) return {};
  std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
  std::vector<int> picked;
  std::size_t next = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (seen[candidates[i]] > seen[candidates[next]]) next = i;
  while (static_cast<int>(picked.size()) < std::min<int>(count, static_cast<int>(candidates.size()))) {
    picked.push_back(candidates[next]);
    const auto& a = d[candidates[next]];
    std::size_t far = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto& b = d[candidates[i]];
      double sq = 0;
      for (std::size_t k = 0; k < a.size(); ++k) sq += (a[k] - b[k]) * (a[k] - b[k]);
      nearest[i] = std::min(nearest[i], sq);
      if (nearest[i] > nearest[far]) far = i;
    }
    if (nearest[far] <= 0) break;  // every candidate is a pose already picked
    next = far;
  }
  std::sort(picked.begin(), picked.end());
  poses.clear();
  for (int t : picked) {
    poses.push_back(std::move(every[t]));
    poses.back().R.resize(poses.back().local.size()), poses.back().p.resize(poses.back().local.size());
    poses.back().forward(pr.templ);
  }
  return picked;
}

// calibrate_body on a template whose markers from `real` on are guides: offset 0, held there.
BodyCalibration calibrate(const KinematicBody& templ, const float* xyz_mm, const std::uint8_t* observed, int frames,
                          const FitOptions& fit, const CalibrationOptions& options, int real) {
  const int J = templ.joints(), M = templ.markers();
  Problem pr{templ, xyz_mm, observed, {}, fit.robust_mm, 1.0 / (options.residual_mm * options.residual_mm), {}, {}, real, options.guide_weight};
  BodyCalibration out;
  out.body = templ;
  out.residuals.assign(M, {});
  out.markers.assign(M, {});
  out.bones.assign(J, {});
  std::vector<BodyPose> tracked;
  pr.frames = pick_varied_frames(pr, fit, frames, options.max_frames, tracked);
  out.frames = pr.frames;
  if (pr.frames.empty()) return out;
  // A bone may change its length freely but its direction hardly: the direction is the rest
  // pose's convention, which markers cannot tell (turning a joint's frame and its children's
  // offsets together moves no marker), so leaving it free would only blur the rotations.
  pr.bone_prior.assign(J, Mat3::Zero());
  std::vector<Vec3> bone_sigma(J, Vec3::Zero());
  for (int j = 1; j < J; ++j) {
    const double length = templ.bone_mm[j].norm();
    const double along = options.fixed_bones ? 1e-3 : options.bone_sigma * length + 10.0;
    const double across = options.fixed_bones ? 1e-3 : options.bone_across_mm;
    const Vec3 u = length > 1e-6 ? Vec3(templ.bone_mm[j] / length) : Vec3::Zero();
    pr.bone_prior[j] = u * u.transpose() / (along * along) + (Mat3::Identity() - u * u.transpose()) / (across * across);
    bone_sigma[j] = Vec3(along, across, across);
  }
  std::vector<Vec3> marker_sigma;
  for (int m = 0; m < M; ++m) {
    marker_sigma.push_back(m >= real ? Vec3::Constant(1e-3)
                                     : Vec3((m < static_cast<int>(templ.marker_sigma_mm.size()) ? templ.marker_sigma_mm[m] : Vec3::Constant(20))
                                                .cwiseMax(5.0)));
    pr.marker_weight.push_back(marker_sigma.back().array().square().inverse().matrix());
  }

  std::vector<BodyPose> poses;
  for (int pass = 0; pass < options.passes; ++pass) poses = refine(pr, out.body, fit, options, pass == 0 ? std::move(tracked) : std::vector<BodyPose>{});

  // Residuals, and the posterior of the body parameters: the inverse of the reduced normal matrix.
  double sq = 0;
  int n = 0;
  Vec3 x;
  std::vector<double> distances;
  for (int m = 0; m < M; ++m) {
    double msq = 0;
    distances.clear();
    for (std::size_t f = 0; f < pr.frames.size(); ++f)
      if (pr.seen(static_cast<int>(f), m, x)) {
        distances.push_back((x - poses[f].marker(out.body, m)).norm());
        msq += distances.back() * distances.back(), ++out.residuals[m].frames;
      }
    out.residuals[m].rms_mm = out.residuals[m].frames ? std::sqrt(msq / out.residuals[m].frames) : 0;
    if (!distances.empty()) {
      std::nth_element(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2), distances.end());
      out.residuals[m].median_mm = distances[distances.size() / 2];
    }
    if (m < real) sq += msq, n += out.residuals[m].frames;  // the guides are not the markers' residual
  }
  out.rms_mm = n ? std::sqrt(sq / n) : 0;
  Normal normal;
  linearize(pr, out.body, poses, detail::ancestor_chains(templ.parents), normal);
  const Eigen::MatrixXd S = reduced(normal, 0, nullptr, nullptr);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(S.rows(), S.cols());
  const Eigen::MatrixXd C = S.ldlt().solve(I);
  // What the markers alone pin: the same with every prior ten times wider. A bone length the
  // motion does not pin (no joint turned about it) then spreads past its own prior.
  Eigen::MatrixXd S_weak = S;
  for (int j = 1; j < J; ++j) S_weak.block<3, 3>(pr.bone(j), pr.bone(j)) -= 0.99 * pr.bone_prior[j];
  for (int m = 0; m < M; ++m) S_weak.block<3, 3>(pr.marker(m), pr.marker(m)).diagonal() -= 0.99 * pr.marker_weight[m];
  const Eigen::MatrixXd C_weak = S_weak.ldlt().solve(I);
  for (int m = 0; m < M; ++m) {
    const int i = pr.marker(m);
    out.markers[m].prior_sigma_mm = marker_sigma[m];
    for (int k = 0; k < 3; ++k) out.markers[m].posterior_sigma_mm[k] = std::sqrt(std::max(C(i + k, i + k), 0.0));
    out.markers[m].poorly_constrained =
        (out.markers[m].posterior_sigma_mm.array() / marker_sigma[m].array()).mean() > options.poorly_constrained;
  }
  for (int j = 1; j < J; ++j) {
    const Mat3 Cb = C.block<3, 3>(pr.bone(j), pr.bone(j));
    const double length = templ.bone_mm[j].norm();
    const Vec3 u = length > 1e-6 ? Vec3(templ.bone_mm[j] / length) : Vec3::UnitX();
    const double along = std::sqrt(std::max(u.dot(Cb * u), 0.0));
    const double across = std::sqrt(std::max((Cb.trace() - along * along) / 2, 0.0));
    out.bones[j] = {bone_sigma[j], Vec3(along, across, across), false};
    // Only a bone's length is free; its direction is the rest pose's convention, held by the prior.
    const double along_weak = std::sqrt(std::max(u.dot(C_weak.block<3, 3>(pr.bone(j), pr.bone(j)) * u), 0.0));
    out.bones[j].poorly_constrained = along_weak > options.poorly_constrained * bone_sigma[j].x();
  }
  return out;
}

}  // namespace

BodyCalibration calibrate_body(const KinematicBody& templ, const float* xyz_mm, const std::uint8_t* observed, int frames,
                               const FitOptions& fit, const CalibrationOptions& options) {
  if (!options.guide_joints_mm) return calibrate(templ, xyz_mm, observed, frames, fit, options, templ.markers());
  const int J = templ.joints(), M = templ.markers(), W = M + J - 1;
  KinematicBody guided = templ;
  for (int j = 1; j < J; ++j) {
    guided.marker_joint.push_back(j);
    guided.marker_mm.push_back(Vec3::Zero());
    guided.marker_sigma_mm.push_back(Vec3::Zero());  // held: calibrate() gives guides a micrometre
  }
  std::vector<float> xyz(static_cast<std::size_t>(frames) * W * 3);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(frames) * W);
  for (int f = 0; f < frames; ++f) {
    const std::size_t in = static_cast<std::size_t>(f) * M, at = static_cast<std::size_t>(f) * W;
    std::copy_n(xyz_mm + 3 * in, 3 * M, xyz.begin() + 3 * at);
    std::copy_n(observed + in, M, seen.begin() + at);
    for (int j = 1; j < J; ++j) {
      const float* g = options.guide_joints_mm + (static_cast<std::size_t>(f) * J + j) * 3;
      std::copy_n(g, 3, xyz.begin() + 3 * (at + M + j - 1));
      seen[at + M + j - 1] = std::isfinite(g[0]) && std::isfinite(g[1]) && std::isfinite(g[2]);
    }
  }
  BodyCalibration out = calibrate(guided, xyz.data(), seen.data(), frames, fit, options, M);
  out.body.marker_joint.resize(M), out.body.marker_mm.resize(M), out.body.marker_sigma_mm = templ.marker_sigma_mm;
  out.residuals.resize(M), out.markers.resize(M);
  return out;
}

}  // namespace usolver::fit
