// A minimal PNG reader for the tests (8-bit RGB, filter 0, as EncodePng writes): it checks the
// signature, every chunk's CRC (with its own bitwise CRC-32, not zlib's) and the header, and
// inflates the image data with zlib.
#ifndef GESIM_OUTPUT_PNG_TESTING_H_
#define GESIM_OUTPUT_PNG_TESTING_H_

#include <zlib.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gesim::output::testing {

struct DecodedPng {
  std::string error;  // empty when the file decoded
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  std::vector<std::string> chunks;  // types in order
};

inline std::uint32_t BitwiseCrc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

inline std::uint32_t Get32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

inline DecodedPng DecodePng(const std::string& png) {
  DecodedPng out;
  if (png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return out.error = "bad signature", out;
  std::string idat;
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const std::uint32_t length = Get32(png, at);
    if (at + 12 + length > png.size()) return out.error = "truncated chunk", out;
    const std::string type = png.substr(at + 4, 4);
    const std::string data = png.substr(at + 8, length);
    if (BitwiseCrc32(type + data) != Get32(png, at + 8 + length)) {
      return out.error = "bad CRC in " + type, out;
    }
    out.chunks.push_back(type);
    if (type == "IHDR") {
      out.width = static_cast<int>(Get32(data, 0));
      out.height = static_cast<int>(Get32(data, 4));
      if (data.substr(8) != std::string("\x08\x02\x00\x00\x00", 5)) {
        return out.error = "not 8-bit RGB", out;
      }
    } else if (type == "IDAT") {
      idat += data;
    }
    at += 12 + length;
  }
  if (at != png.size()) return out.error = "trailing bytes", out;
  const std::size_t row = static_cast<std::size_t>(out.width) * 3 + 1;
  std::vector<Bytef> raw(row * static_cast<std::size_t>(out.height));
  uLongf size = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()),
                 static_cast<uLong>(idat.size())) != Z_OK ||
      size != raw.size()) {
    return out.error = "bad image data", out;
  }
  for (int y = 0; y < out.height; ++y) {
    const Bytef* r = raw.data() + row * static_cast<std::size_t>(y);
    if (r[0] != 0) return out.error = "unexpected filter", out;
    out.rgb.insert(out.rgb.end(), r + 1, r + row);
  }
  return out;
}

}  // namespace gesim::output::testing

#endif  // GESIM_OUTPUT_PNG_TESTING_H_
