#pragma once
// The shape of a U-Solver network (paper defaults where it gives them: L = 2 stages).
#include <string>
#include <vector>

namespace usolver::network {

struct NetworkConfig {
  int frames = 64;       ///< T, the window length
  int markers = 41;      ///< M, encoder tokens per frame
  int joints = 23;       ///< J, decoder tokens per frame
  int d_model = 64;
  int heads = 4;
  int stages = 2;        ///< L, U-Net depth
  int blocks = 1;        ///< DeST blocks per stage, in the encoder and in the decoder
  int ffn_factor = 2;    ///< feed-forward hidden width = ffn_factor * d_model
  /// The streaming variant (issue 6): causal temporal attention over the last `lookback` frames
  /// with a learnt relative-position bias instead of a time embedding, a causal MAN over the last
  /// `man_kernel` frames, and each frame centred on its own markers. Frame t then depends on
  /// frames <= t only and on no absolute window position, so a stream reuses every earlier frame's
  /// activations (streaming_solver.hpp). `frames` is then just the training window length.
  bool causal = false;
  int lookback = 32;     ///< W, frames a causal temporal attention sees (the newest included)
  int man_kernel = 8;    ///< k, frames the causal MAN sees
  /// "usolver", or "resnet": Holden 2018's per-frame denoising network, the learnt baseline of
  /// docs/baselines.md (each frame alone: its markers -> d_model wide ReLU layers with `blocks`
  /// residual blocks -> joints; heads, stages and the causal fields unused).
  std::string architecture = "usolver";
  /// Conditioned on the calibrated actor (issue 20, docs/network.md "The actor input"): each marker
  /// token is also given that marker's offset in its joint's frame, each joint token its bone
  /// offset in its parent's frame, both from an actor file or a calibration (the population-mean
  /// actor until one exists). The slot says which joint a marker rides (the model's layout).
  bool actor = false;

  /// One of the paper's Table 5 ablations of a window model (docs/baselines.md), or "" for none:
  /// "no-man" (temporal attention alone), "tcn-man" (MAN -> a 1-D convolution over 7 frames),
  /// "joint-2d" (one attention over all T x N tokens instead of DeST's two), "no-temporal"
  /// (spatial attention and MAN on the tokens), "no-spatial" (temporal attention and MAN),
  /// "quaternion" (the head predicts a unit quaternion, turned into the 6D it is scored on).
  /// w/o L_acc is a training option (usolver-train --acc-weight 0).
  std::string ablation = {};

  /// The values `architecture` and `ablation` may take ("" is no ablation).
  static const std::vector<std::string>& architectures();
  static const std::vector<std::string>& ablations();

  bool resnet() const { return architecture == "resnet"; }
  /// Frames of history the newest frame's output depends on (causal models): every block looks
  /// back lookback - 1 frames in attention and man_kernel - 1 more in its MAN.
  int receptive_field() const { return 1 + 2 * stages * blocks * (lookback - 1 + man_kernel - 1); }

  std::string to_json() const;
  /// Throws BadInputError naming the field that is missing or out of range.
  static NetworkConfig from_json(const std::string& json);
  /// Throws BadInputError when d_model is not a multiple of heads or a size is not positive.
  void validate() const;
};

}  // namespace usolver::network
