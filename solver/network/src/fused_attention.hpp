#pragma once
// Multi-head self-attention as one LibTorch autograd function with a hand-written backward pass:
// the training fast path's hot pair (scores and their softmax over 32-64 tokens). Each sequence
// and head is a few small products done in place in Eigen, instead of LibTorch's permutes,
// batched GEMM calls of 8-wide matrices, a softmax kernel and their autograd graph.
#include <torch/torch.h>

namespace usolver::network {

/// qkv [N, S, 3D] (the qkv projection's output, q | k | v, heads of D / heads each), bias
/// [heads, S, S] added to the scores before the softmax (-inf masks) or undefined -> [N, S, D],
/// the heads side by side. Equal to SelfAttentionImpl's reference path before its output
/// projection (test: FusedAttention.*), gradients to qkv and bias included. Float, CPU.
torch::Tensor fused_attention(const torch::Tensor& qkv, const torch::Tensor& bias, std::int64_t heads);

}  // namespace usolver::network
