#pragma once
// Offscreen renders into PNG files: polygon meshes in layers, and textured
// surfaces side by side. They need an X display (run under xvfb-run -a);
// ask display_available() first.
#include "io/surfaces.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <utility>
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
  /// Share of each polygon's colour shown regardless of the light, in
  /// [0, 1): where colours carry values (a heat map) they must stay readable
  /// on the side turned from the light.
  float ambient = 0.0f;
};

/// A camera direction and the image's up vector (orthogonal to it), both unit.
struct View {
  Eigen::Vector3d direction, up;
};

/// A colour key in a strip along the bottom of the image: a ramp with
/// labelled ticks, a caption, and swatches for colours outside the ramp.
struct ColorBar {
  std::vector<std::array<float, 3>> ramp;  ///< left to right, equal widths, at least one
  /// Position along the ramp in [0, 1] (0 = its left end) and the label there.
  std::vector<std::pair<double, std::string>> ticks;
  std::string caption;  ///< above the ramp: what the colours measure, and the scale
  std::vector<std::pair<std::array<float, 3>, std::string>> swatches;  ///< right of the ramp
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
  /// Text at the top left of each viewport, one per viewport (render_png has
  /// one) or none, dark on the background; '\n' starts a new line.
  std::vector<std::string> titles;
  /// One camera per viewport, or none (then each viewport's default_view);
  /// side by side, a partner's view comes from matched_view so that both
  /// models are seen from the same side.
  std::vector<View> views;
  /// Drawn in a strip along the bottom (a tenth of the height, at least 70
  /// pixels); the viewports share the rest.
  std::optional<ColorBar> color_bar;
};

/// The view of a shape (its points) that shows it upright and broadside.
/// Up is `up` when given; otherwise the longer of the shape's two largest
/// principal axes that is nearer the file's +Y (the OBJ convention),
/// pointing to +Y. The camera looks at the shape's widest side (across its
/// smallest principal axis, from +Z's side), turned 30 degrees about up and
/// 20 degrees from above, unless `direction` is given. Deterministic.
View default_view(const std::vector<Eigen::Vector3d>& points, const std::optional<Eigen::Vector3d>& direction = {},
                  const std::optional<Eigen::Vector3d>& up = {});

/// The view of `points` (say B) that shows them as `view` shows the
/// points they correspond to (`partner[i]` for `points[i]`, say A): `view`
/// turned by the rotation that best carries the centred partner onto the
/// centred points (least squares, Kabsch). So B is seen from the side, and
/// upright, as A is, even when the two files are in different frames.
/// Fewer than three pairs, or a degenerate fit: `view` unchanged.
/// @throw std::invalid_argument when the two lists differ in length.
View matched_view(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& partner,
                  const View& view);

/// The colour ramp for a scaled Jacobian: red at <= 0 (inverted), through
/// orange and yellow to green at 1.
std::array<float, 3> quality_color(double scaled_jacobian);

/// Whether an X display can be opened (the VTK build here renders through X;
/// without one it aborts the process, so callers ask first).
bool display_available();
/// Renders the layers offscreen into a PNG, the camera aimed as
/// options.views[0] or else default_view(all layers' points,
/// options.view_direction, options.up) says. @throw std::runtime_error when no display is available or the file
/// cannot be written.
void render_png(const std::string& path, const std::vector<RenderLayer>& layers,
                const RenderOptions& options = {});

/// Renders each panel's layers side by side, one viewport per panel, left to
/// right, each camera aimed at its own panel (options.views, else
/// default_view of its points) and framing its points below the titles;
/// titles and colour bar as in RenderOptions.
/// @throw std::invalid_argument for bad layers or options (as render_png),
/// std::runtime_error without a display.
void render_side_by_side_png(const std::string& path, const std::vector<std::vector<RenderLayer>>& panels,
                             const RenderOptions& options = {});

/// Renders the surfaces side by side, one viewport each, left to right,
/// textured with `image`, each camera aimed at its own surface as
/// options.views or else default_view(its points, options.view_direction,
/// options.up) says, framing the surface below the titles. @throw std::runtime_error without a display.
void render_textured_png(const std::string& path, const std::vector<TexturedSurface>& surfaces, const RgbImage& image,
                         const RenderOptions& options = {});

}  // namespace io
