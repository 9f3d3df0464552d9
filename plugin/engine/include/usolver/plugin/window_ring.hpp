#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "usolver/solver/marker_window.hpp"
#include "usolver/wire/timecode.hpp"

namespace usolver {

/// Per-frame facts the solver does not need but the published pose carries.
struct FrameStamp {
  std::int64_t frame_number = 0;
  std::uint64_t capture_time_ns = 0;
  std::uint64_t receive_time_ns = 0;
  std::optional<Timecode> timecode;
};

/// What happened to a frame offered to the ring.
struct Admission {
  enum Kind { appended, restarted, duplicate, out_of_order } kind = appended;
  std::int64_t gap = 0;  ///< source frames never received before this one, 0..T-1 (0 = contiguous)
  std::uint64_t missing = 0;  ///< frame numbers between the newest and this one when it is ahead (a restart's too)
};

/// The last T frames of one subject in slot order, always readable as one contiguous
/// oldest-first window without copying: each frame is written twice, at i and i + T.
/// Missing source frames (a gap shorter than T) enter as fully unobserved frames so the window
/// keeps real time. A jump of T frames or more ahead, or more than T behind the newest, means the
/// source restarted (a new take, a replay loop, a hostile or corrupt frame number): the window
/// restarts. Any int64 frame numbers are accepted; a push costs O(T) at most.
class WindowRing {
 public:
  WindowRing(int frames, int markers);

  /// positions_mm: markers * 3 (mm, world frame); observed: markers.
  Admission push(const FrameStamp& stamp, const float* positions_mm, const std::uint8_t* observed);

  MarkerWindow window() const noexcept;
  /// Stamp of window frame `index` (0 = oldest).
  const FrameStamp& stamp(int index) const noexcept;
  /// Frames pushed since the last restart, at most T.
  int filled() const noexcept { return filled_; }
  int frames() const noexcept { return frames_; }

 private:
  void write(const FrameStamp& stamp, const float* positions_mm, const std::uint8_t* observed);

  int frames_, markers_;
  std::vector<float> positions_;      // 2T * M * 3
  std::vector<std::uint8_t> observed_;  // 2T * M
  std::vector<FrameStamp> stamps_;    // T, circular
  int head_ = 0;                      // slot the next frame goes to, 0..T-1
  int filled_ = 0;
  std::optional<std::int64_t> newest_;
};

}  // namespace usolver
