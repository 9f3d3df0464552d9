#include "usolver/motion/window_stream.hpp"

#include <algorithm>

namespace usolver::motion {

WindowStream::WindowStream(const WindowGenerator& generator, int batch_size, int threads, std::uint64_t first_index,
                           int prefetch)
    : generator_(generator), batch_size_(std::max(1, batch_size)), first_index_(first_index),
      slots_(static_cast<std::size_t>(std::max(prefetch, 1))) {
  for (int t = 0; t < std::max(1, threads); ++t) workers_.emplace_back([this] { work(); });
}

WindowStream::~WindowStream() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (auto& w : workers_) w.join();
}

void WindowStream::fill(std::uint64_t number, WindowBatch& b) const {
  WindowSample s;
  b.first_index = first_index_ + number * static_cast<std::uint64_t>(batch_size_);
  b.size = batch_size_;
  b.x.clear(), b.y.clear(), b.clean.clear(), b.marker_offsets_mm.clear(), b.observed.clear();
  b.actor_marker_mm.clear(), b.actor_bone_mm.clear();
  for (int i = 0; i < batch_size_; ++i) {
    generator_.generate(b.first_index + static_cast<std::uint64_t>(i), s);
    b.frames = s.frames, b.markers = s.markers, b.joints = s.joints;
    b.x.insert(b.x.end(), s.x.begin(), s.x.end());
    b.y.insert(b.y.end(), s.y.begin(), s.y.end());
    b.clean.insert(b.clean.end(), s.clean.begin(), s.clean.end());
    b.marker_offsets_mm.insert(b.marker_offsets_mm.end(), s.marker_offsets_mm.begin(), s.marker_offsets_mm.end());
    b.actor_marker_mm.insert(b.actor_marker_mm.end(), s.actor_marker_mm.begin(), s.actor_marker_mm.end());
    b.actor_bone_mm.insert(b.actor_bone_mm.end(), s.actor_bone_mm.begin(), s.actor_bone_mm.end());
    b.observed.insert(b.observed.end(), s.observed.begin(), s.observed.end());
  }
}

void WindowStream::work() {
  WindowBatch scratch;
  for (;;) {
    std::uint64_t number;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // Claim the next batch only when its slot will be free, so at most `prefetch` are ahead.
      changed_.wait(lock, [&] { return stopping_ || next_claim_ < next_deliver_ + slots_.size(); });
      if (stopping_) return;
      number = next_claim_++;
    }
    fill(number, scratch);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Slot& slot = slots_[number % slots_.size()];
      std::swap(slot.batch, scratch);
      slot.number = number;
      slot.ready = true;
    }
    changed_.notify_all();
  }
}

void WindowStream::next(WindowBatch& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  Slot& slot = slots_[next_deliver_ % slots_.size()];
  changed_.wait(lock, [&] { return slot.ready && slot.number == next_deliver_; });
  std::swap(out, slot.batch);
  slot.ready = false;
  ++next_deliver_;
  lock.unlock();
  changed_.notify_all();
}

}  // namespace usolver::motion
