#pragma once
// Test double for the solve stage: one joint at the mean x of the target frame's observed
// markers; optionally slow, to make the solve stage fall behind.
#include <chrono>
#include <thread>

#include "one_joint_solver.hpp"

namespace usolver::test {

using namespace std::chrono_literals;

class MeanSolver final : public OneJointSolver {
 public:
  explicit MeanSolver(std::chrono::milliseconds delay = 0ms) : OneJointSolver("mean"), delay_(delay) {}
  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    std::this_thread::sleep_for(delay_);
    float sum = 0;
    int n = 0;
    for (int m = 0; m < w.markers; ++m)
      if (w.is_observed(target, m)) sum += w.position(target, m)[0], ++n;
    if (n == 0) return false;
    out.joints.assign(1, JointPose{});
    out.joints[0].global_translation.x = sum / n;
    out.confidence.assign(1, 1.f);
    out.quality = float(n) / float(w.markers);
    return true;
  }

 private:
  std::chrono::milliseconds delay_;
};

}  // namespace usolver::test
