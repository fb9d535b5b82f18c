#pragma once
// Offscreen renders into PNG files: polygon meshes in layers, and textured
// surfaces side by side. They need an X display (run under xvfb-run -a);
// ask display_available() first.
#include "io/surfaces.hpp"

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace io {

/// One thing to draw in a render.
struct RenderLayer {
  PolygonSurface surface;
  /// Colour per polygon from label_color(labels[i]); empty: `color` for all.
  std::vector<int> labels;
  std::array<float, 3> color{0.8f, 0.8f, 0.8f};
  bool show_edges = false;
  std::array<float, 3> edge_color{0.1f, 0.1f, 0.1f};
  float opacity = 1.0f;
};

struct RenderOptions {
  int width = 1200;
  int height = 900;
  /// Camera looks along this direction at the bounding box of all layers.
  Eigen::Vector3d view_direction{-1.0, -0.6, -1.0};
  std::array<float, 3> background{1.0f, 1.0f, 1.0f};
};

/// Whether an X display can be opened (the VTK build here renders through X;
/// without one it aborts the process, so callers ask first).
bool display_available();
/// Renders the layers offscreen into a PNG. @throw std::runtime_error when
/// no display is available or the file cannot be written.
void render_png(const std::string& path, const std::vector<RenderLayer>& layers,
                const RenderOptions& options = {});

/// Renders the surfaces side by side, one viewport each, left to right,
/// textured with `image`, each camera looking along options.view_direction
/// at its own surface. @throw std::runtime_error without a display.
void render_textured_png(const std::string& path, const std::vector<TexturedSurface>& surfaces, const RgbImage& image,
                         const RenderOptions& options = {});

}  // namespace io
