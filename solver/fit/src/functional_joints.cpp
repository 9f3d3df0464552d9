#include "usolver/fit/functional_joints.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "usolver/fit/detail/body_pose.hpp"

namespace usolver::fit {

namespace {

const Vec3 kNaN = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());

// A point rigid with a segment: one of its markers, or a joint centre already found.
struct Point {
  Vec3 rest;                         // where the template has it, mm, rest pose
  int marker = -1;                   // or
  const std::vector<Vec3>* centre = nullptr;
};

struct Frame {
  Mat3 R;
  Vec3 t;  // world = R rest + t
};

class Stretch {
 public:
  Stretch(const KinematicBody& body, const float* xyz, const std::uint8_t* observed, int frames)
      : body_(body), xyz_(xyz), observed_(observed), frames_(frames) {}
  bool seen(const Point& p, int f, Vec3& x) const {
    if (p.centre) {
      x = (*p.centre)[f];
      return x.allFinite();
    }
    const std::size_t i = static_cast<std::size_t>(f) * body_.markers() + p.marker;
    x = {xyz_[3 * i], xyz_[3 * i + 1], xyz_[3 * i + 2]};
    return observed_[i] && x.allFinite();
  }
  // The segment's pose in frame f from its points (Kabsch onto `shape`, one position per point),
  // when three or more are seen and spread out (not in a line).
  bool frame(const std::vector<Point>& points, const std::vector<Vec3>& shape, int f, Frame& out) const {
    std::vector<Vec3> from, to;
    Vec3 x;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (seen(points[i], f, x)) from.push_back(shape[i]), to.push_back(x);
    return align(from, to, out);
  }
  // The segment's own shape, as this take's markers have it (a template's differs, and would
  // turn the frame each time another subset of its points is seen): the points in the first
  // frame that sees them all, then their mean in the frames that frame gives. False: no frame
  // sees them all.
  bool shape_of(const std::vector<Point>& points, std::vector<Vec3>& shape) const {
    Vec3 x;
    int first = 0;
    for (; first < frames_; ++first) {
      bool all = true;
      for (const Point& p : points) all = all && seen(p, first, x);
      if (all) break;
    }
    if (first == frames_) return false;
    shape.clear();
    for (const Point& p : points) seen(p, first, x), shape.push_back(x);
    std::vector<Vec3> sum(points.size(), Vec3::Zero());
    std::vector<int> n(points.size(), 0);
    Frame pose;
    for (int f = 0; f < frames_; ++f) {
      if (!frame(points, shape, f, pose)) continue;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (seen(points[i], f, x)) sum[i] += pose.R.transpose() * (x - pose.t), ++n[i];
    }
    for (std::size_t i = 0; i < points.size(); ++i)
      if (n[i] > 0) shape[i] = sum[i] / n[i];
    return true;
  }
  // The rigid motion taking `from` onto `to` (least squares), for three or more points not in a line.
  static bool align(const std::vector<Vec3>& from, const std::vector<Vec3>& to, Frame& out) {
    const int n = static_cast<int>(from.size());
    if (n < 3) return false;
    Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
    for (int i = 0; i < n; ++i) ca += from[i], cb += to[i];
    ca /= n, cb /= n;
    Mat3 aa = Mat3::Zero(), ba = Mat3::Zero();
    for (int i = 0; i < n; ++i) aa += (from[i] - ca) * (from[i] - ca).transpose(), ba += (to[i] - cb) * (from[i] - ca).transpose();
    Eigen::JacobiSVD<Mat3> spread(aa);
    if (std::sqrt(spread.singularValues()(1) / n) < 10.0) return false;  // mm: the points lie in a line
    Eigen::JacobiSVD<Mat3> svd(ba, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 D = Mat3::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
    out.R = svd.matrixU() * D * svd.matrixV().transpose();
    out.t = cb - out.R * ca;
    return true;
  }

 private:
  const KinematicBody& body_;
  const float* xyz_;
  const std::uint8_t* observed_;
  int frames_;
};

// Robust sphere fit with a common centre c (rest coordinates of the parent's frame) and a radius
// per child point: variable projection over the radii, Gauss-Newton over c, a Gaussian prior
// of prior_mm around c0 deciding what the motion does not.
struct SphereFit {
  Vec3 c;
  double rms_mm = 0;
  int pinned_axes = 0;
};

SphereFit fit_sphere(const std::vector<std::vector<Vec3>>& y, const Vec3& c0, const FunctionalJointOptions& o) {
  SphereFit out{c0};
  std::size_t samples = 0;
  for (const auto& yi : y) samples += yi.size();
  if (samples == 0) return out;
  // Frames are not independent draws (skin moves slowly): the data counts as at most 100 of them.
  const double scale = std::min(1.0, 100.0 / static_cast<double>(samples)) / (o.noise_mm * o.noise_mm);
  const double prior = 1.0 / (o.prior_mm * o.prior_mm);
  Mat3 A = Mat3::Zero();
  std::vector<double> d, w;
  for (int it = 0; it < 25; ++it) {
    A.setZero();
    Vec3 g = prior * (out.c - c0);
    double sq = 0, n = 0;
    for (const auto& yi : y) {
      if (yi.empty()) continue;
      // The radius is the robustly weighted mean distance (from the median on): a swapped
      // marker's frames do not move it.
      d.resize(yi.size());
      for (std::size_t k = 0; k < yi.size(); ++k) d[k] = (yi[k] - out.c).norm();
      std::vector<double> sorted = d;
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
      double r = sorted[sorted.size() / 2], wsum = 0, rsum = 0;
      Vec3 u_mean = Vec3::Zero();
      w.resize(yi.size());
      for (std::size_t k = 0; k < yi.size(); ++k) {
        w[k] = detail::robust_weight((d[k] - r) * (d[k] - r), o.robust_mm);
        wsum += w[k], rsum += w[k] * d[k], u_mean += w[k] * (yi[k] - out.c) / std::max(d[k], 1e-9);
      }
      r = rsum / wsum, u_mean /= wsum;
      for (std::size_t k = 0; k < yi.size(); ++k) {
        const Vec3& p = yi[k];
        const double e = d[k] - r;
        const Vec3 J = -(p - out.c) / std::max(d[k], 1e-9) + u_mean;
        const double weight = scale * detail::robust_weight(e * e, o.robust_mm);
        A += weight * J * J.transpose();
        g += weight * J * e;
        if (std::abs(e) < 3 * o.robust_mm) sq += e * e, ++n;  // the inliers' scatter
      }
    }
    out.rms_mm = n > 0 ? std::sqrt(sq / n) : 0;
    const Vec3 step = (A + prior * Mat3::Identity()).ldlt().solve(-g);
    out.c += step;
    if (step.norm() < 1e-3) break;
  }
  // An axis is pinned when the motion narrows it to a third of the prior or less.
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(A);
  for (int k = 0; k < 3; ++k) out.pinned_axes += eig.eigenvalues()(k) >= 8 * prior;
  return out;
}

}  // namespace

std::vector<FunctionalJoint> functional_joints(const KinematicBody& body, const float* xyz_mm, const std::uint8_t* observed,
                                               int frames, const FunctionalJointOptions& options) {
  const int J = body.joints(), M = body.markers();
  std::vector<Vec3> joint_rest(J, Vec3::Zero());
  for (int j = 0; j < J; ++j) joint_rest[j] = (body.parents[j] < 0 ? Vec3::Zero() : joint_rest[body.parents[j]]) + body.bone_mm[j];
  std::vector<std::vector<int>> own(J);
  for (int m = 0; m < M; ++m) own[body.marker_joint[m]].push_back(m);
  const Stretch s(body, xyz_mm, observed, frames);
  auto marker_point = [&](int m) { return Point{joint_rest[body.marker_joint[m]] + body.marker_mm[m], m, nullptr}; };

  std::vector<FunctionalJoint> found;
  found.reserve(J);  // the points below keep pointers into it
  std::vector<int> found_at(J, -1);
  auto points_of = [&](int segment) {
    std::vector<Point> p;
    for (int m : own[segment]) p.push_back(marker_point(m));
    if (found_at[segment] >= 0) p.push_back({joint_rest[segment], -1, &found[found_at[segment]].world_mm});
    return p;
  };
  const int stride = std::max(1, frames / std::max(1, options.max_frames));
  for (int j = 1; j < J; ++j) {
    if (own[j].empty()) continue;
    FunctionalJoint fj;
    fj.joint = j;
    fj.world_mm.assign(frames, kNaN);
    // Two markers straddling the joint: their midpoint, moved along their axis as the template has it.
    if (own[j].size() == 2) {
      const Point a = marker_point(own[j][0]), b = marker_point(own[j][1]);
      const Vec3 axis = (b.rest - a.rest).normalized();
      const Vec3 offset = joint_rest[j] - (a.rest + b.rest) / 2;
      if (offset.norm() <= options.pair_within_mm) {
        const double along = offset.dot(axis);
        Vec3 xa, xb;
        for (int f = 0; f < frames; ++f)
          if (s.seen(a, f, xa) && s.seen(b, f, xb)) fj.world_mm[f] = (xa + xb) / 2 + along * (xb - xa).normalized(), ++fj.frames;
        fj.method = "pair";
        fj.pinned_axes = 3;
        if (fj.frames > 0) found_at[j] = static_cast<int>(found.size()), found.push_back(std::move(fj));
        continue;
      }
    }
    // The parent segment's frame; a parent the take cannot place (too few points, no centre of
    // its own: a clavicle with one marker) is looked through to the grandparent.
    int segment = body.parents[j];
    std::vector<Point> frame_points = points_of(segment);
    if (frame_points.size() < 3 && found_at[segment] < 0 && body.parents[segment] >= 0) {
      segment = body.parents[segment];
      frame_points = points_of(segment);
    }
    std::vector<Vec3> shape, rest;
    if (frame_points.size() < 3 || !s.shape_of(frame_points, shape)) continue;
    // The template's joint in the coordinates of that shape.
    for (const Point& p : frame_points) rest.push_back(p.rest);
    Frame to_shape;
    if (!Stretch::align(rest, shape, to_shape)) continue;
    const Vec3 c0 = to_shape.R * joint_rest[j] + to_shape.t;
    // The markers that turn about the joint: its own; one alone (a forearm's) is joined by those
    // of the segments below it, down to one that has two of its own (the wrist's).
    std::vector<int> child = own[j];
    for (int c = j; child.size() < 2;) {
      int next = -1;
      for (int k = c + 1; k < J; ++k)
        if (body.parents[k] == c) next = next < 0 ? k : -2;
      if (next < 0) break;  // no child, or more than one
      child.insert(child.end(), own[next].begin(), own[next].end());
      if (own[next].size() >= 2) break;
      c = next;
    }
    std::vector<std::vector<Vec3>> y(child.size());
    std::vector<Frame> poses(frames);
    std::vector<std::uint8_t> posed(frames, 0);
    for (int f = 0; f < frames; ++f) {
      if (!s.frame(frame_points, shape, f, poses[f])) continue;
      posed[f] = 1;
      if (f % stride) continue;
      Vec3 x;
      bool used = false;
      for (std::size_t i = 0; i < child.size(); ++i)
        if (s.seen(marker_point(child[i]), f, x)) y[i].push_back(poses[f].R.transpose() * (x - poses[f].t)), used = true;
      fj.frames += used;
    }
    const SphereFit fit = fit_sphere(y, c0, options);
    // Too few axes pinned: the template's own place, nothing to add. Markers far off their
    // spheres: they do not turn about one point (a clavicle's, swung by the arm below).
    if (fit.pinned_axes < 2 || fit.rms_mm > options.max_rms_mm) continue;
    fj.method = "sphere";
    fj.rms_mm = fit.rms_mm;
    fj.pinned_axes = fit.pinned_axes;
    for (int f = 0; f < frames; ++f)
      if (posed[f]) fj.world_mm[f] = poses[f].R * fit.c + poses[f].t;
    found_at[j] = static_cast<int>(found.size());
    found.push_back(std::move(fj));
  }
  return found;
}

}  // namespace usolver::fit
