#include "usolver/wire/skeleton_definition.hpp"

#include <cstring>
#include <string_view>

namespace usolver {
namespace {
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void str(std::string_view s) {
    bytes(s.data(), s.size());
    bytes("\0", 1);  // separator, so ("ab","c") and ("a","bc") differ
  }
};
}  // namespace

std::uint64_t skeleton_version(const SkeletonDefinition& d) {
  Fnv1a f;
  f.str(d.subject);
  f.str(d.solver);
  for (const auto& n : d.joint_names) f.str(n);
  for (auto p : d.parents) f.bytes(&p, sizeof p);
  for (const auto& o : d.rest_offsets) f.bytes(&o, sizeof o);
  f.str(d.length_unit);
  f.str(d.up_axis);
  f.str(d.handedness);
  f.str(d.profile);
  return f.h;
}

}  // namespace usolver
