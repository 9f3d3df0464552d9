#pragma once
// What the solver test doubles share: markers A and B, an 8-frame window, a one-joint skeleton.
#include <string>
#include <vector>

#include "usolver/solver/pose_solver.hpp"

namespace usolver::test {

class OneJointSolver : public PoseSolver {
 public:
  explicit OneJointSolver(const std::string& name) : info_{name, "test double", "test double"} {
    skeleton_.joint_names = {"root"};
    skeleton_.parents = {-1};
    skeleton_.rest_offsets = {{0, 0, 0}};
  }
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return slots_; }
  int window_frames() const override { return 8; }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }

 private:
  SolverInfo info_;
  std::vector<std::string> slots_{"A", "B"};
  SkeletonDefinition skeleton_;
};

}  // namespace usolver::test
