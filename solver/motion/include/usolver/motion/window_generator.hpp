#pragma once
// Seeded, reproducible T-frame training windows: (corrupted markers X -> joint transforms Y).
#include <cstdint>
#include <vector>

#include "usolver/motion/corruption.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/motion_library.hpp"
#include "usolver/motion/rng.hpp"
#include "usolver/motion/subject_randomizer.hpp"

namespace usolver::motion {

/// What usolver-calibrate leaves on the synthetic test takes at the paper's noise, per axis, mm
/// (`usolver-eval --solver ik --calibration-error 0 --max-takes 12`, docs/network.md "The actor
/// input"; the first 3 s leave 16.9 and 14.2): the errors an actor
/// model is trained to expect by default.
inline constexpr double kCalibrationMarkerSigmaMm = 16.2;
inline constexpr double kCalibrationBoneSigmaMm = 14.1;

/// What an actor model is told about each window's subject (docs/network.md "The actor input"):
/// the truth with a calibration's errors, or the template actor.
struct ActorInputConfig {
  double marker_sigma_mm = 0;     ///< per axis of p_JM: what a calibration leaves (usolver-eval --calibration-error)
  double bone_sigma_mm = 0;       ///< per axis of each bone offset, likewise
  double template_fraction = 0;   ///< windows told the template actor instead (before a calibration exists)
  std::vector<Vec3> template_bones_mm;  ///< the template's bones (parent frame); empty: no template windows
};

struct WindowConfig {
  int frames = 64;                 ///< T
  int stride = 8;                  ///< window starts lie on multiples of this within a take
  std::uint64_t seed = 1;
  bool shuffle = true;             ///< index -> a random window; false: the index-th window in order
  bool randomize = true;           ///< synthetic subject per window; false: the reference layout, as captured
  RandomizationConfig randomization;
  CorruptionConfig corruption = training_corruption();
  ActorInputConfig actor;
};

/// One window, all in the world frame (Z up), positions in mm.
struct WindowSample {
  int frames = 0, markers = 0, joints = 0;
  std::vector<float> x;                ///< T * M * 3 corrupted markers, occluded = 0
  std::vector<std::uint8_t> observed;  ///< T * M
  std::vector<float> y;                ///< T * J * 9: 6D of R_WJ (r00 r10 r20 r01 r11 r21), p_WJ
  std::vector<float> clean;            ///< T * M * 3 markers before corruption
  std::vector<float> marker_offsets_mm;  ///< M * 3 layout used (p_JM), joints as WindowGenerator::layout()
  std::vector<float> bone_offsets_mm;    ///< J * 3 the subject's bones, parent frame (root: 0)
  std::vector<float> actor_marker_mm;    ///< M * 3 the actor told (WindowConfig::actor): p_JM
  std::vector<float> actor_bone_mm;      ///< J * 3 and its bones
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
  void tell_actor(Rng& rng, WindowSample& out) const;
  const MotionLibrary& library_;
  MarkerLayout layout_;
  BoundLayout bound_;
  WindowConfig config_;
  std::vector<std::pair<int, int>> catalogue_;  // (take, start)
  std::vector<int> neighbour_;
};

/// A whole take as one window (T = its length, the reference placement unless `randomize`),
/// through the same code as training windows: usolver-data synth's C3D, usolver-eval's test
/// streams; `limb_rotation_deg` (randomize only): RandomizationConfig's, poses no take holds.
WindowSample synthesize_take(const ProfileTake& take, const SkeletonProfile& profile, const MarkerLayout& layout,
                             std::uint64_t seed, bool randomize, const CorruptionConfig& corruption, double limb_rotation_deg = 0);

}  // namespace usolver::motion
