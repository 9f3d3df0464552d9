#pragma once
// A tiny model description for the network tests: 4 markers A-D, 2 joints, d_model 8, 2 heads,
// 2 stages; causal ones look back 5 frames with a MAN over 3.
#include "usolver/network/model_info.hpp"

namespace usolver::test {

inline network::ModelInfo tiny_model_info(int frames, bool causal) {
  network::ModelInfo info;
  info.config = {frames, 4, 2, 8, 2, 2, 1, 2};
  info.config.causal = causal;
  info.config.lookback = 5;
  info.config.man_kernel = 3;
  info.markers = {"A", "B", "C", "D"};
  info.joints = {"root", "head"};
  info.parents = {-1, 0};
  info.rest_offsets_mm = {0, 0, 0, 0, 0, 500};
  info.skeleton_profile = "cmu-asf-23";  // installed names: a model must name a layout this installation has
  info.layout = "cmu41";
  return info;
}

}  // namespace usolver::test
