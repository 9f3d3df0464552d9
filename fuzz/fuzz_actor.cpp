// The actor file loader on any bytes: an actor a solver's skeleton can take, or a BadInputError.
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/fit/actor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace usolver;
  try {
    const fit::Actor a = fit::load_actor(fuzz::input_file(data, size, ".json"));
    const fit::KinematicBody body = fit::body_for(a, a.joints, a.body.parents, a.markers, a.body, "fuzz");
    (void)body;
  } catch (const BadInputError&) {
  }
  return 0;
}
