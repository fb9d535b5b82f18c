#include "io/distortion_image.hpp"

#include "io/map_export.hpp"

#include <cstdio>
#include <stdexcept>

namespace io {

namespace {

void check_fits(const std::string& prefix, const char* which, const embed::RefinableMesh& mesh,
                const map::Distortion& d) {
  const auto faces = static_cast<std::size_t>(mesh.num_faces());
  if (d.conformal_ratio.size() != faces || d.flipped.size() != faces) {
    throw std::invalid_argument(prefix + "the distortion of " + which + " has " +
                                std::to_string(d.conformal_ratio.size()) + " conformal ratios and " +
                                std::to_string(d.flipped.size()) + " flipped flags for " + std::to_string(faces) +
                                " triangles (need one each)");
  }
}

std::string title(const std::string& model, const std::string& direction, const map::Distortion& d) {
  char figures[160];
  std::snprintf(figures, sizeof figures, "%s: %d flipped, s1/s2 mean %.3g, max %.3g", direction.c_str(),
                d.flipped_count, d.mean_conformal_ratio, d.max_conformal_ratio);
  return model + "\n" + figures;
}

}  // namespace

DistortionImageResult render_distortion_png(const std::string& path, const embed::RefinableMesh& a,
                                            const map::Distortion& a_to_b, const embed::RefinableMesh& b,
                                            const map::Distortion& b_to_a, const map::VertexMap& map_a_to_b,
                                            const DistortionImageOptions& options) {
  const std::string prefix = "render_distortion_png('" + path + "'): ";
  check_fits(prefix, "A -> B", a, a_to_b);
  check_fits(prefix, "B -> A", b, b_to_a);
  if (map_a_to_b.image.size() != static_cast<std::size_t>(a.num_vertices())) {
    throw std::invalid_argument(prefix + "the map A -> B has " + std::to_string(map_a_to_b.image.size()) +
                                " images for A's " + std::to_string(a.num_vertices()) + " vertices");
  }
  DistortionImageResult result;
  result.color_bar = distortion_color_bar(options.scale);
  result.titles = {title("A: " + options.name_a, "A -> B", a_to_b),
                   title("B: " + options.name_b, "B -> A", b_to_a)};

  RenderLayer layer_a, layer_b;
  layer_a.surface = polygon_surface(a);
  layer_a.colors = distortion_colors(a_to_b.conformal_ratio, a_to_b.flipped, options.scale);
  layer_b.surface = polygon_surface(b);
  layer_b.colors = distortion_colors(b_to_a.conformal_ratio, b_to_a.flipped, options.scale);
  // Enough light everywhere that a shaded pale yellow is not read as a red.
  layer_a.ambient = layer_b.ambient = 0.35f;

  std::vector<Eigen::Vector3d> images;
  images.reserve(map_a_to_b.image.size());
  for (const auto& p : map_a_to_b.image) {
    if (p.face < 0 || p.face >= b.num_faces())
      throw std::invalid_argument(prefix + "the map A -> B sends a vertex to face " + std::to_string(p.face) +
                                  " of B, which has " + std::to_string(b.num_faces()));
    images.push_back(map::position(b, p));
  }
  result.view_a = default_view(layer_a.surface.points, {}, options.up);
  result.view_b = matched_view(images, layer_a.surface.points, result.view_a);

  RenderOptions render;
  render.width = options.width;
  render.height = options.height;
  render.titles = result.titles;
  render.views = {result.view_a, result.view_b};
  render.color_bar = result.color_bar;
  render_side_by_side_png(path, {{layer_a}, {layer_b}}, render);
  return result;
}

}  // namespace io
