#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::motion;

namespace {

// A two-bone leg in inches (length unit 1 => 25.4 mm), thigh straight down (-Y in ASF).
const char* kAsf = R"(:version 1.10
:units
  mass 1.0
  length 1.0
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name femur
     direction 0 -1 0
     length 10
     axis 0 0 30  XYZ
    dof rx ry rz
  end
  begin
     id 2
     name tibia
     direction 0 -1 0
     length 10
     axis 0 0 30  XYZ
    dof rx
  end
:hierarchy
  begin
    root femur
    femur tibia
  end
)";

std::string write(const test::ScratchDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const BadInputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(AsfAmc, ReadsBonesAndMapsIntoTheC3dFrame) {
  test::ScratchDir dir;
  const AsfSkeleton asf = read_asf(write(dir, "leg.asf", kAsf));
  ASSERT_EQ(asf.bones.size(), 2u);
  EXPECT_EQ(asf.bones[1].name, "tibia");
  EXPECT_EQ(asf.bones[1].parent, "femur");
  EXPECT_EQ(asf.bones[1].dofs, std::vector<char>{'x'});
  const Skeleton s = to_world_skeleton(asf);
  ASSERT_EQ(s.size(), 3);
  // ASF -Y (down) is C3D -Z; 10 inches = 254 mm; the femur starts at the root.
  EXPECT_TRUE(s.offsets_mm[1].isZero());
  EXPECT_TRUE(s.offsets_mm[2].isApprox(Vec3(0, 0, -254)));

  // Frame 1: root at (1, 2, 3) in, knee bent 90 degrees about the bone's own X axis, which the
  // ASF axis turns 30 degrees about Z: the shank swings in the plane normal to that axis.
  const Take take = read_amc(asf, write(dir, "leg.amc", ":FULLY-SPECIFIED\r\n:DEGREES\r\n1\r\nroot 1 2 3 0 0 0\r\nfemur 0 0 0\r\ntibia 90\r\n2\nroot 1 2 3 0 0 90\nfemur 0 0 0\ntibia 0\n"));
  ASSERT_EQ(take.motion.frame_count(), 2);
  EXPECT_EQ(take.motion.first_frame, 1);
  EXPECT_TRUE(take.motion.root_mm[0].isApprox(Vec3(3, 1, 2) * 25.4));
  GlobalPose g;
  forward_kinematics(take.skeleton, take.motion.root_mm[0], take.motion.frame_local(0, 3), g);
  // The bone's X axis in ASF is (cos 30, sin 30, 0): the shank (ASF -Y) turns 90 degrees about it.
  const Vec3 k(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  const Vec3 shank_asf = Eigen::AngleAxisd(M_PI / 2, k) * Vec3(0, -1, 0);
  const Vec3 shank_c3d(shank_asf.z(), shank_asf.x(), shank_asf.y());
  const Vec3 ankle = g.p_WJ[2] + g.R_WJ[2] * Vec3(0, 0, -254);
  EXPECT_TRUE((ankle - g.p_WJ[2]).isApprox(shank_c3d * 254, 1e-9)) << (ankle - g.p_WJ[2]).transpose();
  // Frame 2: the root turned 90 degrees about ASF Z (C3D Y): the straight leg, pointing down,
  // now points along ASF +X (C3D +Y).
  forward_kinematics(take.skeleton, take.motion.root_mm[1], take.motion.frame_local(1, 3), g);
  EXPECT_TRUE((g.p_WJ[2] - g.p_WJ[1]).isApprox(Vec3(0, 254, 0), 1e-9)) << (g.p_WJ[2] - g.p_WJ[1]).transpose();
}

TEST(AsfAmc, BadFilesNameFileLineAndProblem) {
  test::ScratchDir dir;
  const AsfSkeleton asf = read_asf(write(dir, "leg.asf", kAsf));
  EXPECT_NE(error_of([&] { read_amc(asf, write(dir, "a.amc", "1\nroot 0 0 0 0 0 0\nfemur 0 0\n")); }).find("a.amc:3: femur: expected 3 values, got 2"), std::string::npos);
  EXPECT_NE(error_of([&] { read_amc(asf, write(dir, "b.amc", "1\nroot 0 0 0 0 0 0\nhumerus 0 0 0\n")); }).find("b.amc:3: bone 'humerus' is not in"), std::string::npos);
  EXPECT_NE(error_of([&] { read_amc(asf, write(dir, "c.amc", "1\nroot 0 0 nan 0 0 0\n")); }).find("c.amc:2: expected a finite number, got 'nan'"), std::string::npos);
  EXPECT_NE(error_of([&] { read_amc(asf, write(dir, "d.amc", "1\nroot 0 0 0 0 0 0\n3\n")); }).find("d.amc:3: expected frame 2, got frame 3"), std::string::npos);
  EXPECT_NE(error_of([&] { read_amc(asf, dir / "missing.amc"); }).find("cannot open"), std::string::npos);
  EXPECT_NE(error_of([&] { read_asf(write(dir, "e.asf", ":bonedata\n")); }).find("expected :bonedata with at least one bone"), std::string::npos);
  std::string orphan = kAsf;
  orphan.replace(orphan.find("femur tibia"), 11, "");
  EXPECT_NE(error_of([&] { read_asf(write(dir, "f.asf", orphan)); }).find("not reachable from root"), std::string::npos);
}

TEST(AsfAmc, ReadsTheRealPairedTake) {
  USOLVER_REQUIRE_SHARED();
  // The mapping c3d = A * amc * 25.4 / 0.45 and the sync (AMC frame 1 = C3D frame 40) are checked
  // in test_layout_calibration against the real markers; here: the files read completely.
  const auto dir = test::shared_dir() / "data/real/cmu-01_01";
  const AsfSkeleton asf = read_asf((dir / "01.asf").string());
  EXPECT_EQ(asf.bones.size(), 30u);
  EXPECT_DOUBLE_EQ(asf.length_unit, 0.45);
  const Take take = read_amc(asf, (dir / "01_01.amc").string());
  EXPECT_EQ(take.motion.frame_count(), 2751);  // C3D frames 40..2790
}
