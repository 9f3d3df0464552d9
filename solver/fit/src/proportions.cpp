#include "usolver/fit/proportions.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "usolver/core/data_dir.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/motion/json_vec3.hpp"

namespace usolver::fit {

namespace {

// The limbs, each a left and right joint whose bone (from the parent) is the limb.
constexpr const char* kLimbs[][2] = {{"ltibia", "rtibia"}, {"lfoot", "rfoot"}, {"lradius", "rradius"}, {"lwrist", "rwrist"}};

int index_of(const std::vector<std::string>& joints, const std::string& name) {
  const auto it = std::find(joints.begin(), joints.end(), name);
  if (it == joints.end()) throw BadInputError("proportions: the profile has no joint " + name);
  return static_cast<int>(it - joints.begin());
}

}  // namespace

std::string default_skeleton_samples_path() { return data_path("profiles/cmu_skeletons.json"); }

SkeletonSamples load_skeleton_samples(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot open the skeletons file");
  SkeletonSamples out;
  try {
    const auto j = nlohmann::json::parse(in);
    out.joints = j.at("joints").get<std::vector<std::string>>();
    for (const auto& s : j.at("skeletons")) {
      SkeletonSample sample;
      sample.subject = s.at("subject").get<std::string>();
      sample.source = s.value("source", "");
      const auto& bones = s.at("bones_mm");
      if (bones.size() != out.joints.size())
        throw BadInputError(path + ": skeleton " + sample.source + " has " + std::to_string(bones.size()) + " bones, expected " +
                            std::to_string(out.joints.size()));
      for (std::size_t b = 0; b < bones.size(); ++b)
        sample.bones_mm.push_back(motion::read_vec3(bones[b], path + ": skeleton " + sample.source + " bone " + out.joints[b]));
      out.samples.push_back(std::move(sample));
    }
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(path + ": not a skeletons file: " + e.what());
  }
  return out;
}

void save_skeleton_samples(const SkeletonSamples& samples, const std::string& source_note, const std::string& path) {
  nlohmann::ordered_json j;
  j["format"] = "usolver-skeletons";
  j["source"] = source_note;
  j["frames"] = "bones_mm: each profile joint's rest position relative to its parent, world axes at rest (X forward, Y left, Z up), mm";
  j["joints"] = samples.joints;
  j["skeletons"] = nlohmann::ordered_json::array();
  for (const SkeletonSample& s : samples.samples) {
    nlohmann::ordered_json bones = nlohmann::ordered_json::array();
    for (const Vec3& b : s.bones_mm)
      bones.push_back({std::round(b.x() * 100) / 100, std::round(b.y() * 100) / 100, std::round(b.z() * 100) / 100});
    j["skeletons"].push_back({{"subject", s.subject}, {"source", s.source}, {"bones_mm", bones}});
  }
  std::ofstream out(path);
  if (!out) throw BadInputError(path + ": cannot write the skeletons file");
  out << j.dump(1) << "\n";
}

ProportionModel learn_proportions(const SkeletonSamples& samples, const std::string& exclude_subject, double ridge_mm2) {
  ProportionModel model;
  for (const auto& limb : kLimbs) model.limbs.emplace_back(index_of(samples.joints, limb[0]), index_of(samples.joints, limb[1]));
  const int J = static_cast<int>(samples.joints.size()), P = static_cast<int>(model.limbs.size());
  std::vector<const SkeletonSample*> kept;
  for (const SkeletonSample& s : samples.samples)
    if (s.subject != exclude_subject) kept.push_back(&s);
  const int N = static_cast<int>(kept.size());
  if (N < P + 2)
    throw BadInputError("proportions: " + std::to_string(N) + " skeletons to learn from, at least " + std::to_string(P + 2) + " needed");
  model.samples = N;
  model.mean_lengths_mm = Eigen::VectorXd::Zero(P);
  std::vector<Eigen::VectorXd> lengths;
  for (const SkeletonSample* s : kept) lengths.push_back(limb_lengths_mm(model, s->bones_mm)), model.mean_lengths_mm += lengths.back() / N;
  Eigen::MatrixXd X(N, P + 1);
  for (int n = 0; n < N; ++n) X(n, 0) = 1, X.row(n).tail(P) = (lengths[n] - model.mean_lengths_mm).transpose();
  Eigen::MatrixXd XtX = X.transpose() * X;
  XtX.diagonal().tail(P).array() += ridge_mm2 * N;
  const Eigen::LDLT<Eigen::MatrixXd> solve(XtX);
  model.coefficients.assign(J, Eigen::MatrixXd::Zero(3, P + 1));
  for (int j = 1; j < J; ++j) {
    Eigen::MatrixXd Y(N, 3);
    for (int n = 0; n < N; ++n) Y.row(n) = kept[n]->bones_mm[j].transpose();
    model.coefficients[j] = solve.solve(X.transpose() * Y).transpose();
  }
  return model;
}

Eigen::VectorXd limb_lengths_mm(const ProportionModel& model, const std::vector<Vec3>& bones_mm) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(model.limbs.size()));
  for (std::size_t k = 0; k < model.limbs.size(); ++k)
    out[static_cast<Eigen::Index>(k)] = 0.5 * (bones_mm.at(model.limbs[k].first).norm() + bones_mm.at(model.limbs[k].second).norm());
  return out;
}

std::vector<Vec3> predict_bones(const ProportionModel& model, const Eigen::VectorXd& limb_lengths) {
  const Eigen::Index P = static_cast<Eigen::Index>(model.limbs.size());
  Eigen::VectorXd x(P + 1);
  x[0] = 1;
  x.tail(P) = limb_lengths - model.mean_lengths_mm;
  std::vector<Vec3> bones(model.coefficients.size(), Vec3::Zero());
  for (std::size_t j = 1; j < bones.size(); ++j) bones[j] = model.coefficients[j] * x;
  return bones;
}

Eigen::VectorXd limb_lengths_of_poses(const ProportionModel& model, const std::vector<int>& parents, const float* poses, int frames) {
  const std::size_t J = parents.size(), V = motion::kJointValues;
  auto at = [&](int f, int j) {
    const float* p = poses + (static_cast<std::size_t>(f) * J + static_cast<std::size_t>(j)) * V + 6;
    return Vec3(p[0], p[1], p[2]);
  };
  Eigen::VectorXd out(static_cast<Eigen::Index>(model.limbs.size()));
  std::vector<double> d;
  for (std::size_t k = 0; k < model.limbs.size(); ++k) {
    d.clear();
    for (int f = 0; f < frames; ++f) {
      double sum = 0;
      int n = 0;
      for (int j : {model.limbs[k].first, model.limbs[k].second}) {
        const Vec3 a = at(f, j), b = at(f, parents.at(static_cast<std::size_t>(j)));
        if (a.allFinite() && b.allFinite()) sum += (a - b).norm(), ++n;
      }
      if (n == 2) d.push_back(sum / 2);
    }
    if (d.empty()) {
      out[static_cast<Eigen::Index>(k)] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    out[static_cast<Eigen::Index>(k)] = d[d.size() / 2];
  }
  return out;
}

}  // namespace usolver::fit
