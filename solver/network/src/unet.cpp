#include "unet.hpp"

#include "fused_attention.hpp"

#include <cmath>
#include <limits>

#include "usolver/network/frame_anchor.hpp"

namespace usolver::network {

namespace nn = torch::nn;

SelfAttentionImpl::SelfAttentionImpl(int d, int h)
    : qkv(register_module("qkv", nn::Linear(d, 3 * d))), out(register_module("out", nn::Linear(d, d))), heads(h) {}

torch::Tensor SelfAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& bias) {
  const auto B = x.size(0), S = x.size(1), D = x.size(2), dh = D / heads;
  if (fused && x.device().is_cpu() && x.scalar_type() == torch::kFloat)
    return out->forward(fused_attention(qkv->forward(x), bias, heads));
  const auto parts = qkv->forward(x).view({B, S, 3, heads, dh}).permute({2, 0, 3, 1, 4});  // [3, B, H, S, dh]
  const auto q = parts[0], k = parts[1], v = parts[2];
  auto scores = torch::matmul(q, k.transpose(-2, -1)) / std::sqrt(static_cast<double>(dh));
  if (bias.defined()) scores = scores + bias;
  const auto weights = torch::softmax(scores, -1);
  return out->forward(torch::matmul(weights, v).permute({0, 2, 1, 3}).reshape({B, S, D}));
}

MotionAwareImpl::MotionAwareImpl(int frames, int k)
    : fc1(register_module("fc1", k > 0 ? nn::Linear(k, 2 * k) : nn::Linear(frames, 2 * frames))),
      fc2(register_module("fc2", k > 0 ? nn::Linear(2 * k, 1) : nn::Linear(2 * frames, frames))),
      kernel(k) {
  if (k > 0) {
    torch::NoGradGuard no_grad;
    fc2->weight.zero_();
    fc2->bias.zero_();
  }
}

torch::Tensor MotionAwareImpl::forward(const torch::Tensor& x) {
  const auto y = x.permute({0, 2, 3, 1});  // [B, N, D, T]
  if (kernel == 0) return (y + fc2->forward(torch::gelu(fc1->forward(y)))).permute({0, 3, 1, 2});
  // [B, N, D, T + k - 1] -> windows [B, N, D, T, k], oldest frame first
  const auto windows = torch::constant_pad_nd(y, {kernel - 1, 0}).unfold(-1, kernel, 1);
  return (y + fc2->forward(torch::gelu(fc1->forward(windows))).squeeze(-1)).permute({0, 3, 1, 2});
}

TemporalConvImpl::TemporalConvImpl(int d)
    : conv(register_module("conv", nn::Conv1d(nn::Conv1dOptions(d, d, 7).padding(3)))) {}

torch::Tensor TemporalConvImpl::forward(const torch::Tensor& x) {
  const auto B = x.size(0), T = x.size(1), N = x.size(2), D = x.size(3);
  const auto y = x.permute({0, 2, 3, 1}).reshape({B * N, D, T});
  return x + conv->forward(y).view({B, N, D, T}).permute({0, 3, 1, 2});
}

// Registered in the order the members were once initialised in, so a seed gives the same weights.
DestBlockImpl::DestBlockImpl(const NetworkConfig& c) : config(c) {
  const std::string& ab = c.ablation;
  norm1 = register_module("norm1", nn::LayerNorm(nn::LayerNormOptions({c.d_model})));
  norm2 = register_module("norm2", nn::LayerNorm(nn::LayerNormOptions({c.d_model})));
  if (ab != "no-spatial") spatial = register_module("spatial", SelfAttention(c.d_model, c.heads));  // joint-2d: over T x N
  if (ab != "no-temporal" && ab != "joint-2d") temporal = register_module("temporal", SelfAttention(c.d_model, c.heads));
  if (ab != "no-man" && ab != "tcn-man") man = register_module("man", MotionAware(c.frames, c.causal ? c.man_kernel : 0));
  if (ab == "tcn-man") tcn = register_module("tcn", TemporalConv(c.d_model));
  ffn = register_module("ffn", nn::Sequential(nn::Linear(c.d_model, c.ffn_factor * c.d_model), nn::GELU(),
                                              nn::Linear(c.ffn_factor * c.d_model, c.d_model)));
  if (spatial && (temporal || man) && ab != "joint-2d") alpha_logit = register_parameter("alpha_logit", torch::zeros({1}));
  if (c.causal) temporal_bias = register_parameter("temporal_bias", torch::zeros({c.heads, c.lookback}));
}

torch::Tensor DestBlockImpl::causal_bias(std::int64_t frames) const {
  const auto t = torch::arange(frames, torch::TensorOptions(torch::kLong).device(temporal_bias.device()));
  const auto lag = t.view({-1, 1}) - t.view({1, -1});  // t - s
  const auto allowed = (lag >= 0).logical_and(lag < config.lookback);
  const auto values = temporal_bias.index_select(1, lag.clamp(0, config.lookback - 1).flatten()).view({-1, frames, frames});
  return torch::where(allowed, values, torch::full({}, -std::numeric_limits<float>::infinity(), values.options()));
}

torch::Tensor DestBlockImpl::forward(const torch::Tensor& x) {
  const auto B = x.size(0), T = x.size(1), N = x.size(2), D = x.size(3);
  const auto h = norm1->forward(x);
  torch::Tensor s, t;  // the spatial and the temporal branch, [B, T, N, D]
  if (config.ablation == "joint-2d") {
    t = spatial->forward(h.reshape({B, T * N, D})).view({B, T, N, D});  // every token with every token
  } else {
    if (spatial) s = spatial->forward(h.reshape({B * T, N, D})).view({B, T, N, D});
    if (temporal) {
      const auto bias = config.causal ? causal_bias(T) : torch::Tensor();
      t = temporal->forward(h.permute({0, 2, 1, 3}).reshape({B * N, T, D}), bias).view({B, N, T, D}).permute({0, 2, 1, 3});
    } else {
      t = h;  // no-temporal: MAN alone mixes the frames
    }
  }
  if (man) t = man->forward(t);
  if (tcn) t = tcn->forward(t);
  torch::Tensor mixed;
  if (alpha_logit.defined()) {
    const auto a = alpha();
    mixed = x + (1 - a) * s + a * t;
  } else {
    mixed = x + t;  // no-spatial and joint-2d: the one branch there is
  }
  return mixed + ffn->forward(norm2->forward(mixed));
}

namespace {

// [..., 7] (quaternion w x y z, unnormalised; position) -> [..., 9] (the 6D of its rotation: the
// first two columns of R, r00 r10 r20 r01 r11 r21; position).
torch::Tensor quaternion_to_joint_values(const torch::Tensor& v) {
  using torch::indexing::Slice;
  const auto q = v.index({"...", Slice(0, 4)});
  const auto n = q / q.norm(2, -1, true).clamp_min(1e-8);
  const auto w = n.index({"...", 0}), x = n.index({"...", 1}), y = n.index({"...", 2}), z = n.index({"...", 3});
  const auto sixd = torch::stack({1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
                       2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)}, -1);
  return torch::cat({sixd, v.index({"...", Slice(4, 7)})}, -1);
}

}  // namespace

UsolverNetImpl::UsolverNetImpl(const NetworkConfig& c) : config(c) {
  if (c.resnet()) {
    resnet_in = register_module("resnet_in", nn::Linear(4 * c.markers, c.d_model));
    resnet_blocks = register_module("resnet_blocks", nn::ModuleList());
    for (int b = 0; b < c.blocks; ++b)
      resnet_blocks->push_back(nn::Sequential(nn::Linear(c.d_model, c.d_model), nn::ReLU(), nn::Linear(c.d_model, c.d_model)));
    head = register_module("head", nn::Linear(c.d_model, 9 * c.joints));
    return;
  }
  // Registered in the order the members were once initialised in, so a seed gives the same weights.
  embed = register_module("embed", nn::Linear(4, c.d_model));
  marker_embedding = register_parameter("marker_embedding", torch::randn({c.markers, c.d_model}) * 0.02);
  encoder = register_module("encoder", nn::ModuleList());
  decoder = register_module("decoder", nn::ModuleList());
  skips = register_module("skips", nn::ModuleList());
  bottom_tokens = register_module("bottom_tokens", nn::Linear(c.markers, c.joints));
  bottom_mlp = register_module("bottom_mlp", nn::Sequential(nn::Linear(c.d_model, 2 * c.d_model), nn::GELU(),
                                                             nn::Linear(2 * c.d_model, c.d_model)));
  head = register_module("head", nn::Linear(c.d_model, c.ablation == "quaternion" ? 7 : 9));
  for (int l = 0; l < c.stages * c.blocks; ++l) {
    encoder->push_back(DestBlock(c));
    decoder->push_back(DestBlock(c));
  }
  for (int l = 0; l < c.stages; ++l) skips->push_back(nn::Linear(c.markers, c.joints));
  if (c.causal) step_embed = register_module("step_embed", nn::Linear(3, c.d_model));
  else time_embedding = register_parameter("time_embedding", torch::randn({c.frames, 1, c.d_model}) * 0.02);
  if (c.actor) {
    auto mlp = [&](const char* name) {
      nn::Linear last(c.d_model, c.d_model);
      {
        torch::NoGradGuard no_grad;
        last->weight.zero_();
        last->bias.zero_();
      }
      return register_module(name, nn::Sequential(nn::Linear(3, c.d_model), nn::GELU(), last));
    };
    actor_marker_mlp = mlp("actor_marker_mlp");
    actor_bone_mlp = mlp("actor_bone_mlp");
  }
}

torch::Tensor UsolverNetImpl::forward(const torch::Tensor& input, const torch::Tensor& anchor_step,
                                      const torch::Tensor& actor_markers, const torch::Tensor& actor_bones) {
  if (config.resnet()) {  // every frame on its own: [B, T, M * 4] -> [B, T, J, 9]
    const auto B = input.size(0), T = input.size(1);
    auto h = torch::relu(resnet_in->forward(input.reshape({B, T, -1})));
    for (const auto& block : *resnet_blocks) h = h + block->as<nn::SequentialImpl>()->forward(h);
    return head->forward(h).view({B, T, config.joints, 9});
  }
  const int L = config.stages, blocks = config.blocks;
  // [B, T, M, D]: the token, its slot, and when (window models) or how the frame moved (causal)
  auto h = embed->forward(input) + marker_embedding +
           (config.causal ? step_embed->forward(anchor_step).unsqueeze(2) : time_embedding);
  const auto B = input.size(0);
  auto features = [&](const torch::Tensor& given, int count) {
    return given.defined() ? given : torch::zeros({B, count, 3}, input.options());
  };
  if (config.actor) h = h + actor_marker_mlp->forward(features(actor_markers, config.markers)).unsqueeze(1);
  std::vector<torch::Tensor> stage_out;
  for (int l = 0; l < L; ++l) {
    for (int b = 0; b < blocks; ++b) h = encoder[l * blocks + b]->as<DestBlockImpl>()->forward(h);
    stage_out.push_back(h);
  }
  // Token axis marker -> joint: [B, T, M, D] -> [B, T, D, M] -> Linear -> [B, T, J, D].
  auto to_joints = [](nn::LinearImpl& lin, const torch::Tensor& t) { return lin.forward(t.transpose(2, 3)).transpose(2, 3); };
  auto g = to_joints(*bottom_tokens, h);
  if (config.actor) g = g + actor_bone_mlp->forward(features(actor_bones, config.joints)).unsqueeze(1);
  g = g + bottom_mlp->forward(g);
  for (int l = L - 1; l >= 0; --l) {
    g = g + to_joints(*skips[l]->as<nn::LinearImpl>(), stage_out[l]);
    for (int b = 0; b < blocks; ++b) g = decoder[l * blocks + b]->as<DestBlockImpl>()->forward(g);
  }
  const auto out = head->forward(g);
  return config.ablation == "quaternion" ? quaternion_to_joint_values(out) : out;
}

void UsolverNetImpl::use_fused_attention(bool on) {
  for (const auto& m : modules(/*include_self=*/false))
    if (auto* a = m->as<SelfAttentionImpl>()) a->fused = on;
}

std::vector<torch::Tensor> UsolverNetImpl::alphas() const {
  std::vector<torch::Tensor> out;
  if (config.resnet()) return out;
  for (const auto& list : {encoder, decoder})
    for (const auto& m : *list)
      if (m->as<DestBlockImpl>()->alpha_logit.defined()) out.push_back(m->as<DestBlockImpl>()->alpha());
  return out;
}

Centred centre_window(const torch::Tensor& x_mm, const torch::Tensor& observed) {
  const auto mask = observed.to(torch::kFloat).unsqueeze(-1);  // [B, T, M, 1]
  const auto count = mask.sum({1, 2}).clamp_min(1.0);          // [B, 1]
  const auto centre = ((x_mm * mask).sum({1, 2}) / count).unsqueeze(1);  // [B, 1, 3]
  const auto rel = (x_mm - centre.unsqueeze(2)) * mask / 1000.0;
  return {torch::cat({rel, mask}, -1), centre, {}};
}

Centred centre_frames(const torch::Tensor& x_mm, const torch::Tensor& observed) {
  const auto x = x_mm.contiguous(), obs = observed.contiguous();
  const auto B = x.size(0), T = x.size(1), M = x.size(2);
  auto centre = torch::empty({B, T, 3}), step = torch::empty({B, T, 3});
  const float* px = x.data_ptr<float>();
  const std::uint8_t* po = obs.data_ptr<std::uint8_t>();
  float *pc = centre.data_ptr<float>(), *ps = step.data_ptr<float>();
  for (std::int64_t b = 0; b < B; ++b) {
    AnchorTracker tracker;
    for (std::int64_t t = 0; t < T; ++t) {
      const auto f = b * T + t;
      tracker.next(px + f * M * 3, po + f * M, static_cast<int>(M));
      for (int a = 0; a < 3; ++a) {
        pc[f * 3 + a] = tracker.anchor_mm()[a];
        ps[f * 3 + a] = tracker.step_mm()[a] * kAnchorStepScale;
      }
    }
  }
  const auto mask = obs.to(torch::kFloat).unsqueeze(-1);
  const auto rel = (x - centre.unsqueeze(2)) * mask / 1000.0;
  return {torch::cat({rel, mask}, -1), centre, step};
}

Centred centre_input(const NetworkConfig& config, const torch::Tensor& x_mm, const torch::Tensor& observed) {
  // The per-frame baseline sees one frame at a time, so its centre is that frame's own.
  return config.causal || config.resnet() ? centre_frames(x_mm, observed) : centre_window(x_mm, observed);
}

torch::Tensor to_centred(const torch::Tensor& y_mm, const torch::Tensor& centre) {
  using torch::indexing::Slice;
  auto y = y_mm.clone();
  y.index_put_({"...", Slice(6, 9)}, (y_mm.index({"...", Slice(6, 9)}) - centre.unsqueeze(2)) / 1000.0);
  return y;
}

torch::Tensor from_centred(const torch::Tensor& y, const torch::Tensor& centre) {
  using torch::indexing::Slice;
  return torch::cat({y.index({"...", Slice(0, 6)}), y.index({"...", Slice(6, 9)}) * 1000.0 + centre.unsqueeze(2)}, -1);
}

Loss usolver_loss(const torch::Tensor& y, const torch::Tensor& target, double acc_weight) {
  using torch::indexing::Slice;
  auto accel = [](const torch::Tensor& v) {
    return v.index({Slice(), Slice(2, torch::indexing::None)}) - 2 * v.index({Slice(), Slice(1, -1)}) +
           v.index({Slice(), Slice(0, -2)});
  };
  Loss l;
  l.l1 = torch::l1_loss(y, target);
  l.acc = torch::l1_loss(accel(y), accel(target));
  l.total = (1 - acc_weight) * l.l1 + acc_weight * l.acc;
  return l;
}

}  // namespace usolver::network
