#include "usolver/network/training_flops.hpp"

namespace usolver::network {

double training_flops_per_window(const NetworkConfig& c) {
  const double T = c.frames, D = c.d_model, M = c.markers, J = c.joints, f = c.ffn_factor, k = c.man_kernel;
  if (c.resnet()) return 3 * 2 * T * (4 * M * D + c.blocks * 2 * D * D + D * 9 * J);
  // One DeST block over N tokens a frame: spatial and temporal attention (qkv and out
  // projections, scores, weighted values), the MAN over each of the N * D channels, the FFN.
  auto block = [&](double N) {
    const double attention = 2 * (2 * T * N * 4 * D * D) + 4 * T * N * N * D + 4 * N * T * T * D;
    const double man = c.causal ? T * N * D * (4 * k * k + 4 * k) : 8 * T * T * N * D;
    return attention + man + 4 * f * T * N * D * D;
  };
  const double blocks = c.stages * c.blocks * (block(M) + block(J));
  const double around = 2 * T * M * 4 * D                 // marker embedding
                        + (c.causal ? 2 * T * 3 * D : 0)  // step embedding
                        + (1 + c.stages) * 2 * T * D * M * J  // marker -> joint token maps
                        + 8 * T * J * D * D               // bottom MLP
                        + 2 * T * J * D * 9;              // head
  return 3 * (blocks + around);
}

}  // namespace usolver::network
