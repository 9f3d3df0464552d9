#pragma once
// Batches of windows made ahead by background threads, delivered in index order, so a training
// run is reproducible whatever the thread count.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "usolver/motion/window_generator.hpp"

namespace usolver::motion {

/// Windows first_index .. first_index + size - 1, concatenated in the WindowSample layouts.
struct WindowBatch {
  std::uint64_t first_index = 0;
  int size = 0, frames = 0, markers = 0, joints = 0;
  std::vector<float> x, y, clean, marker_offsets_mm, actor_marker_mm, actor_bone_mm;
  std::vector<std::uint8_t> observed;
};

class WindowStream {
 public:
  /// Starts `threads` workers that keep up to `prefetch` batches ready.
  WindowStream(const WindowGenerator& generator, int batch_size, int threads, std::uint64_t first_index = 0,
               int prefetch = 4);
  ~WindowStream();
  WindowStream(const WindowStream&) = delete;
  WindowStream& operator=(const WindowStream&) = delete;

  /// The next batch in order (blocks until it is ready); `out`'s buffers are swapped, not copied.
  void next(WindowBatch& out);

 private:
  struct Slot {
    WindowBatch batch;
    std::uint64_t number = ~0ull;  // batch number held; ready when filled
    bool ready = false;
  };
  void work();
  void fill(std::uint64_t number, WindowBatch& batch) const;

  const WindowGenerator& generator_;
  const int batch_size_;
  const std::uint64_t first_index_;
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::uint64_t next_claim_ = 0, next_deliver_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace usolver::motion
