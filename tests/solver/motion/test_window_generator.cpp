#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_paths.hpp"
#include "usolver/motion/metrics.hpp"
#include "usolver/motion/window_generator.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::motion;

namespace {

const MotionLibrary& validation_library() {
  static const MotionLibrary lib = MotionLibrary::load(
      (test::shared_dir() / "data").string(), load_skeleton_profile(default_skeleton_profile_path()),
      load_data_split(default_data_split_path()), {Split::validation}, 2);
  return lib;
}

}  // namespace

TEST(WindowGenerator, SameSeedSameWindowsWhateverTheOrder) {
  USOLVER_REQUIRE_SHARED();
  const auto layout = load_marker_layout(default_marker_layout_path());
  const WindowGenerator gen(validation_library(), Split::validation, layout, WindowConfig{});
  EXPECT_EQ(gen.size(), 832u);  // T = 64 every 8 frames
  WindowSample a, b, c;
  gen.generate(5, a);
  gen.generate(6, c);
  gen.generate(5, b);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, c.x);
  WindowConfig other;
  other.seed = 2;
  const WindowGenerator gen2(validation_library(), Split::validation, layout, other);
  gen2.generate(5, b);
  EXPECT_NE(a.y, b.y);
  EXPECT_THROW(WindowGenerator(validation_library(), Split::test, layout, WindowConfig{}), BadInputError);
}

// Y holds rotations (orthonormal 6D columns) and positions; the clean markers are exactly the
// layout used, skinned onto Y; X is the clean markers corrupted (zeros where unobserved).
TEST(WindowGenerator, WindowsAreConsistentWithTheirLayout) {
  USOLVER_REQUIRE_SHARED();
  WindowConfig config;
  config.corruption = CorruptionConfig{};  // paper noise only
  const WindowGenerator gen(validation_library(), Split::validation, load_marker_layout(default_marker_layout_path()), config);
  WindowSample s;
  double observed = 0, total = 0;
  for (std::uint64_t i = 0; i < 50; ++i) {
    gen.generate(i, s);
    ASSERT_EQ(s.frames, 64);
    ASSERT_EQ(s.markers, 41);
    ASSERT_EQ(s.joints, 23);
    ASSERT_EQ(s.y.size(), 64u * 23 * 9);
    for (int t = 0; t < s.frames; ++t)
      for (int j = 0; j < s.joints; ++j) {
        const float* y = s.y.data() + (t * s.joints + j) * 9;
        const Vec3 c0(y[0], y[1], y[2]), c1(y[3], y[4], y[5]);
        ASSERT_NEAR(c0.norm(), 1.0, 1e-5);
        ASSERT_NEAR(c1.norm(), 1.0, 1e-5);
        ASSERT_NEAR(c0.dot(c1), 0.0, 1e-5);
      }
    for (int t = 0; t < s.frames; ++t)
      for (int m = 0; m < s.markers; ++m) {
        const int j = gen.layout().joint[m];
        const float* y = s.y.data() + (t * s.joints + j) * 9;
        Rot6 r;
        for (int k = 0; k < 6; ++k) r[k] = y[k];
        const Vec3 o(s.marker_offsets_mm[m * 3], s.marker_offsets_mm[m * 3 + 1], s.marker_offsets_mm[m * 3 + 2]);
        const Vec3 expected = Vec3(y[6], y[7], y[8]) + sixd_to_matrix(r) * o;
        const std::size_t at = static_cast<std::size_t>(t) * s.markers + m;
        const Vec3 clean(s.clean[at * 3], s.clean[at * 3 + 1], s.clean[at * 3 + 2]);
        ASSERT_LT((clean - expected).norm(), 0.05);
        total += 1;
        if (!s.observed[at]) {
          ASSERT_EQ(s.x[at * 3], 0.f);
        } else {
          observed += 1;
          ASSERT_LE((Vec3(s.x[at * 3], s.x[at * 3 + 1], s.x[at * 3 + 2]) - clean).cwiseAbs().maxCoeff(), 300.01);
        }
      }
  }
  EXPECT_GT(observed / total, 0.85);
  EXPECT_LT(observed / total, 0.99);
}

// Randomised subjects differ from the reference: placement within the volume, body size and
// marker offsets, by the amounts configured.
TEST(WindowGenerator, RandomisationPlacesAndReshapesSubjects) {
  USOLVER_REQUIRE_SHARED();
  const auto layout = load_marker_layout(default_marker_layout_path());
  WindowConfig config;
  config.corruption = CorruptionConfig{};
  config.shuffle = false;
  const WindowGenerator gen(validation_library(), Split::validation, layout, config);
  config.randomize = false;
  const WindowGenerator ref(validation_library(), Split::validation, layout, config);
  WindowSample a, r;
  double max_thigh_shift = 0;
  std::vector<double> head_dx[2];  // LFHD's and RFHD's x deviation: the head band moves as one
  for (std::uint64_t i = 0; i < 200; ++i) {
    gen.generate(i, a);
    ref.generate(i, r);
    const float* root = a.y.data() + 6;
    EXPECT_LE(std::abs(root[0]), 2000.f);
    EXPECT_LE(std::abs(root[1]), 2000.f);
    for (int m = 0; m < 41; ++m) {
      const Vec3 o(a.marker_offsets_mm[m * 3], a.marker_offsets_mm[m * 3 + 1], a.marker_offsets_mm[m * 3 + 2]);
      const double d = (o - layout.markers[m].offset_mm).norm();
      if (layout.markers[m].name == "LTHI") max_thigh_shift = std::max(max_thigh_shift, std::abs(o.z() - layout.markers[m].offset_mm.z()));
      // 2.5 sigma per axis at the largest body scale, plus the segment's own scaling.
      EXPECT_LT(d, 2.5 * 1.1 * layout.markers[m].sigma_mm.norm() + 0.14 * o.norm() + 1) << layout.markers[m].name;
      if (layout.markers[m].name == "LFHD" || layout.markers[m].name == "RFHD")
        head_dx[layout.markers[m].name[0] == 'R'].push_back(o.x() - layout.markers[m].offset_mm.x());
    }
    for (int m = 0; m < 41; ++m)
      EXPECT_FLOAT_EQ(r.marker_offsets_mm[m * 3], static_cast<float>(layout.markers[m].offset_mm.x()));
  }
  EXPECT_GT(max_thigh_shift, 50.0);  // thigh markers go at arbitrary heights
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < head_dx[0].size(); ++i)
    sab += head_dx[0][i] * head_dx[1][i], saa += head_dx[0][i] * head_dx[0][i], sbb += head_dx[1][i] * head_dx[1][i];
  EXPECT_GT(sab / std::sqrt(saa * sbb), 0.5);  // correlated as the group says
}

// The actor an actor model is told: the drawn subject's own bones and markers (joint positions
// rebuilt from them match the window's), a calibration's errors around them, or the template.
TEST(WindowGenerator, TellsTheActorTheTruthWithErrorsOrTheTemplate) {
  USOLVER_REQUIRE_SHARED();
  const auto layout = load_marker_layout(default_marker_layout_path());
  const MotionLibrary& lib = validation_library();
  const BoundLayout bound = bind_layout(layout, lib.profile.joints);
  WindowConfig exact;
  exact.frames = 16;
  WindowSample s;
  WindowGenerator(lib, Split::validation, layout, exact).generate(3, s);
  const int J = s.joints, M = s.markers;
  ASSERT_EQ(s.bone_offsets_mm.size(), static_cast<std::size_t>(J) * 3);
  EXPECT_EQ(s.actor_marker_mm, s.marker_offsets_mm);
  EXPECT_EQ(s.actor_bone_mm, s.bone_offsets_mm);
  // Forward kinematics of frame 0 with the told bones gives the window's joint positions.
  const auto& parents = lib.profile.parents;
  for (int j = 1; j < J; ++j) {
    const int p = parents[j];
    const float* yp = &s.y[p * 9];
    const Vec3 c0(yp[0], yp[1], yp[2]), c1(yp[3], yp[4], yp[5]);
    Mat3 R;
    R.col(0) = c0, R.col(1) = c1, R.col(2) = c0.cross(c1);
    const Vec3 bone(s.bone_offsets_mm[j * 3], s.bone_offsets_mm[j * 3 + 1], s.bone_offsets_mm[j * 3 + 2]);
    const Vec3 expected = Vec3(yp[6], yp[7], yp[8]) + R * bone;
    EXPECT_LT((expected - Vec3(s.y[j * 9 + 6], s.y[j * 9 + 7], s.y[j * 9 + 8])).norm(), 0.05) << lib.profile.joints[j];
  }

  WindowConfig noisy = exact;
  noisy.actor.marker_sigma_mm = 10;
  noisy.actor.bone_sigma_mm = 5;
  WindowSample n;
  WindowGenerator(lib, Split::validation, layout, noisy).generate(3, n);
  EXPECT_EQ(n.x, s.x);  // the markers of a seed do not depend on what the actor is told
  double sq = 0;
  for (int k = 0; k < M * 3; ++k) sq += std::pow(n.actor_marker_mm[k] - n.marker_offsets_mm[k], 2);
  EXPECT_NEAR(std::sqrt(sq / (M * 3)), 10.0, 3.0);

  WindowConfig templ = exact;
  templ.actor.template_fraction = 1;
  for (int j = 0; j < J; ++j) templ.actor.template_bones_mm.push_back(Vec3(0, 0, 10.0 * j));
  WindowGenerator(lib, Split::validation, layout, templ).generate(3, n);
  for (int m = 0; m < M; ++m) EXPECT_FLOAT_EQ(n.actor_marker_mm[m * 3 + 2], static_cast<float>(bound.offset_mm[m].z()));
  EXPECT_FLOAT_EQ(n.actor_bone_mm[5 * 3 + 2], 50.f);
  EXPECT_FLOAT_EQ(n.actor_bone_mm[2], 0.f);  // the root has no bone
}

// Limbs turned into poses no take holds: the arms' and legs' joints move, everything else of the
// seed's window stays, and the markers still ride the turned bones.
TEST(WindowGenerator, LimbRotationTurnsShouldersAndHipsOnly) {
  USOLVER_REQUIRE_SHARED();
  const auto layout = load_marker_layout(default_marker_layout_path());
  const MotionLibrary& lib = validation_library();
  WindowConfig plain;
  plain.frames = 16;
  plain.corruption = CorruptionConfig{0, 0, 0};
  WindowConfig turned = plain;
  turned.randomization.limb_rotation_deg = 90;
  WindowSample a, b;
  WindowGenerator(lib, Split::validation, layout, plain).generate(4, a);
  WindowGenerator(lib, Split::validation, layout, turned).generate(4, b);
  const auto& joints = lib.profile.joints;
  auto moved_mm = [&](const std::string& name) {
    const int j = static_cast<int>(std::find(joints.begin(), joints.end(), name) - joints.begin());
    double d = 0;
    for (int t = 0; t < a.frames; ++t)
      for (int k = 6; k < 9; ++k) d = std::max(d, static_cast<double>(std::abs(a.y[(t * a.joints + j) * 9 + k] - b.y[(t * a.joints + j) * 9 + k])));
    return d;
  };
  for (const char* still : {"root", "lfemur", "rfemur", "thorax", "head", "lhumerus", "rhumerus"}) EXPECT_LT(moved_mm(still), 1e-3) << still;
  for (const char* reach : {"lradius", "rradius", "lwrist", "ltibia"}) EXPECT_GT(moved_mm(reach), 5.0) << reach;
  EXPECT_EQ(a.marker_offsets_mm, b.marker_offsets_mm);
  const BoundLayout bound = bind_layout(layout, joints);
  for (int m = 0; m < b.markers; ++m) {  // frame 0's markers where the turned joints put them
    const float* y = &b.y[bound.joint[m] * 9];
    const Vec3 c0(y[0], y[1], y[2]), c1(y[3], y[4], y[5]);
    Mat3 R;
    R.col(0) = c0, R.col(1) = c1, R.col(2) = c0.cross(c1);
    const Vec3 o(b.marker_offsets_mm[m * 3], b.marker_offsets_mm[m * 3 + 1], b.marker_offsets_mm[m * 3 + 2]);
    const Vec3 expected = Vec3(y[6], y[7], y[8]) + R * o;
    EXPECT_LT((expected - Vec3(b.clean[m * 3], b.clean[m * 3 + 1], b.clean[m * 3 + 2])).norm(), 0.05) << layout.names()[m];
  }
  EXPECT_NE(a.clean, b.clean);
}
