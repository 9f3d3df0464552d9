#pragma once
// The U-Solver network in LibTorch (internal: only the network's own .cpp files include torch).
#include <torch/torch.h>

#include "usolver/network/network_config.hpp"

namespace usolver::network {

/// Multi-head self-attention over the middle axis of [B, S, D] (batched matmuls; 1.13's
/// nn::MultiheadAttention has no batch_first).
struct SelfAttentionImpl : torch::nn::Module {
  SelfAttentionImpl(int d_model, int heads);
  /// bias (optional) is added to the scores [.., heads, S, S] before the softmax (-inf masks).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& bias = {});
  torch::nn::Linear qkv{nullptr}, out{nullptr};
  int heads;
  bool fused = false;  ///< the training fast path: fused_attention.hpp (same values, float CPU)
};
TORCH_MODULE(SelfAttention);

/// The motion-aware network: an MLP over the time axis (T -> 2T -> T) with a residual. Causal
/// (kernel k > 0): the same MLP slid over time, frame t from frames t-k+1 .. t (k -> 2k -> 1,
/// zeros before the first frame), its output layer starting at zero so it starts as identity.
struct MotionAwareImpl : torch::nn::Module {
  MotionAwareImpl(int frames, int kernel);
  torch::Tensor forward(const torch::Tensor& x);  ///< [B, T, N, D] -> same
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
  int kernel;
};
TORCH_MODULE(MotionAware);

/// The tcn-man ablation's stand-in for MAN: a residual 1-D convolution over time (kernel 7).
struct TemporalConvImpl : torch::nn::Module {
  explicit TemporalConvImpl(int d_model);
  torch::Tensor forward(const torch::Tensor& x);  ///< [B, T, N, D] -> same
  torch::nn::Conv1d conv{nullptr};
};
TORCH_MODULE(TemporalConv);

/// DeST: spatial attention among a frame's N tokens, temporal attention across T frames of each
/// token followed by MAN, mixed as (1 - a) S + a MAN(T) with a = sigmoid(alpha_logit) in [0, 1];
/// then a feed-forward layer; pre-norm residuals.
struct DestBlockImpl : torch::nn::Module {
  DestBlockImpl(const NetworkConfig& c);
  torch::Tensor forward(const torch::Tensor& x);  ///< [B, T, N, D] -> same
  torch::Tensor alpha() const { return torch::sigmoid(alpha_logit); }  ///< blocks with both branches only
  /// Causal models: [heads, T, T] scores bias, temporal_bias[h, t - s] for 0 <= t - s < lookback,
  /// -inf elsewhere (the future and the too-distant past).
  torch::Tensor causal_bias(std::int64_t frames) const;
  NetworkConfig config;
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
  SelfAttention spatial{nullptr}, temporal{nullptr};
  MotionAware man{nullptr};  ///< absent in the no-man and tcn-man ablations
  TemporalConv tcn{nullptr};  ///< tcn-man only
  torch::nn::Sequential ffn{nullptr};
  torch::Tensor alpha_logit;
  torch::Tensor temporal_bias;  ///< [heads, lookback], causal models only
};
TORCH_MODULE(DestBlock);

/// The U-Net: marker tokens through L encoder stages, projected (marker axis -> joint axis) into
/// the bottom MLP and into every matching decoder stage (skips), joint tokens through L decoder
/// stages, then a head to 9 values per joint. With config.resnet() the same module holds the
/// per-frame baseline instead (resnet_in, resnet_blocks, head), so training, files and solving
/// are shared.
struct UsolverNetImpl : torch::nn::Module {
  explicit UsolverNetImpl(const NetworkConfig& c);
  /// input [B, T, M, 4] (centred metres + observed flag) -> [B, T, J, 9] (6D, centred metres);
  /// anchor_step [B, T, 3] (causal models: Centred::anchor_step, else undefined); actor models:
  /// actor_markers [B, M, 3] and actor_bones [B, J, 3], actor_input.hpp's features (undefined:
  /// the template actor, zeros).
  torch::Tensor forward(const torch::Tensor& input, const torch::Tensor& anchor_step = {},
                        const torch::Tensor& actor_markers = {}, const torch::Tensor& actor_bones = {});
  std::vector<torch::Tensor> alphas() const;
  /// Every attention on the fused path (training's fast path) or on the reference one.
  void use_fused_attention(bool on);
  NetworkConfig config;
  torch::nn::Linear embed{nullptr};
  torch::Tensor marker_embedding, time_embedding;  ///< time_embedding: window models only
  torch::nn::Linear step_embed{nullptr};            ///< causal models only: anchor step -> d
  torch::nn::ModuleList encoder{nullptr}, decoder{nullptr}, skips{nullptr};
  torch::nn::Linear bottom_tokens{nullptr};
  torch::nn::Sequential bottom_mlp{nullptr};
  torch::nn::Linear head{nullptr};
  /// Actor models: MLPs (3 -> d -> d, the last layer starting at zero, so a warm start from an
  /// unconditioned model starts as that model) from a marker's and a bone's actor features to a
  /// term added to that marker's tokens (every frame, before the encoder) and that joint's
  /// tokens (at the bottom of the U, before the decoder).
  torch::nn::Sequential actor_marker_mlp{nullptr}, actor_bone_mlp{nullptr};
  torch::nn::Linear resnet_in{nullptr};       ///< resnet: M * 4 -> d_model
  torch::nn::ModuleList resnet_blocks{nullptr};  ///< resnet: x + Linear(ReLU(Linear(x)))
};
TORCH_MODULE(UsolverNet);

/// Centring (the one normalisation: a translation, no pose or skeleton normalisation).
struct Centred {
  torch::Tensor input;        ///< [B, T, M, 4]: (p_WM - c) / 1000 where observed, else 0; observed flag
  torch::Tensor centre;       ///< [B, 1, 3] (window) or [B, T, 3] (per frame) mm, world
  torch::Tensor anchor_step;  ///< [B, T, 3] per-frame centring only: AnchorTracker step * kAnchorStepScale
};
/// Window models: one centre per window, the mean of its observed markers.
Centred centre_window(const torch::Tensor& x_mm, const torch::Tensor& observed);
/// Causal models: each frame on its own AnchorTracker anchor, windows tracked from their first
/// frame. x_mm [B, T, M, 3] and observed [B, T, M] on the CPU.
Centred centre_frames(const torch::Tensor& x_mm, const torch::Tensor& observed);
/// Whichever of the two the config asks for, on the CPU; the caller moves it to its device.
Centred centre_input(const NetworkConfig& config, const torch::Tensor& x_mm, const torch::Tensor& observed);
/// [B, T, J, 9] mm world -> centred metres, and back.
torch::Tensor to_centred(const torch::Tensor& y_mm, const torch::Tensor& centre);
torch::Tensor from_centred(const torch::Tensor& y, const torch::Tensor& centre);

/// 0.95 * L1(y, target) + 0.05 * L1(y'', target''), second differences over time (dim 1).
struct Loss {
  torch::Tensor total, l1, acc;
};
Loss usolver_loss(const torch::Tensor& y, const torch::Tensor& target, double acc_weight = 0.05);

}  // namespace usolver::network
