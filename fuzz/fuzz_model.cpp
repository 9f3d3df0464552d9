// The model loader on any bytes: a streaming model that can solve a frame, or a BadInputError.
#include <cstdint>
#include <vector>

#include "fuzz_input_file.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/network/streaming_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace usolver::network;
  try {
    const auto model = StreamingModel::load(usolver::fuzz::input_file(data, size, ".safetensors"));
    const auto& c = model.info().config;
    StreamState state(model);
    std::vector<float> positions(static_cast<std::size_t>(c.markers) * 3, 100.f), y(static_cast<std::size_t>(c.joints) * 9);
    std::vector<std::uint8_t> observed(static_cast<std::size_t>(c.markers), 1);
    solve_next_frame(model, state, positions.data(), observed.data(), y.data());
  } catch (const usolver::BadInputError&) {
  }
  return 0;
}
