#include "usolver/network/streaming_model.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/SpecialFunctions>  // the vectorised erf of GELU
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "usolver/network/model_metadata.hpp"
#include "usolver/network/frame_anchor.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::network {
namespace stream_impl {

using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVec = Eigen::Matrix<float, 1, Eigen::Dynamic>;

struct Linear {  // y = x w^T + b, w [out, in] as LibTorch stores it
  Mat w;
  RowVec b;
};
struct Norm {
  RowVec gamma, beta;
};

struct Block {
  Norm norm1, norm2;
  Linear spatial_qkv, spatial_out, temporal_qkv, temporal_out, man1, man2, ffn1, ffn2;
  Mat temporal_bias;  // [heads, lookback]
  float alpha = 0;    // sigmoid(alpha_logit)
};

// Scratch for one frame's N tokens (N = M in the encoder, J in the decoder).
struct TokenScratch {
  TokenScratch(int N, const NetworkConfig& c)
      : h(N, c.d_model), qkv(N, 3 * c.d_model), attn(N, c.d_model), s(N, c.d_model), t(N, c.d_model),
        scores(N, N), man_weights(2 * c.man_kernel, c.man_kernel), man_hidden(N * c.d_model, 2 * c.man_kernel),
        man_out(N * c.d_model, 1), ffn_hidden(N, c.ffn_factor * c.d_model), slot_scores(N * c.heads, c.lookback),
        slot_bias(c.heads, c.lookback) {}
  Mat h, qkv, attn, s, t, scores, man_weights, man_hidden, man_out, ffn_hidden;
  Mat slot_scores;  // [N * heads, lookback]: token n's head h in row n * heads + h
  Mat slot_bias;    // [heads, lookback]
};

struct BlockState {
  BlockState(int N, const NetworkConfig& c)
      : keys(Mat::Zero(N * c.d_model, c.lookback)), values(Mat::Zero(N * c.d_model, c.lookback)),
        man_inputs(Mat::Zero(N * c.d_model, c.man_kernel)) {}
  // [N * D, lookback]: token n's channel c in row n * D + c, frame f in column f % lookback, so
  // that the loops over the lookback run along contiguous memory
  Mat keys, values;
  Mat man_inputs;  // [N * D, man_kernel]: frame f's temporal-attention output in column f % man_kernel
};

}  // namespace stream_impl

using namespace stream_impl;

struct StreamingModel::Weights {
  Linear embed, step_embed, bottom_tokens, bottom1, bottom2, head;
  Linear actor_marker1, actor_marker2, actor_bone1, actor_bone2;  // actor models only
  Mat marker_embedding;  // [M, D]
  std::vector<Block> encoder, decoder;
  std::vector<Linear> skips;
};

namespace {

class Reader {
 public:
  Reader(const std::string& path, const TensorFile& f) : path_(path), f_(f) {}
  Mat matrix(const std::string& name, std::int64_t rows, std::int64_t cols, bool vector = false) {
    const auto it = f_.tensors.find(name);
    if (it == f_.tensors.end()) throw BadInputError(path_ + ": the model file lacks tensor " + name);
    const std::vector<std::int64_t> want = vector ? std::vector<std::int64_t>{cols} : std::vector<std::int64_t>{rows, cols};
    if (it->second.shape != want)
      throw BadInputError(path_ + ": tensor " + name + " has the wrong shape for the model's config");
    ++used_;
    return Eigen::Map<const Mat>(it->second.values.data(), rows, cols);
  }
  /// Tensors read so far: after reading the whole network, any others are foreign to it.
  std::size_t used() const { return used_; }
  RowVec vector(const std::string& name, std::int64_t n) { return matrix(name, 1, n, true); }
  Linear linear(const std::string& name, std::int64_t out, std::int64_t in) {
    return {matrix(name + ".weight", out, in), vector(name + ".bias", out)};
  }
  Norm norm(const std::string& name, std::int64_t n) { return {vector(name + ".weight", n), vector(name + ".bias", n)}; }
  Block block(const std::string& p, const NetworkConfig& c) {
    const int D = c.d_model, k = c.man_kernel;
    Block b;
    b.norm1 = norm(p + "norm1", D);
    b.norm2 = norm(p + "norm2", D);
    b.spatial_qkv = linear(p + "spatial.qkv", 3 * D, D);
    b.spatial_out = linear(p + "spatial.out", D, D);
    b.temporal_qkv = linear(p + "temporal.qkv", 3 * D, D);
    b.temporal_out = linear(p + "temporal.out", D, D);
    b.man1 = linear(p + "man.fc1", 2 * k, k);
    b.man2 = linear(p + "man.fc2", 1, 2 * k);
    b.ffn1 = linear(p + "ffn.0", c.ffn_factor * D, D);
    b.ffn2 = linear(p + "ffn.2", D, c.ffn_factor * D);
    b.temporal_bias = matrix(p + "temporal_bias", c.heads, c.lookback);
    b.alpha = 1.f / (1.f + std::exp(-vector(p + "alpha_logit", 1)(0)));
    return b;
  }

 private:
  const std::string& path_;
  const TensorFile& f_;
  std::size_t used_ = 0;
};

void add_bias(Mat& y, const RowVec& b) { y.rowwise() += b; }

void gelu(Mat& x) { x.array() = 0.5f * x.array() * (1.f + (x.array() * 0.70710678f).erf()); }

void layer_norm(const Mat& x, const Norm& n, Mat& out) {
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const float mean = x.row(r).mean();
    const float var = (x.row(r).array() - mean).square().mean();
    out.row(r) = ((x.row(r).array() - mean) / std::sqrt(var + 1e-5f)).matrix().cwiseProduct(n.gamma) + n.beta;
  }
}

// Softmax of each row, in place, row by row: a row-major row is contiguous, so each is one
// vectorised pass.
void softmax_rows(Mat& x) {
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    auto row = x.row(r).array();
    row = (row - row.maxCoeff()).exp();
    row *= 1.f / row.sum();
  }
}

}  // namespace


struct StreamState::Buffers {
  Buffers(const StreamingModel& m)
      : config(m.info().config), enc(config.markers, config), dec(config.joints, config),
        tokens(config.markers, 4), x(config.markers, config.d_model), g(config.joints, config.d_model),
        skip(config.joints, config.d_model), bottom_hidden(config.joints, 2 * config.d_model),
        out(config.joints, 9), step(1, 3), step_feature(1, config.d_model),
        actor_marker_term(Mat::Zero(config.markers, config.d_model)), actor_bone_term(Mat::Zero(config.joints, config.d_model)) {
    for (int i = 0; i < config.stages * config.blocks; ++i) {
      encoder.emplace_back(config.markers, config);
      decoder.emplace_back(config.joints, config);
    }
    for (int l = 0; l < config.stages; ++l) stage_out.emplace_back(config.markers, config.d_model);
  }
  NetworkConfig config;
  AnchorTracker anchor;
  std::int64_t frames = 0;
  std::vector<BlockState> encoder, decoder;
  TokenScratch enc, dec;
  Mat tokens, x, g, skip, bottom_hidden, out, step, step_feature;
  Mat actor_marker_term, actor_bone_term;  // actor models: the actor MLPs' outputs, per marker and per joint
  std::vector<Mat> stage_out;
};

namespace {

// One DeST block on the newest frame's tokens x [N, D], in place (unet.cpp's DestBlockImpl with
// the causal temporal attention and MAN evaluated for the last frame only).
void block_step(const Block& b, BlockState& st, TokenScratch& s, Mat& x, std::int64_t frame, const NetworkConfig& c) {
  const int N = static_cast<int>(x.rows()), D = c.d_model, H = c.heads, dh = D / H, W = c.lookback, K = c.man_kernel;
  const float scale = 1.f / std::sqrt(static_cast<float>(dh));
  layer_norm(x, b.norm1, s.h);

  // Spatial attention among this frame's tokens.
  s.qkv.noalias() = s.h * b.spatial_qkv.w.transpose();
  add_bias(s.qkv, b.spatial_qkv.b);
  for (int hd = 0; hd < H; ++hd) {
    // Scaled apart: a scaled product expression is evaluated into a heap temporary.
    s.scores.noalias() = s.qkv.middleCols(hd * dh, dh) * s.qkv.middleCols(D + hd * dh, dh).transpose();
    s.scores *= scale;
    softmax_rows(s.scores);
    s.attn.middleCols(hd * dh, dh).noalias() = s.scores * s.qkv.middleCols(2 * D + hd * dh, dh);
  }
  s.s.noalias() = s.attn * b.spatial_out.w.transpose();
  add_bias(s.s, b.spatial_out.b);

  // Temporal attention: each token's query against its own keys of the last W frames, kept in
  // ring columns (slot = frame % W); the relative-position bias is laid out by slot once per
  // frame, and slots of frames before the stream's first get -inf.
  s.qkv.noalias() = s.h * b.temporal_qkv.w.transpose();
  add_bias(s.qkv, b.temporal_qkv.b);
  const int slot = static_cast<int>(frame % W);
  for (int n = 0; n < N; ++n) {
    st.keys.col(slot).segment(n * D, D) = s.qkv.row(n).segment(D, D).transpose();
    st.values.col(slot).segment(n * D, D) = s.qkv.row(n).segment(2 * D, D).transpose();
  }
  for (int r = 0; r < W; ++r) {
    const std::int64_t lag = ((slot - r) % W + W) % W;
    for (int hd = 0; hd < H; ++hd)
      s.slot_bias(hd, r) = lag <= frame ? b.temporal_bias(hd, lag) : -std::numeric_limits<float>::infinity();
  }
  // Every (token, head) at once, in plain loops along the lookback: per pair the products are
  // 1 x dh by dh x W, too small for a matrix-product call to pay off.
  for (int n = 0; n < N; ++n) {
    const float* q = s.qkv.row(n).data();
    for (int hd = 0; hd < H; ++hd) {
      float* scores = s.slot_scores.row(n * H + hd).data();
      const float* bias = s.slot_bias.row(hd).data();
      for (int r = 0; r < W; ++r) scores[r] = bias[r];
      for (int i = hd * dh; i < (hd + 1) * dh; ++i) {
        const float qi = q[i] * scale;
        const float* k = st.keys.row(n * D + i).data();
        for (int r = 0; r < W; ++r) scores[r] += qi * k[r];
      }
    }
  }
  softmax_rows(s.slot_scores);
  for (int n = 0; n < N; ++n)
    for (int i = 0; i < D; ++i) {
      const float* p = s.slot_scores.row(n * H + i / dh).data();
      const float* v = st.values.row(n * D + i).data();
      float sum = 0;
#pragma omp simd reduction(+ : sum)
      for (int r = 0; r < W; ++r) sum += p[r] * v[r];
      s.attn(n, i) = sum;
    }
  s.t.noalias() = s.attn * b.temporal_out.w.transpose();
  add_bias(s.t, b.temporal_out.b);

  // Causal MAN over each (token, channel)'s last K temporal outputs, oldest first; columns of frames
  // before the stream's first are still the zeros reset() left, LibTorch's zero padding.
  // The ring is multiplied as it lies, with fc1's columns (oldest frame first) permuted to the
  // ring's order, rather than gathered into a window: a copy of N * D * K floats saved per block.
  st.man_inputs.col(frame % K) = Eigen::Map<const Eigen::VectorXf>(s.t.data(), N * D);
  for (int i = 0; i < K; ++i) {
    const std::int64_t f = frame - K + 1 + i;
    s.man_weights.col(static_cast<int>(((f % K) + K) % K)) = b.man1.w.col(i);
  }
  s.man_hidden.noalias() = st.man_inputs * s.man_weights.transpose();
  add_bias(s.man_hidden, b.man1.b);
  gelu(s.man_hidden);
  s.man_out.noalias() = s.man_hidden * b.man2.w.transpose();
  s.man_out.array() += b.man2.b(0);

  // Mix, residual, feed-forward.
  x += (1 - b.alpha) * s.s + b.alpha * (s.t + Eigen::Map<const Mat>(s.man_out.data(), N, D));
  layer_norm(x, b.norm2, s.h);
  s.ffn_hidden.noalias() = s.h * b.ffn1.w.transpose();
  add_bias(s.ffn_hidden, b.ffn1.b);
  gelu(s.ffn_hidden);
  x.noalias() += s.ffn_hidden * b.ffn2.w.transpose();
  add_bias(x, b.ffn2.b);
}

// Linear over the token axis (marker -> joint): out[j] = sum_m w[j, m] in[m] + b[j].
void to_joints(const Linear& l, const Mat& in, Mat& out) {
  out.noalias() = l.w * in;
  out.colwise() += l.b.transpose();
}

}  // namespace

StreamingModel::StreamingModel(ModelInfo info, std::unique_ptr<Weights> w) : info_(std::move(info)), weights_(std::move(w)) {}
StreamingModel::StreamingModel(StreamingModel&&) noexcept = default;
StreamingModel& StreamingModel::operator=(StreamingModel&&) noexcept = default;
StreamingModel::~StreamingModel() = default;
const ModelInfo& StreamingModel::info() const { return info_; }

double StreamingModel::flops_per_frame() const {
  const auto& c = info_.config;
  const double D = c.d_model, W = c.lookback, k = c.man_kernel, F = c.ffn_factor * D, M = c.markers, J = c.joints;
  auto block = [&](double N) {
    return 2 * N * D * 3 * D * 2        // spatial and temporal q, k, v
           + 2 * N * D * D * 2          // their output projections
           + 2 * 2 * N * N * D          // spatial scores and mix
           + 2 * 2 * N * W * D          // temporal scores and mix
           + 2 * N * D * (k * 2 * k + 2 * k)  // MAN
           + 2 * 2 * N * D * F;         // feed-forward
  };
  const double blocks = c.stages * c.blocks;
  return 2 * M * (4 + 3) * D + blocks * (block(M) + block(J)) + 2 * J * M * D * (1 + c.stages) + 2 * 2 * J * D * 2 * D +
         2 * J * D * 9;
}

bool StreamingModel::is_causal_model(const std::string& path) {
  try {
    return read_model_info(path, read_safetensors(path)).config.causal;
  } catch (const BadInputError&) {
    return false;
  }
}

StreamingModel StreamingModel::load(const std::string& path) {
  const TensorFile f = read_safetensors(path);
  ModelInfo info = read_model_info(path, f);
  const auto& c = info.config;
  if (!c.causal)
    throw BadInputError(path + ": a window model (not causal); only a causal model (usolver-train --causal) solves frame by frame");
  Reader r(path, f);
  auto w = std::make_unique<Weights>();
  const int D = c.d_model, M = c.markers, J = c.joints;
  w->embed = r.linear("embed", D, 4);
  w->step_embed = r.linear("step_embed", D, 3);
  w->marker_embedding = r.matrix("marker_embedding", M, D);
  w->bottom_tokens = r.linear("bottom_tokens", J, M);
  w->bottom1 = r.linear("bottom_mlp.0", 2 * D, D);
  w->bottom2 = r.linear("bottom_mlp.2", D, 2 * D);
  w->head = r.linear("head", 9, D);
  for (int i = 0; i < c.stages * c.blocks; ++i) {
    w->encoder.push_back(r.block("encoder." + std::to_string(i) + ".", c));
    w->decoder.push_back(r.block("decoder." + std::to_string(i) + ".", c));
  }
  for (int l = 0; l < c.stages; ++l) w->skips.push_back(r.linear("skips." + std::to_string(l), J, M));
  if (c.actor) {
    w->actor_marker1 = r.linear("actor_marker_mlp.0", D, 3);
    w->actor_marker2 = r.linear("actor_marker_mlp.2", D, D);
    w->actor_bone1 = r.linear("actor_bone_mlp.0", D, 3);
    w->actor_bone2 = r.linear("actor_bone_mlp.2", D, D);
  }
  if (f.tensors.size() != r.used())
    throw BadInputError(path + ": the model file has " + std::to_string(f.tensors.size()) + " tensors, a causal model of this config " +
                        std::to_string(r.used()) + " (a different architecture?)");
  return StreamingModel(std::move(info), std::move(w));
}

StreamState::StreamState(const StreamingModel& model) : buffers_(std::make_unique<Buffers>(model)) {
  if (model.info().config.actor) set_stream_actor(model, *this, template_actor(model.info()));
}

void set_stream_actor(const StreamingModel& model, StreamState& state, const ActorOffsets& actor) {
  const auto& info = model.info();
  const auto& w = *model.weights_;
  auto& b = *state.buffers_;
  if (!info.config.actor) throw BadInputError("this model takes no actor input (its config has no \"actor\")");
  Mat markers(info.config.markers, 3), bones(info.config.joints, 3);
  actor_features(info, actor, markers.data(), bones.data());
  auto mlp = [](const Linear& l1, const Linear& l2, const Mat& in, Mat& out) {
    Mat hidden = in * l1.w.transpose();
    add_bias(hidden, l1.b);
    gelu(hidden);
    out.noalias() = hidden * l2.w.transpose();
    add_bias(out, l2.b);
  };
  mlp(w.actor_marker1, w.actor_marker2, markers, b.actor_marker_term);
  mlp(w.actor_bone1, w.actor_bone2, bones, b.actor_bone_term);
}
StreamState::StreamState(StreamState&&) noexcept = default;
StreamState& StreamState::operator=(StreamState&&) noexcept = default;
StreamState::~StreamState() = default;
std::int64_t StreamState::frames_seen() const { return buffers_->frames; }

void StreamState::reset() {
  auto& b = *buffers_;
  b.anchor.reset();
  b.frames = 0;
  for (auto* list : {&b.encoder, &b.decoder})
    for (auto& s : *list) {
      s.keys.setZero();
      s.values.setZero();
      s.man_inputs.setZero();
    }
}

void solve_next_frame(const StreamingModel& model, StreamState& state, const float* positions_mm,
                      const std::uint8_t* observed, float* y) {
  const auto& w = *model.weights_;
  auto& b = *state.buffers_;
  const auto& c = b.config;
  const auto& mc = model.info().config;
  // A state sized for another model would read and write past its buffers: refuse it, by size.
  if (c.markers != mc.markers || c.joints != mc.joints || c.d_model != mc.d_model || c.stages != mc.stages ||
      c.blocks != mc.blocks || c.lookback != mc.lookback || c.man_kernel != mc.man_kernel)
    throw std::invalid_argument("solve_next_frame: the stream state was made for a model of " + std::to_string(c.markers) +
                                " markers, " + std::to_string(c.joints) + " joints, d_model " + std::to_string(c.d_model) +
                                "; expected this model's " + std::to_string(mc.markers) + ", " + std::to_string(mc.joints) +
                                ", " + std::to_string(mc.d_model));
  const int M = c.markers, J = c.joints, L = c.stages, blocks = c.blocks;
  const std::int64_t frame = b.frames;

  b.anchor.next(positions_mm, observed, M);
  const float* anchor = b.anchor.anchor_mm();
  for (int m = 0; m < M; ++m) {
    const bool seen = observed[m] != 0;
    for (int a = 0; a < 3; ++a) b.tokens(m, a) = seen ? (positions_mm[3 * m + a] - anchor[a]) / 1000.f : 0.f;
    b.tokens(m, 3) = seen ? 1.f : 0.f;
  }
  for (int a = 0; a < 3; ++a) b.step(0, a) = b.anchor.step_mm()[a] * kAnchorStepScale;
  b.x.noalias() = b.tokens * w.embed.w.transpose();
  b.x += w.marker_embedding;
  b.step_feature.noalias() = b.step * w.step_embed.w.transpose();
  b.step_feature.row(0) += w.embed.b + w.step_embed.b;
  b.x.rowwise() += b.step_feature.row(0);
  if (c.actor) b.x += b.actor_marker_term;

  for (int l = 0; l < L; ++l) {
    for (int k = 0; k < blocks; ++k) block_step(w.encoder[l * blocks + k], b.encoder[l * blocks + k], b.enc, b.x, frame, c);
    b.stage_out[l] = b.x;
  }
  to_joints(w.bottom_tokens, b.x, b.g);
  if (c.actor) b.g += b.actor_bone_term;
  b.bottom_hidden.noalias() = b.g * w.bottom1.w.transpose();
  add_bias(b.bottom_hidden, w.bottom1.b);
  gelu(b.bottom_hidden);
  b.g.noalias() += b.bottom_hidden * w.bottom2.w.transpose();
  add_bias(b.g, w.bottom2.b);
  for (int l = L - 1; l >= 0; --l) {
    to_joints(w.skips[l], b.stage_out[l], b.skip);
    b.g += b.skip;
    for (int k = 0; k < blocks; ++k) block_step(w.decoder[l * blocks + k], b.decoder[l * blocks + k], b.dec, b.g, frame, c);
  }
  b.out.noalias() = b.g * w.head.w.transpose();
  add_bias(b.out, w.head.b);
  for (int j = 0; j < J; ++j) {
    for (int v = 0; v < 6; ++v) y[j * 9 + v] = b.out(j, v);
    for (int a = 0; a < 3; ++a) y[j * 9 + 6 + a] = b.out(j, 6 + a) * 1000.f + anchor[a];
  }
  ++b.frames;
}

}  // namespace usolver::network
