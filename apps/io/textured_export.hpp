#pragma once
// Textured surfaces for texture-transfer previews: a binary glTF with the
// texture image embedded (PNG in a bufferView, as the Khronos validator
// wants it) and an offscreen render of several textured surfaces side by
// side (needs an X display, see polygon_export.hpp).
#include "io/polygon_export.hpp"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace io {

/// A triangle surface with one texture coordinate per point.
struct TexturedSurface {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside
  std::vector<Eigen::Vector2d> texcoords;     ///< per point; (0,0) = bottom left of the image
};

/// 8-bit RGB image, rows from the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
};

/// `squares` x `squares` checkerboard of two colours, `size` pixels square.
RgbImage checkerboard_image(int size, int squares);

/// PNG bytes of an image.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

/// Binary glTF 2.0: the surface with POSITION, NORMAL (area-weighted vertex
/// normals), TEXCOORD_0 (v flipped to glTF's top-left origin), and a material
/// whose base colour texture is `image`, stored as PNG in a bufferView.
/// Validates like the other writers (std::invalid_argument naming file and
/// element; std::runtime_error on I/O).
void write_textured_glb(const std::string& path, const TexturedSurface& surface, const RgbImage& image);

/// Renders the surfaces side by side, one viewport each, left to right,
/// textured with `image`, each camera looking along options.view_direction
/// at its own surface. @throw std::runtime_error without a display.
void render_textured_png(const std::string& path, const std::vector<TexturedSurface>& surfaces, const RgbImage& image,
                         const RenderOptions& options = {});

}  // namespace io
