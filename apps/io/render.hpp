#pragma once
// Offscreen renders into PNG files: polygon meshes in layers, and textured
// surfaces side by side. They need an X display (run under xvfb-run -a);
// ask display_available() first.
#include "io/surfaces.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace io {

/// One thing to draw in a render: polygons, line segments over them, or both.
struct RenderLayer {
  PolygonSurface surface;
  /// Colour per polygon; empty: `color` for all (label_color gives one per label).
  std::vector<std::array<float, 3>> colors;
  std::array<float, 3> color{0.8f, 0.8f, 0.8f};
  bool show_edges = false;  ///< every polygon's edges, thin, in edge_color
  std::array<float, 3> edge_color{0.1f, 0.1f, 0.1f};
  /// Segments between surface.points, drawn line_width pixels wide in
  /// segment_color over the polygons (e.g. patch boundaries).
  std::vector<std::array<int, 2>> segments;
  std::array<float, 3> segment_color{0.0f, 0.0f, 0.0f};
  float line_width = 3.0f;
  float opacity = 1.0f;
};

/// Where the camera looks from. Unset: the shape's own view (default_view).
struct RenderOptions {
  int width = 1200;
  int height = 900;
  /// Camera looks along this direction at the bounding box of all layers.
  std::optional<Eigen::Vector3d> view_direction;
  /// Up in the image; unset: from the shape's principal axes (default_view).
  std::optional<Eigen::Vector3d> up;
  std::array<float, 3> background{1.0f, 1.0f, 1.0f};
  /// Text at the top left of each viewport (render_textured_png: one per
  /// surface, or none), dark on the background.
  std::vector<std::string> titles;
};

/// A camera direction and the image's up vector (orthogonal to it), both unit.
struct View {
  Eigen::Vector3d direction, up;
};

/// The view of a shape (its points) that shows it upright and broadside.
/// Up is `up` when given; otherwise the longer of the shape's two largest
/// principal axes that is nearer the file's +Y (the OBJ convention),
/// pointing to +Y. The camera looks at the shape's widest side (across its
/// smallest principal axis, from +Z's side), turned 30 degrees about up and
/// 20 degrees from above, unless `direction` is given. Deterministic.
View default_view(const std::vector<Eigen::Vector3d>& points, const std::optional<Eigen::Vector3d>& direction = {},
                  const std::optional<Eigen::Vector3d>& up = {});

/// The colour ramp for a scaled Jacobian: red at <= 0 (inverted), through
/// orange and yellow to green at 1.
std::array<float, 3> quality_color(double scaled_jacobian);

/// Whether an X display can be opened (the VTK build here renders through X;
/// without one it aborts the process, so callers ask first).
bool display_available();
/// Renders the layers offscreen into a PNG, the camera aimed as
/// default_view(all layers' points, options.view_direction, options.up)
/// says. @throw std::runtime_error when no display is available or the file
/// cannot be written.
void render_png(const std::string& path, const std::vector<RenderLayer>& layers,
                const RenderOptions& options = {});

/// Renders the surfaces side by side, one viewport each, left to right,
/// textured with `image`, each camera aimed at its own surface as
/// default_view(its points, options.view_direction, options.up) says. @throw std::runtime_error without a display.
void render_textured_png(const std::string& path, const std::vector<TexturedSurface>& surfaces, const RgbImage& image,
                         const RenderOptions& options = {});

}  // namespace io
