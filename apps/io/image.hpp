#pragma once
// Images in memory: the checkerboard of the texture-transfer preview, and PNG
// encoding.
#include "io/surfaces.hpp"

#include <cstdint>
#include <vector>

namespace io {

/// `squares` x `squares` checkerboard of two colours, `size` pixels square.
RgbImage checkerboard_image(int size, int squares);

/// PNG bytes of an image.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

}  // namespace io
