#pragma once
// distortion.png: both models of a map side by side, each coloured by the
// distortion of its own direction (A by A -> B, B by B -> A), seen from the
// same side, with a colour bar. Needs an X display (see io/render.hpp).
#include "io/distortion_colors.hpp"
#include "io/render.hpp"

#include "map/surface_map.hpp"

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace io {

struct DistortionImageOptions {
  std::string name_a = "A", name_b = "B";  ///< in the titles
  DistortionColorScale scale;
  int width = 1600, height = 900;
  /// A's up in the image (unset: default_view's guess); B's view follows
  /// A's through the map.
  std::optional<Eigen::Vector3d> up;
};

struct DistortionImageResult {
  std::vector<std::string> titles;  ///< A's, then B's
  ColorBar color_bar;
  View view_a, view_b;
};

/// Renders the heat map into `path`: A's triangles coloured by
/// `a_to_b.conformal_ratio` and `a_to_b.flipped`, B's by `b_to_a`'s;
/// B's camera is A's turned as matched_view says, with `map_a_to_b`'s
/// images of A's vertices as the correspondence.
/// @throw std::invalid_argument when a distortion or the map does not fit its
/// mesh, std::runtime_error without a display or when the file cannot be written.
DistortionImageResult render_distortion_png(const std::string& path, const embed::RefinableMesh& a,
                                            const map::Distortion& a_to_b, const embed::RefinableMesh& b,
                                            const map::Distortion& b_to_a, const map::VertexMap& map_a_to_b,
                                            const DistortionImageOptions& options = {});

}  // namespace io
