#pragma once
// A minimal PNG reader for tests (8-bit RGB / RGBA, non-interlaced: what Chromium writes), to
// check that a rendered page is not blank.
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace usolver::test {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
  const std::uint8_t* pixel(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

inline RgbImage read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto be32 = [&](std::size_t at) { return std::uint32_t(d[at]) << 24 | std::uint32_t(d[at + 1]) << 16 | std::uint32_t(d[at + 2]) << 8 | d[at + 3]; };
  if (d.size() < 33 || d[1] != 'P' || d[2] != 'N' || d[3] != 'G') throw std::runtime_error(path + ": not a PNG");
  RgbImage img;
  int channels = 0;
  std::vector<std::uint8_t> z;
  for (std::size_t at = 8; at + 8 <= d.size();) {
    const auto len = be32(at);
    const std::string type(d.begin() + static_cast<std::ptrdiff_t>(at + 4), d.begin() + static_cast<std::ptrdiff_t>(at + 8));
    const std::size_t body = at + 8;
    if (type == "IHDR") {
      img.width = static_cast<int>(be32(body));
      img.height = static_cast<int>(be32(body + 4));
      if (d[body + 8] != 8 || d[body + 12] != 0 || (d[body + 9] != 2 && d[body + 9] != 6))
        throw std::runtime_error(path + ": only 8-bit non-interlaced RGB(A) is supported");
      channels = d[body + 9] == 6 ? 4 : 3;
    } else if (type == "IDAT") {
      z.insert(z.end(), d.begin() + static_cast<std::ptrdiff_t>(body), d.begin() + static_cast<std::ptrdiff_t>(body + len));
    }
    at = body + len + 4;  // + CRC
  }
  const std::size_t stride = static_cast<std::size_t>(img.width) * channels;
  std::vector<std::uint8_t> raw((stride + 1) * static_cast<std::size_t>(img.height));
  uLongf raw_len = raw.size();
  if (uncompress(raw.data(), &raw_len, z.data(), z.size()) != Z_OK || raw_len != raw.size())
    throw std::runtime_error(path + ": bad image data");
  std::vector<std::uint8_t> prev(stride, 0), cur(stride);
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* line = &raw[static_cast<std::size_t>(y) * (stride + 1)];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? cur[i - channels] : 0, b = prev[i],
                c = i >= static_cast<std::size_t>(channels) ? prev[i - channels] : 0;
      int pred = 0;
      switch (line[0]) {
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: break;
      }
      cur[i] = static_cast<std::uint8_t>(line[1 + i] + pred);
    }
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k) img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3 + k] = cur[static_cast<std::size_t>(x) * channels + k];
    prev.swap(cur);
  }
  return img;
}

}  // namespace usolver::test
