#include "fused_attention.hpp"

#include <ATen/Parallel.h>

#include <Eigen/Dense>
#include <cmath>

namespace usolver::network {
namespace {

using Rows = Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0, Eigen::OuterStride<>>;
using ConstRows = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0, Eigen::OuterStride<>>;
using Square = Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

struct Shape {
  std::int64_t N, S, D, H, dh;
  float scale;
};

Shape shape_of(const torch::Tensor& qkv, std::int64_t heads) {
  const auto N = qkv.size(0), S = qkv.size(1), D = qkv.size(2) / 3;
  return {N, S, D, heads, D / heads, 1.0f / std::sqrt(static_cast<float>(D / heads))};
}

// Rows of a softmax in place; -inf entries become 0.
void softmax_rows(Square& p) {
  for (Eigen::Index r = 0; r < p.rows(); ++r) {
    auto row = p.row(r).array();
    row = (row - row.maxCoeff()).exp();
    row /= row.sum();
  }
}

struct FusedAttention : torch::autograd::Function<FusedAttention> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& qkv_in, const torch::Tensor& bias_in,
                               std::int64_t heads) {
    const auto qkv = qkv_in.contiguous();
    const bool with_bias = bias_in.numel() > 0;  // no bias: an empty tensor (1.13's Function takes no undefined input)
    const auto bias = bias_in.contiguous();
    const Shape s = shape_of(qkv, heads);
    auto out = torch::empty({s.N, s.S, s.D}, qkv.options());
    auto probs = torch::empty({s.N, s.H, s.S, s.S}, qkv.options());
    const float* x = qkv.data_ptr<float>();
    const float* b = with_bias ? bias.data_ptr<float>() : nullptr;
    float* o = out.data_ptr<float>();
    float* pr = probs.data_ptr<float>();
    at::parallel_for(0, s.N * s.H, 16, [&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) {
        const std::int64_t n = i / s.H, h = i % s.H;
        const float* base = x + n * s.S * 3 * s.D + h * s.dh;
        const ConstRows q(base, s.S, s.dh, Eigen::OuterStride<>(3 * s.D));
        const ConstRows k(base + s.D, s.S, s.dh, Eigen::OuterStride<>(3 * s.D));
        const ConstRows v(base + 2 * s.D, s.S, s.dh, Eigen::OuterStride<>(3 * s.D));
        Square p(pr + i * s.S * s.S, s.S, s.S);
        p.noalias() = s.scale * q * k.transpose();
        if (b) p += Square(const_cast<float*>(b) + h * s.S * s.S, s.S, s.S);
        softmax_rows(p);
        Rows(o + n * s.S * s.D + h * s.dh, s.S, s.dh, Eigen::OuterStride<>(s.D)).noalias() = p * v;
      }
    });
    ctx->save_for_backward({qkv, probs});
    ctx->saved_data["heads"] = heads;
    ctx->saved_data["bias"] = with_bias;
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx, torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto& qkv = saved[0];
    const auto& probs = saved[1];
    const std::int64_t heads = ctx->saved_data["heads"].toInt();
    const bool with_bias = ctx->saved_data["bias"].toBool();
    const auto grad_out = grads[0].contiguous();
    const Shape s = shape_of(qkv, heads);
    auto grad_qkv = torch::empty_like(qkv);
    // dS per sequence and head, summed over sequences for the bias afterwards.
    auto grad_scores = with_bias ? torch::empty_like(probs) : torch::Tensor();
    const float* x = qkv.data_ptr<float>();
    const float* pr = probs.data_ptr<float>();
    const float* go = grad_out.data_ptr<float>();
    float* gx = grad_qkv.data_ptr<float>();
    float* gs = with_bias ? grad_scores.data_ptr<float>() : nullptr;
    at::parallel_for(0, s.N * s.H, 16, [&](std::int64_t begin, std::int64_t end) {
      Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> local(s.S, s.S);
      for (std::int64_t i = begin; i < end; ++i) {
        const std::int64_t n = i / s.H, h = i % s.H;
        const std::int64_t offset = n * s.S * 3 * s.D + h * s.dh;
        const Eigen::OuterStride<> stride(3 * s.D);
        const ConstRows q(x + offset, s.S, s.dh, stride), k(x + offset + s.D, s.S, s.dh, stride), v(x + offset + 2 * s.D, s.S, s.dh, stride);
        const ConstRows dout(go + n * s.S * s.D + h * s.dh, s.S, s.dh, Eigen::OuterStride<>(s.D));
        const Square p(const_cast<float*>(pr) + i * s.S * s.S, s.S, s.S);
        Rows(gx + offset + 2 * s.D, s.S, s.dh, stride).noalias() = p.transpose() * dout;  // dV = P^T dO
        Square ds(gs ? gs + i * s.S * s.S : local.data(), s.S, s.S);
        ds.noalias() = dout * v.transpose();  // dP = dO V^T
        // Softmax backward: dS = P * (dP - rowsum(P * dP)).
        for (Eigen::Index r = 0; r < s.S; ++r) {
          const float dot = p.row(r).dot(ds.row(r));
          ds.row(r).array() = p.row(r).array() * (ds.row(r).array() - dot);
        }
        Rows(gx + offset, s.S, s.dh, stride).noalias() = s.scale * ds * k;                 // dQ
        Rows(gx + offset + s.D, s.S, s.dh, stride).noalias() = s.scale * ds.transpose() * q;  // dK
      }
    });
    return {grad_qkv, with_bias ? grad_scores.sum(0) : torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor fused_attention(const torch::Tensor& qkv, const torch::Tensor& bias, std::int64_t heads) {
  return FusedAttention::apply(qkv, bias.defined() ? bias : torch::empty({0}, qkv.options()), heads);
}

}  // namespace usolver::network
