#pragma once
#include <cstddef>
#include <cstdint>

namespace usolver {

/// A non-owning view of bytes; valid as long as its owner.
struct ByteView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

}  // namespace usolver
