#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/skeleton_profile.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::motion;

TEST(SkeletonProfile, DefaultReducesTheAsfBonesToTheObservableOnes) {
  USOLVER_REQUIRE_SHARED();
  SkeletonProfile p = load_skeleton_profile(default_skeleton_profile_path());
  EXPECT_EQ(p.size(), 23);
  const Skeleton s = to_world_skeleton(read_asf((test::shared_dir() / "data/motion/cmu/131/131.asf").string()));
  p.bind(s);
  auto parent_of = [&](const std::string& j) {
    const int k = static_cast<int>(std::find(p.joints.begin(), p.joints.end(), j) - p.joints.begin());
    return p.parents[k] < 0 ? std::string("-") : p.joints[p.parents[k]];
  };
  EXPECT_EQ(parent_of("root"), "-");
  EXPECT_EQ(parent_of("lfemur"), "root");  // through the dropped, rotation-free lhipjoint
  EXPECT_EQ(parent_of("lhand"), "lwrist");
  EXPECT_EQ(parent_of("lclavicle"), "thorax");
  for (const char* dropped : {"lhipjoint", "ltoes", "lfingers", "lthumb", "rthumb"})
    EXPECT_EQ(std::find(p.joints.begin(), p.joints.end(), dropped), p.joints.end()) << dropped;
}

TEST(SkeletonProfile, BadProfilesAreRefusedWithTheReason) {
  test::ScratchDir dir;
  Skeleton s{{"root", "a", "b"}, {-1, 0, 1}, {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitX()}};
  SkeletonProfile p{"p", {"root", "c"}, {}, {}};
  EXPECT_THROW(p.bind(s), BadInputError);
  p.joints = {"a", "root"};
  EXPECT_THROW(p.bind(s), BadInputError);
  p.joints = {"root", "b"};
  p.bind(s);
  EXPECT_EQ(p.parents, (std::vector<int>{-1, 0}));
  std::ofstream(dir / "bad.json") << "{\"name\": \"x\"}";
  EXPECT_THROW(load_skeleton_profile(dir / "bad.json"), BadInputError);
  EXPECT_THROW(load_skeleton_profile(dir / "absent.json"), BadInputError);
}
