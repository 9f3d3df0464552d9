#pragma once
// A trained U-Solver network for inference: load a model file, solve windows. LibTorch stays
// behind this header (pimpl), so users of it compile without torch headers.
#include <cstdint>
#include <memory>
#include <string>

#include "usolver/network/actor_input.hpp"
#include "usolver/network/model_info.hpp"
#include "usolver/network/streaming_model.hpp"

namespace usolver::network {

class UsolverModel {
 public:
  /// Loads a model file; throws BadInputError for a truncated, foreign or mismatched file, naming
  /// the file and the problem (wrong format, missing tensor, shape that disagrees with the config).
  static UsolverModel load(const std::string& path);
  UsolverModel(UsolverModel&&) noexcept;
  UsolverModel& operator=(UsolverModel&&) noexcept;
  ~UsolverModel();

  const ModelInfo& info() const;
  int frames() const { return info().config.frames; }

  /// Solves `batch` windows. x: batch * T * M * 3 marker positions p_WM (mm, world frame),
  /// observed: batch * T * M (0 = missing; its x is ignored). y: batch * T * J * 9, the 6D of
  /// R_WJ (r00 r10 r20 r01 r11 r21) then p_WJ (mm, world). Windows with no observed marker give
  /// identity rotations at the origin. An actor model (config.actor) solves every window as
  /// `actor` (nullptr: its template actor); the others ignore it. Not thread-safe: one model per
  /// thread.
  void solve(int batch, const float* x, const std::uint8_t* observed, float* y, const ActorOffsets* actor = nullptr);

  std::int64_t parameter_count() const;
  /// A causal model's frame-by-frame form (the same weights), nullptr for a window model.
  const StreamingModel* streaming() const;

 private:
  struct Impl;
  explicit UsolverModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Start-up settings for any process running LibTorch: `threads` intra-op threads (its default
/// here is 1), and glibc's allocator told to keep large buffers instead of mapping and unmapping
/// them on every pass (measured here: 63 -> 25 ms per forward pass of the window model).
void configure_torch(int threads);

/// Matrix-product speed through LibTorch in GFLOP/s (a 512 x 512 float product), for the
/// start-up check that the slow reference BLAS is not the one loaded.
double measure_matmul_gflops();

}  // namespace usolver::network
