// The recording reader on any bytes: messages, then the end or a BadInputError.
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/replay/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    usolver::RecordingReader reader(usolver::fuzz::input_file(data, size, ".usrec"));
    usolver::RecordedMessage m;
    while (reader.next(m)) {
    }
  } catch (const usolver::BadInputError&) {
  }
  return 0;
}
