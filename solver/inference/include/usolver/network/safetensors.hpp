#pragma once
// The safetensors container (8-byte little-endian header length, a JSON header, raw tensors):
// portable across LibTorch versions and readable from Python. Float32 tensors only.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace usolver::network {

struct TensorData {
  std::vector<std::int64_t> shape;
  std::vector<float> values;  ///< row-major, product(shape) values
};

struct TensorFile {
  std::map<std::string, std::string> metadata;  ///< the header's "__metadata__" (string values)
  std::map<std::string, TensorData> tensors;
};

/// Throws BadInputError naming the file and what is wrong: truncated, a header that is not JSON
/// or overruns the file, a dtype other than F32, offsets outside the data or not matching the shape.
TensorFile read_safetensors(const std::string& path);
/// Writes atomically (a temporary file renamed into place), so a crash never leaves half a file.
void write_safetensors(const std::string& path, const TensorFile& file);

}  // namespace usolver::network
