#pragma once
// A causal U-Solver model solved one frame at a time (Eigen, no LibTorch): each new frame runs
// through every layer once, attending to the keys and values the stream kept from earlier frames,
// so a frame costs a window's 1/T of the work. The result equals the LibTorch network's forward
// pass over the whole stream (test_streaming_model).
#include <cstdint>
#include <memory>
#include <string>

#include "usolver/network/actor_input.hpp"
#include "usolver/network/model_info.hpp"

namespace usolver::network {

class StreamState;

/// The weights of a causal model (NetworkConfig::causal), read-only once loaded: any number of
/// streams on any threads share one.
class StreamingModel {
 public:
  /// Throws BadInputError naming the file for a truncated or foreign file, a window (non-causal)
  /// model, or a tensor missing or of the wrong shape.
  static StreamingModel load(const std::string& path);
  /// Whether `path` holds a causal model (reads the header only); false for anything else,
  /// including files that are not models (load says what is wrong with those).
  static bool is_causal_model(const std::string& path);
  StreamingModel(StreamingModel&&) noexcept;
  StreamingModel& operator=(StreamingModel&&) noexcept;
  ~StreamingModel();

  const ModelInfo& info() const;
  /// Floating-point operations of one solve_next_frame (multiply-adds count 2; the attention
  /// over a full lookback): the FLOP-bound limit is a matrix product's FLOP/s over this.
  double flops_per_frame() const;

 private:
  struct Weights;
  friend void solve_next_frame(const StreamingModel&, StreamState&, const float*, const std::uint8_t*, float*);
  friend void set_stream_actor(const StreamingModel&, StreamState&, const ActorOffsets&);
  StreamingModel(ModelInfo info, std::unique_ptr<Weights> w);
  ModelInfo info_;
  std::unique_ptr<Weights> weights_;
};

/// One subject's stream: the anchor tracker and every block's last `lookback` keys and values
/// and last `man_kernel` MAN inputs, plus the scratch of one frame, all allocated up front; an
/// actor model's stream also holds its actor (the template until set_stream_actor).
class StreamState {
 public:
  explicit StreamState(const StreamingModel& model);
  StreamState(StreamState&&) noexcept;
  StreamState& operator=(StreamState&&) noexcept;
  ~StreamState();
  /// Forgets the past (a new take, a restarted capture): the next frame is a stream's first. The
  /// actor stays.
  void reset();
  std::int64_t frames_seen() const;

 private:
  struct Buffers;
  friend void solve_next_frame(const StreamingModel&, StreamState&, const float*, const std::uint8_t*, float*);
  friend void set_stream_actor(const StreamingModel&, StreamState&, const ActorOffsets&);
  std::unique_ptr<Buffers> buffers_;
};

/// An actor model's stream solves its following frames as `actor` (its earlier frames' keys and
/// values stay). Allocates; call it between frames. Throws BadInputError for a model without
/// actor input or an actor of other sizes.
void set_stream_actor(const StreamingModel& model, StreamState& state, const ActorOffsets& actor);

/// Solves the stream's next frame. positions_mm: M * 3 marker positions p_WM (mm, world frame W,
/// the model's slot order); observed: M (0 = missing, position ignored). y: J * 9, the 6D of R_WJ
/// (r00 r10 r20 r01 r11 r21) then p_WJ (mm, world), as UsolverModel::solve writes them.
/// Allocates nothing; `state` must come from a model of the same sizes (std::invalid_argument,
/// "expected N", otherwise).
void solve_next_frame(const StreamingModel& model, StreamState& state, const float* positions_mm,
                      const std::uint8_t* observed, float* y);

}  // namespace usolver::network
