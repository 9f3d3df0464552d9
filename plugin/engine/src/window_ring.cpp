#include "usolver/plugin/window_ring.hpp"

#include <algorithm>
#include <cstring>

namespace usolver {

WindowRing::WindowRing(int frames, int markers)
    : frames_(frames),
      markers_(markers),
      positions_(static_cast<std::size_t>(2 * frames * markers * 3), 0.f),
      observed_(static_cast<std::size_t>(2 * frames * markers), 0),
      stamps_(static_cast<std::size_t>(frames)) {}

void WindowRing::write(const FrameStamp& stamp, const float* positions_mm, const std::uint8_t* observed) {
  const std::size_t p = static_cast<std::size_t>(markers_) * 3, o = static_cast<std::size_t>(markers_);
  for (int copy : {head_, head_ + frames_}) {
    float* dst_p = positions_.data() + copy * p;
    std::uint8_t* dst_o = observed_.data() + copy * o;
    if (positions_mm) {
      std::memcpy(dst_p, positions_mm, p * sizeof(float));
      std::memcpy(dst_o, observed, o);
    } else {
      std::memset(dst_p, 0, p * sizeof(float));
      std::memset(dst_o, 0, o);
    }
  }
  stamps_[head_] = stamp;
  head_ = (head_ + 1) % frames_;
  filled_ = std::min(filled_ + 1, frames_);
}

Admission WindowRing::push(const FrameStamp& stamp, const float* positions_mm, const std::uint8_t* observed) {
  Admission a;
  if (newest_) {
    // Frame numbers are untrusted: any two int64 values differ by at most 2^64 - 1, so the
    // distance is taken in uint64 and never overflows.
    const std::int64_t n = stamp.frame_number, newest = *newest_;
    if (n == newest) return {Admission::duplicate, 0};
    const auto window = static_cast<std::uint64_t>(frames_);
    if (n < newest) {
      const std::uint64_t back = static_cast<std::uint64_t>(newest) - static_cast<std::uint64_t>(n);
      if (back <= window) return {Admission::out_of_order, 0};
      a.kind = Admission::restarted;  // far behind: a new take, a replay loop
    } else {
      const std::uint64_t missing = static_cast<std::uint64_t>(n) - static_cast<std::uint64_t>(newest) - 1;
      // A jump past the window leaves nothing of it relevant: the stream restarts, so no work and
      // no count is ever proportional to the jump.
      a.missing = missing;
      if (missing >= window) a.kind = Admission::restarted;
      else a.gap = static_cast<std::int64_t>(missing);
    }
  }
  if (a.kind == Admission::restarted) {
    std::fill(positions_.begin(), positions_.end(), 0.f);
    std::fill(observed_.begin(), observed_.end(), 0);
    filled_ = 0;
  } else {
    FrameStamp hole;
    for (std::int64_t g = 1; g <= a.gap; ++g) {  // a.gap < T
      hole.frame_number = *newest_ + g;
      write(hole, nullptr, nullptr);
    }
  }
  write(stamp, positions_mm, observed);
  newest_ = stamp.frame_number;
  return a;
}

MarkerWindow WindowRing::window() const noexcept {
  // After a write at head_-1, the oldest frame is at head_ and the newest at head_ + T - 1.
  const std::size_t p = static_cast<std::size_t>(markers_) * 3, o = static_cast<std::size_t>(markers_);
  return MarkerWindow{frames_, markers_, positions_.data() + head_ * p, observed_.data() + head_ * o};
}

const FrameStamp& WindowRing::stamp(int index) const noexcept {
  return stamps_[static_cast<std::size_t>((head_ + index) % frames_)];
}

}  // namespace usolver
