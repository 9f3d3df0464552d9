#include <gtest/gtest.h>

#include "test_paths.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/layout_calibration.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::motion;

namespace {

struct Solve {
  Take take;
  SkeletonProfile profile;
};

Solve real_solve() {
  const auto dir = test::shared_dir() / "data/real/cmu-01_01";
  Solve s{read_amc(read_asf((dir / "01.asf").string()), (dir / "01_01.amc").string()),
          load_skeleton_profile(default_skeleton_profile_path())};
  s.profile.bind(s.take.skeleton);
  return s;
}

MarkerTrajectories from_c3d(const C3dTake& c) {
  return {c.labels, static_cast<int>(c.frame_count), c.positions_mm, c.valid};
}

}  // namespace

// Markers made from the solve with known offsets (every fifth frame missing, shifted by 3 frames)
// give those offsets back, with no residual.
TEST(LayoutCalibration, RecoversKnownOffsetsExactly) {
  USOLVER_REQUIRE_SHARED();
  const Solve s = real_solve();
  MarkerLayout layout = load_marker_layout(default_marker_layout_path());
  const BoundLayout bound = bind_layout(layout, s.profile.joints);
  const int frames = 300, shift = 3;
  MarkerTrajectories m;
  m.labels = layout.names();
  m.frame_count = frames + shift;
  m.positions_mm.assign(static_cast<std::size_t>(m.frame_count) * layout.size() * 3, 0.f);
  m.valid.assign(static_cast<std::size_t>(m.frame_count) * layout.size(), 0);
  GlobalPose g;
  for (int t = 0; t < frames; ++t) {
    forward_kinematics(s.take.skeleton, s.take.motion.root_mm[t], s.take.motion.frame_local(t, s.take.skeleton.size()), g);
    for (int i = 0; i < layout.size(); ++i) {
      if ((t + i) % 5 == 0) continue;
      const int j = s.profile.source[bound.joint[i]];
      const Vec3 x = g.p_WJ[j] + g.R_WJ[j] * layout.markers[i].offset_mm;
      const std::size_t at = static_cast<std::size_t>(t + shift) * layout.size() + i;
      for (int k = 0; k < 3; ++k) m.positions_mm[at * 3 + k] = static_cast<float>(x[k]);
      m.valid[at] = 1;
    }
  }
  Take short_take = s.take;
  short_take.motion.root_mm.resize(frames);
  const LayoutCalibration cal = calibrate_layout(layout, s.profile, short_take, m, shift);
  for (const auto& f : cal.fits) {
    SCOPED_TRACE(f.marker);
    EXPECT_LT((f.offset_mm - layout.markers[&f - cal.fits.data()].offset_mm).norm(), 0.05);
    EXPECT_LT(f.rms_mm, 0.05);
    EXPECT_LE(f.best_rms_mm, f.rms_mm);  // a joint that did not move relative to it may tie
  }
  m.labels[0] = "XXXX";
  EXPECT_THROW(calibrate_layout(layout, s.profile, short_take, m, shift), BadInputError);
}

// The first real-data figure: the Vicon solve of cmu-01_01 explains its own markers to within
// skin motion, the AMC -> C3D axis map puts the FK root inside the pelvis, and the timing
// (AMC frame 1 = C3D frame 40) is best at zero shift.
TEST(LayoutCalibration, RealCaptureFitsItsViconSolve) {
  USOLVER_REQUIRE_SHARED();
  const Solve s = real_solve();
  const C3dTake c3d = read_c3d((test::shared_dir() / "data/real/cmu-01_01/01_01.c3d").string());
  ASSERT_EQ(c3d.first_frame, 40);
  const LayoutCalibration cal =
      calibrate_layout(load_marker_layout(default_marker_layout_path()), s.profile, s.take, from_c3d(c3d), 0);
  double mean = 0;
  for (const auto& f : cal.fits) mean += f.rms_mm / cal.fits.size();
  EXPECT_LT(mean, 20.0);
  EXPECT_GT(mean, 5.0);  // real skin motion: a perfect fit would mean a wrong test
  EXPECT_EQ(cal.root.frames, 2751);
  EXPECT_LT(cal.root.mean_distance_mm, 40.0);
  EXPECT_LT(cal.root.rigid_rms_mm, 20.0);
  for (const auto& [shift, rms] : cal.root.rms_by_shift)
    if (shift != 0) {
      EXPECT_GT(rms, cal.root.rigid_rms_mm) << shift;
    }
}
