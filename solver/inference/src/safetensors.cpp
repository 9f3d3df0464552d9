#include "usolver/network/safetensors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <tuple>

#include "usolver/core/errors.hpp"

namespace usolver::network {

TensorFile read_safetensors(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw BadInputError(path + ": cannot open the model file");
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  auto fail = [&](const std::string& what) -> void { throw BadInputError(path + ": not a usable safetensors file: " + what); };
  if (size < 8) fail("expected at least 8 bytes, got " + std::to_string(size));
  unsigned char len_bytes[8];
  in.read(reinterpret_cast<char*>(len_bytes), 8);
  std::uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | len_bytes[i];
  if (header_len == 0 || header_len > size - 8 || header_len > (100u << 20))
    fail("header length " + std::to_string(header_len) + " does not fit a file of " + std::to_string(size) + " bytes");
  std::string header(header_len, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header_len));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(header);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("header is not JSON (") + e.what() + ")");
  }
  if (!j.is_object()) fail("header is not a JSON object");
  const std::uint64_t data_size = size - 8 - header_len;
  std::vector<char> data(data_size);
  in.read(data.data(), static_cast<std::streamsize>(data_size));
  if (!in) fail("could not read " + std::to_string(data_size) + " bytes of tensor data");
  TensorFile out;
  std::vector<std::tuple<std::uint64_t, std::uint64_t, std::string>> ranges;  // each tensor's bytes
  for (const auto& [name, v] : j.items()) {
    if (name == "__metadata__") {
      if (!v.is_object()) fail("__metadata__ is not an object");
      for (const auto& [k, s] : v.items()) {
        if (!s.is_string()) fail("__metadata__." + k + " is not a string");
        out.metadata[k] = s.get<std::string>();
      }
      continue;
    }
    try {
      const auto dtype = v.at("dtype").get<std::string>();
      if (dtype != "F32") fail("tensor " + name + ": expected dtype F32, got " + dtype);
      for (const char* key : {"shape", "data_offsets"})
        for (const auto& n : v.at(key))
          if (!n.is_number_integer()) fail("tensor " + name + ": expected integers in " + key + ", got " + n.dump());
      TensorData t;
      t.shape = v.at("shape").get<std::vector<std::int64_t>>();
      const auto offsets = v.at("data_offsets").get<std::vector<std::uint64_t>>();
      std::uint64_t count = 1;
      for (auto d : t.shape) {
        if (d < 0) fail("tensor " + name + ": negative dimension");
        // A product that overflows could wrap to match the byte count below.
        if (d > 0 && count > std::numeric_limits<std::uint64_t>::max() / 4 / static_cast<std::uint64_t>(d))
          fail("tensor " + name + ": a shape of more than 2^62 floats");
        count *= static_cast<std::uint64_t>(d);
      }
      if (offsets.size() != 2 || offsets[0] > offsets[1] || offsets[1] > data_size)
        fail("tensor " + name + ": data_offsets outside the " + std::to_string(data_size) + " bytes of data");
      if (offsets[1] - offsets[0] != count * 4)
        fail("tensor " + name + ": " + std::to_string(offsets[1] - offsets[0]) + " bytes for " + std::to_string(count) + " floats");
      t.values.resize(count);
      std::memcpy(t.values.data(), data.data() + offsets[0], count * 4);  // little-endian hosts only
      for (std::size_t k = 0; k < t.values.size(); ++k)
        if (!std::isfinite(t.values[k]))
          fail("tensor " + name + ": expected finite weights, got " + std::to_string(t.values[k]) + " at element " + std::to_string(k));
      ranges.push_back({offsets[0], offsets[1], name});
      out.tensors[name] = std::move(t);
    } catch (const nlohmann::json::exception& e) {
      fail("tensor " + name + ": expected dtype, shape and data_offsets (" + e.what() + ")");
    }
  }
  // Each tensor its own bytes: two that share data are a corrupt (or crafted) file.
  std::sort(ranges.begin(), ranges.end());
  for (std::size_t k = 1; k < ranges.size(); ++k)
    if (std::get<0>(ranges[k]) < std::get<1>(ranges[k - 1]))
      fail("tensors " + std::get<2>(ranges[k - 1]) + " and " + std::get<2>(ranges[k]) + " overlap in the data");
  return out;
}

void write_safetensors(const std::string& path, const TensorFile& file) {
  nlohmann::json j = nlohmann::json::object();
  j["__metadata__"] = file.metadata;
  std::uint64_t offset = 0;
  for (const auto& [name, t] : file.tensors) {
    const std::uint64_t bytes = t.values.size() * 4;
    j[name] = {{"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  std::string header = j.dump();
  header.append((8 - header.size() % 8) % 8, ' ');  // keeps the data 8-byte aligned
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw BadInputError(path + ": cannot write the model file");
    unsigned char len[8];
    for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>((static_cast<std::uint64_t>(header.size()) >> (8 * i)) & 0xff);
    out.write(reinterpret_cast<const char*>(len), 8);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    for (const auto& [name, t] : file.tensors)
      out.write(reinterpret_cast<const char*>(t.values.data()), static_cast<std::streamsize>(t.values.size() * 4));
    if (!out) throw BadInputError(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw BadInputError(path + ": cannot move the written file into place");
}

}  // namespace usolver::network
