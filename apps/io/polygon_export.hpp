#pragma once
// Writers and an offscreen renderer for polygon meshes (quad meshes, patch
// layouts): VTK XML PolyData with named cell arrays, OBJ with polygon faces,
// and a PNG render of several layers (needs an X display: run under xvfb-run).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace io {

/// A polygon mesh with named per-cell arrays (each one value per cell).
struct PolygonSurface {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> polygons;  ///< point indices, >= 3 each, counter-clockwise
  std::vector<std::pair<std::string, std::vector<int>>> int_cell_data;
  std::vector<std::pair<std::string, std::vector<double>>> double_cell_data;
};

/// VTK XML PolyData (.vtp), polygon cells, points as doubles, every cell
/// array written under its name. Validates like the other writers
/// (std::invalid_argument naming file and element; std::runtime_error on I/O).
void write_vtp(const std::string& path, const PolygonSurface& surface);
/// Wavefront OBJ with one `f` line per polygon (1-based), 17 significant digits.
void write_obj(const std::string& path, const PolygonSurface& surface);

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

}  // namespace io
