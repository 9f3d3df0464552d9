// The NatNet decoder on any bytes, read as every bitstream usolver-live meets (3.0, 4.0, 4.1),
// and what decodes turned into MarkerFrames against a model definition decoded from the same bytes.
#include <cstdint>
#include <vector>

#include "usolver/capture/natnet_message.hpp"
#include "usolver/capture/natnet_subjects.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace usolver;
  static NatNetSubjects subjects;
  std::vector<MarkerFrame> out;
  for (const NatNetVersion v : {NatNetVersion{3, 0}, NatNetVersion{4, 0}, NatNetVersion{4, 1}}) {
    NatNetMessage m;
    const auto r = decode_natnet(data, size, v, m);
    if (!r.ok()) continue;
    if (r.consumed != size) __builtin_trap();  // the decoder's promise: a message is the whole datagram
    if (const auto* model = std::get_if<NatNetModelDef>(&m)) subjects = NatNetSubjects(*model);
    if (const auto* f = std::get_if<NatNetFrame>(&m)) {
      subjects.to_marker_frames(*f, NatNetUp::y, 0, 120.f, out);
      const auto again = encode_natnet(*f, v);  // what decodes re-encodes
      NatNetMessage back;
      if (!decode_natnet(again.data(), again.size(), v, back).ok()) __builtin_trap();
    }
  }
  return 0;
}
