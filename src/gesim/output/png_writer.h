// PNG files (8-bit RGB, zlib-compressed), written without libpng.
#ifndef GESIM_OUTPUT_PNG_WRITER_H_
#define GESIM_OUTPUT_PNG_WRITER_H_

#include <cstdint>
#include <span>
#include <string>

namespace gesim::output {

// The bytes of a PNG file of `width` x `height` pixels; `rgb` holds 3 bytes per pixel, row by
// row from the top.
std::string EncodePng(int width, int height, std::span<const std::uint8_t> rgb);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_PNG_WRITER_H_
