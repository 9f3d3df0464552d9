#pragma once
// Test double for a streaming solver: its one joint's x is how many frames the subject's stream
// has been fed since it started (missing frames included), its y the frame's mean marker x.
#include "one_joint_solver.hpp"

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

class CountingStreamSolver final : public OneJointSolver {
 public:
  CountingStreamSolver() : OneJointSolver("counting") {}
  bool solve(const MarkerWindow&, int, PoseFrame&) noexcept override { return false; }  // never asked
  std::unique_ptr<SolverStream> open_stream() const override { return std::make_unique<CountingStream>(); }
};

}  // namespace usolver::test
