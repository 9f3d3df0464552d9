#pragma once
// Seeded, reproducible T-frame training windows: (corrupted markers X -> joint transforms Y).
#include <cstdint>
#include <vector>

#include "usolver/motion/corruption.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/motion_library.hpp"
#include "usolver/motion/subject_randomizer.hpp"

namespace usolver::motion {

struct WindowConfig {
  int frames = 64;                 ///< T
  int stride = 8;                  ///< window starts lie on multiples of this within a take
  std::uint64_t seed = 1;
  bool shuffle = true;             ///< index -> a random window; false: the index-th window in order
  bool randomize = true;           ///< synthetic subject per window; false: the reference layout, as captured
  RandomizationConfig randomization;
  CorruptionConfig corruption = training_corruption();
};

/// One window, all in the world frame (Z up), positions in mm.
struct WindowSample {
  int frames = 0, markers = 0, joints = 0;
  std::vector<float> x;                ///< T * M * 3 corrupted markers, occluded = 0
  std::vector<std::uint8_t> observed;  ///< T * M
  std::vector<float> y;                ///< T * J * 9: 6D of R_WJ (r00 r10 r20 r01 r11 r21), p_WJ
  std::vector<float> clean;            ///< T * M * 3 markers before corruption
  std::vector<float> marker_offsets_mm;  ///< M * 3 layout used (p_JM), joints as WindowGenerator::layout()
  int take = 0, start = 0;             ///< where it came from (library take, first frame)
};

class WindowGenerator {
 public:
  /// Throws BadInputError when no take of `split` is at least T frames long.
  WindowGenerator(const MotionLibrary& library, Split split, const MarkerLayout& layout, WindowConfig config);

  std::size_t size() const { return catalogue_.size(); }  ///< distinct (take, start) windows
  const WindowConfig& config() const { return config_; }
  const BoundLayout& layout() const { return bound_; }
  int markers() const { return bound_.size(); }
  int joints() const { return library_.profile.size(); }

  /// Fills `out` (buffers reused) with window `index`: a pure function of (seed, index), so
  /// any thread order gives the same data.
  void generate(std::uint64_t index, WindowSample& out) const;

 private:
  const MotionLibrary& library_;
  MarkerLayout layout_;
  BoundLayout bound_;
  WindowConfig config_;
  std::vector<std::pair<int, int>> catalogue_;  // (take, start)
  std::vector<int> neighbour_;
};

/// A whole take as one window (T = its length, the reference placement unless `randomize`),
/// through the same code as training windows: usolver-data synth's C3D, usolver-eval's test streams.
WindowSample synthesize_take(const ProfileTake& take, const SkeletonProfile& profile, const MarkerLayout& layout,
                             std::uint64_t seed, bool randomize, const CorruptionConfig& corruption);

}  // namespace usolver::motion
