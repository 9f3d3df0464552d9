// The QTM RT stream on any bytes: cut into packets (in two reads, split at the first byte's
// value), each data packet decoded, each XML packet's labels read.
#include <cstdint>
#include <string>

#include "usolver/capture/qtm_packet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace usolver;
  QtmStream stream;
  const std::size_t split = size ? data[0] % (size + 1) : 0;
  stream.feed(data, split);
  QtmPacket p;
  QtmFrame f;
  std::string error;
  auto drain = [&] {
    while (stream.next(p)) {
      if (p.type == QtmType::data) (void)decode_qtm_frame(p.body.data(), p.body.size(), f);
      if (p.type == QtmType::xml) (void)qtm_labels(p.text(), error);
    }
  };
  drain();
  stream.feed(data + split, size - split);
  drain();
  (void)decode_qtm_frame(data, size, f);
  (void)qtm_labels(std::string(reinterpret_cast<const char*>(data), size), error);
  return 0;
}
