#pragma once
// Test double for a streaming solver: its one joint's x is how many frames the subject's stream
// has been fed since it started (missing frames included), its y the frame's mean marker x.
#include "usolver/solver/pose_solver.hpp"

namespace usolver::test {

class CountingStream final : public SolverStream {
 public:
  bool push(const float* positions_mm, const std::uint8_t* observed, PoseFrame& out) noexcept override {
    ++count_;
    float sum = 0;
    int n = 0;
    for (int m = 0; m < 2; ++m)
      if (observed[m]) sum += positions_mm[3 * m], ++n;
    out.joints.assign(1, JointPose{});
    out.joints[0].global_translation.x = static_cast<float>(count_);
    out.joints[0].global_translation.y = n ? sum / static_cast<float>(n) : 0.f;
    out.confidence.assign(1, 1.f);
    out.quality = 1.f;
    return true;
  }
  void reset() noexcept override { count_ = 0; }

 private:
  int count_ = 0;
};

class CountingStreamSolver final : public PoseSolver {
 public:
  CountingStreamSolver() {
    skeleton_.joint_names = {"root"};
    skeleton_.parents = {-1};
    skeleton_.rest_offsets = {{0, 0, 0}};
  }
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return slots_; }
  int window_frames() const override { return 8; }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }
  bool solve(const MarkerWindow&, int, PoseFrame&) noexcept override { return false; }  // never asked
  std::unique_ptr<SolverStream> open_stream() const override { return std::make_unique<CountingStream>(); }

 private:
  SolverInfo info_{"counting", "test double", "test double"};
  std::vector<std::string> slots_{"A", "B"};
  SkeletonDefinition skeleton_;
};

}  // namespace usolver::test
