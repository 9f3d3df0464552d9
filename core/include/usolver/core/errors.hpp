#pragma once
#include <stdexcept>

namespace usolver {

/// Set-up problems, each mapped to its own exit code by the executables.
struct BadInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct BindError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace usolver
