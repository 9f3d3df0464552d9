#pragma once
// The shape of a U-Solver network (paper defaults where it gives them: L = 2 stages).
#include <string>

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

  std::string to_json() const;
  /// Throws BadInputError naming the field that is missing or out of range.
  static NetworkConfig from_json(const std::string& json);
  /// Throws BadInputError when d_model is not a multiple of heads or a size is not positive.
  void validate() const;
};

}  // namespace usolver::network
