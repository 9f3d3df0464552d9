#include "usolver/solver/cluster_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace usolver;

namespace {
// A two-joint profile: root between A and B, child at C, aimed along +Z of the world.
MarkerProfile tiny_profile() {
  MarkerProfile p;
  p.name = "tiny";
  p.markers = {"A", "B", "C", "D"};
  p.skeleton.joint_names = {"root", "child"};
  p.skeleton.parents = {-1, 0};
  p.skeleton.rest_offsets = {{0, 0, 0}, {0, 100, 0}};
  p.cluster = {{{{0, 0.5f}, {1, 0.5f}}, {{2, 1.f}}, {{0, 1.f}}, {{1, 1.f}}},
               {{{2, 1.f}}, {{3, 1.f}}, {{0, 1.f}}, {{1, 1.f}}}};
  return p;
}

struct Window {
  int t, m;
  std::vector<float> p;
  std::vector<std::uint8_t> o;
  Window(int t_, int m_) : t(t_), m(m_), p(static_cast<std::size_t>(t_ * m_ * 3), 0.f), o(static_cast<std::size_t>(t_ * m_), 0) {}
  void set(int f, int k, float x, float y, float z) {
    float* q = &p[static_cast<std::size_t>((f * m + k) * 3)];
    q[0] = x, q[1] = y, q[2] = z;
    o[static_cast<std::size_t>(f * m + k)] = 1;
  }
  MarkerWindow view() const { return {t, m, p.data(), o.data()}; }
};
}  // namespace

TEST(ClusterSolver, PlacesAndAimsJoints) {
  auto solver = make_cluster_solver(tiny_profile(), 4);
  Window w(4, 4);
  w.set(3, 0, -100, 0, 1000);  // A: left
  w.set(3, 1, 100, 0, 1000);   // B: right
  w.set(3, 2, 0, 0, 1300);     // C: above the root
  w.set(3, 3, 0, 0, 1600);     // D: above C
  PoseFrame out;
  ASSERT_TRUE(solver->solve(w.view(), 3, out));
  ASSERT_EQ(out.joints.size(), 2u);
  const auto& root = out.joints[0];
  EXPECT_NEAR(root.global_translation.z, 1000, 1e-3);
  // Root +Y points up the world Z, +X to the right (world +X): a +90 degree turn about X.
  EXPECT_NEAR(root.global_rotation.w, std::sqrt(0.5f), 1e-5);
  EXPECT_NEAR(root.global_rotation.x, std::sqrt(0.5f), 1e-5);
  const auto& child = out.joints[1];
  EXPECT_NEAR(child.local_translation.y, 300, 1e-3);  // 300 mm along the root's bone
  EXPECT_NEAR(child.local_rotation.w, 1.f, 1e-5);        // same orientation as the root
  EXPECT_FLOAT_EQ(out.quality, 1.f);
  EXPECT_FLOAT_EQ(out.confidence[1], 1.f);
}

TEST(ClusterSolver, OccludedMarkersHoldTheirLastPositionWithLowerConfidence) {
  auto solver = make_cluster_solver(tiny_profile(), 4);
  Window w(4, 4);
  w.set(1, 2, 0, 0, 1300);  // C seen two frames ago only
  for (int f = 0; f < 4; ++f) {
    w.set(f, 0, -100, 0, 1000);
    w.set(f, 1, 100, 0, 1000);
    w.set(f, 3, 0, 0, 1600);
  }
  PoseFrame out;
  ASSERT_TRUE(solver->solve(w.view(), 3, out));
  EXPECT_NEAR(out.joints[1].global_translation.z, 1300, 1e-3);
  EXPECT_FLOAT_EQ(out.confidence[1], 0.f);
  EXPECT_FLOAT_EQ(out.quality, 0.75f);
}

TEST(ClusterSolver, NoRootMarkersMeansNoPose) {
  auto solver = make_cluster_solver(tiny_profile(), 4);
  Window w(4, 4);
  w.set(3, 2, 0, 0, 1300);
  PoseFrame out;
  EXPECT_FALSE(solver->solve(w.view(), 3, out));
  EXPECT_FALSE(solver->solve(w.view(), 7, out));  // target outside the window
  EXPECT_EQ(solver->info().name, "cluster");
}
