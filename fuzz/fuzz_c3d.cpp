// The C3D reader on any bytes: a take or a BadInputError, never a crash, hang or leak.
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/replay/c3d_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto take = usolver::read_c3d(usolver::fuzz::input_file(data, size, ".c3d"));
    // What the tools do next with a take: walk every point.
    float sum = 0;
    for (std::int64_t f = 0; f < take.frame_count; ++f)
      for (int p = 0; p < take.point_count; ++p)
        if (take.is_valid(f, p)) sum += take.position(f, p)[0];
    (void)sum;
  } catch (const usolver::BadInputError&) {
  }
  return 0;
}
