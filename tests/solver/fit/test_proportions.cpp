#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>

#include "usolver/core/errors.hpp"
#include "usolver/fit/proportions.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/motion/skeleton_profile.hpp"
#include "usolver/network/shipped_models.hpp"
#include "usolver/network/streaming_model.hpp"
#include "test_paths.hpp"

using namespace usolver;
using fit::Vec3;

namespace {

// The shipped profile's joints with people whose every bone is `base` scaled: by one factor each,
// and their arms by another (so the limbs say two things, not one).
fit::SkeletonSamples scaled_people(const std::vector<Vec3>& base, const std::vector<std::pair<double, double>>& scales) {
  fit::SkeletonSamples out;
  out.joints = motion::load_skeleton_profile(motion::default_skeleton_profile_path()).joints;
  for (std::size_t i = 0; i < scales.size(); ++i) {
    fit::SkeletonSample s{"p" + std::to_string(i), "made", base};
    for (std::size_t j = 0; j < base.size(); ++j) {
      const bool arm = out.joints[j].find("radius") != std::string::npos || out.joints[j].find("wrist") != std::string::npos ||
                       out.joints[j].find("hand") != std::string::npos || out.joints[j].find("humerus") != std::string::npos;
      s.bones_mm[j] = base[j] * scales[i].first * (arm ? scales[i].second : 1.0);
    }
    out.samples.push_back(std::move(s));
  }
  return out;
}

}  // namespace

// People who differ in build (a size and an arm length) are predicted from their limbs alone: a
// person left out comes back bone for bone, the spine and the hands too, which no limb measures.
TEST(Proportions, APersonLeftOutIsPredictedFromTheirLimbs) {
  const fit::SkeletonSamples shipped = fit::load_skeleton_samples(fit::default_skeleton_samples_path());
  const std::vector<Vec3>& base = shipped.samples.front().bones_mm;
  const fit::SkeletonSamples people =
      scaled_people(base, {{0.9, 1.0}, {1.0, 1.05}, {1.1, 0.95}, {0.95, 0.9}, {1.05, 1.1}, {1.0, 0.97}, {0.92, 1.08}});
  for (const fit::SkeletonSample& out : people.samples) {
    const fit::ProportionModel model = fit::learn_proportions(people, out.subject, 0);
    EXPECT_EQ(model.samples, static_cast<int>(people.samples.size()) - 1);
    const std::vector<Vec3> bones = fit::predict_bones(model, fit::limb_lengths_mm(model, out.bones_mm));
    ASSERT_EQ(bones.size(), base.size());
    // Linear in the two factors except where they multiply (the arms): within 2 mm.
    for (std::size_t j = 1; j < bones.size(); ++j) EXPECT_LT((bones[j] - out.bones_mm[j]).norm(), 2.0) << out.subject << " " << people.joints[j];
  }
  // Shrinkage pulls an extreme person toward the others' mean, never past it.
  const fit::ProportionModel shrunk = fit::learn_proportions(people, "p2", 1e6);
  const std::vector<Vec3> bones = fit::predict_bones(shrunk, fit::limb_lengths_mm(shrunk, people.samples[2].bones_mm));
  const std::size_t thigh = 2;  // ltibia: the thigh
  EXPECT_LT(bones[thigh].norm(), people.samples[2].bones_mm[thigh].norm());
}

// The shipped skeletons: every ASF of ../shared (27, 23 people); a leave-one-out prediction lands
// nearer each person's bones than subject 01's scaled to their limbs (usolver-data skeletons
// prints the table: 11.2 against 15.8 mm).
TEST(Proportions, TheShippedSkeletonsPredictBetterThanTheTemplateScaled) {
  const fit::SkeletonSamples s = fit::load_skeleton_samples(fit::default_skeleton_samples_path());
  ASSERT_EQ(s.samples.size(), 27u);
  const std::vector<Vec3>* templ = nullptr;
  for (const auto& p : s.samples)
    if (p.subject == "01") templ = &p.bones_mm;
  ASSERT_NE(templ, nullptr);
  double predicted = 0, scaled = 0;
  for (const auto& p : s.samples) {
    if (p.subject == "01") continue;
    const fit::ProportionModel model = fit::learn_proportions(s, p.subject);
    const Eigen::VectorXd limbs = fit::limb_lengths_mm(model, p.bones_mm);
    const std::vector<Vec3> bones = fit::predict_bones(model, limbs);
    const double scale = limbs.sum() / fit::limb_lengths_mm(model, *templ).sum();
    for (std::size_t j = 1; j < bones.size(); ++j)
      predicted += (bones[j] - p.bones_mm[j]).norm(), scaled += ((*templ)[j] * scale - p.bones_mm[j]).norm();
  }
  EXPECT_LT(predicted, 0.8 * scaled);
}

// A solver's poses give limb lengths robustly: the median over frames, a frame with a joint missing
// (NaN) skipped, a wild frame outvoted; a limb no frame shows is NaN.
TEST(Proportions, LimbLengthsOfPosesAreMediansOverFrames) {
  const fit::SkeletonSamples s = fit::load_skeleton_samples(fit::default_skeleton_samples_path());
  const fit::ProportionModel model = fit::learn_proportions(s);
  const network::ModelInfo info = network::StreamingModel::load(network::shipped_model(network::kStreamingModel)).info();
  ASSERT_EQ(info.joints, s.joints);
  const std::vector<int>& parents = info.parents;
  const std::vector<Vec3>& bones = s.samples.front().bones_mm;
  const std::vector<std::string>& joints = s.joints;
  const int J = static_cast<int>(joints.size()), V = motion::kJointValues, F = 5;
  std::vector<float> poses(static_cast<std::size_t>(F) * J * V, 0.0f);
  for (int f = 0; f < F; ++f) {
    std::vector<Vec3> p(J, Vec3::Zero());
    for (int j = 1; j < J; ++j) p[j] = p[parents[j]] + bones[j] * (f == 3 ? 2.0 : 1.0);  // frame 3: a wild pose, twice the size
    for (int j = 0; j < J; ++j)
      for (int k = 0; k < 3; ++k) poses[(static_cast<std::size_t>(f) * J + j) * V + 6 + k] = static_cast<float>(p[j][k]);
  }
  const int knee = static_cast<int>(std::find(joints.begin(), joints.end(), "ltibia") - joints.begin());
  for (int k = 0; k < 3; ++k) poses[(static_cast<std::size_t>(1) * J + knee) * V + 6 + k] = std::nanf("");  // frame 1: no left knee
  const Eigen::VectorXd limbs = fit::limb_lengths_of_poses(model, parents, poses.data(), F);
  const Eigen::VectorXd want = fit::limb_lengths_mm(model, bones);
  for (Eigen::Index k = 0; k < want.size(); ++k) EXPECT_NEAR(limbs[k], want[k], 0.01) << k;
  std::fill(poses.begin(), poses.end(), std::nanf(""));
  EXPECT_TRUE(std::isnan(fit::limb_lengths_of_poses(model, parents, poses.data(), F)[0]));
}

// A skeletons file survives a round trip; a broken one is bad input naming the file and what is wrong.
TEST(Proportions, SkeletonsFilesRoundTripAndBrokenOnesAreNamed) {
  test::ScratchDir dir;
  const fit::SkeletonSamples s = fit::load_skeleton_samples(fit::default_skeleton_samples_path());
  fit::save_skeleton_samples(s, "test", dir / "s.json");
  const fit::SkeletonSamples back = fit::load_skeleton_samples(dir / "s.json");
  ASSERT_EQ(back.samples.size(), s.samples.size());
  EXPECT_EQ(back.joints, s.joints);
  EXPECT_EQ(back.samples[3].subject, s.samples[3].subject);
  for (std::size_t j = 0; j < s.joints.size(); ++j) EXPECT_LT((back.samples[3].bones_mm[j] - s.samples[3].bones_mm[j]).norm(), 0.01);
  auto message = [&](const std::string& text) {
    std::ofstream(dir / "bad.json") << text;
    try {
      fit::load_skeleton_samples(dir / "bad.json");
    } catch (const BadInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("bad.json: not a skeletons file"), std::string::npos);
  EXPECT_NE(message(R"({"joints": ["root", "lfemur"], "skeletons": [{"subject": "a", "source": "x.asf", "bones_mm": [[0, 0, 0]]}]})")
                .find("skeleton x.asf has 1 bones, expected 2"),
            std::string::npos);
  EXPECT_NE(message(R"({"joints": ["root"], "skeletons": [{"subject": "a", "source": "x.asf", "bones_mm": [[0, "a", 0]]}]})")
                .find("skeleton x.asf bone root"),
            std::string::npos);
  EXPECT_THROW(fit::load_skeleton_samples(dir / "none.json"), BadInputError);
  fit::SkeletonSamples few = s;
  few.samples.resize(5);
  EXPECT_THROW(fit::learn_proportions(few), BadInputError);  // 4 limbs need 6 people
}
