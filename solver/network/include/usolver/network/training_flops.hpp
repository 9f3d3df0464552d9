#pragma once
#include "usolver/network/network_config.hpp"

namespace usolver::network {

/// Floating-point operations (a multiply-add counts 2) of one training window through U-Solver:
/// the forward pass's matrix products (every linear layer, the attention scores and their
/// weighting of the values, the MAN's per-channel layers) times 3 for forward + backward (the
/// backward pass does two products per forward one). Softmax, layer norm, GELU, the loss and
/// Adam are left out: they are memory traffic, not arithmetic. docs/network.md writes it out.
double training_flops_per_window(const NetworkConfig& config);

}  // namespace usolver::network
