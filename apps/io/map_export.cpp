#include "io/map_export.hpp"

#include "io/gltf_writer.hpp"
#include "io/image.hpp"
#include "io/render.hpp"

#include "map/texture_transfer.hpp"

#include <iostream>
#include <utility>

namespace io {

namespace {

/// `mesh` with one texture coordinate per vertex.
TexturedSurface textured_surface(const embed::RefinableMesh& mesh, std::vector<Eigen::Vector2d> uv) {
  TexturedSurface s;
  for (int v = 0; v < mesh.num_vertices(); ++v) s.points.push_back(mesh.position(v));
  for (int f = 0; f < mesh.num_faces(); ++f) s.triangles.push_back(mesh.face_vertices(f));
  s.texcoords = std::move(uv);
  return s;
}

}  // namespace

LabeledSurface remeshed_surface(const embed::RefinableMesh& mesh, const embed::RefinableMesh& connectivity,
                                const map::VertexMap& to_mesh) {
  LabeledSurface s;
  for (const auto& p : to_mesh.image) s.points.push_back(map::position(mesh, p));
  for (int f = 0; f < connectivity.num_faces(); ++f) s.triangles.push_back(connectivity.face_vertices(f));
  return s;
}

PolygonSurface polygon_surface(const embed::RefinableMesh& mesh) {
  PolygonSurface s;
  for (int v = 0; v < mesh.num_vertices(); ++v) s.points.push_back(mesh.position(v));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto fv = mesh.face_vertices(f);
    s.polygons.push_back({fv[0], fv[1], fv[2]});
  }
  return s;
}

PolygonSurface distortion_surface(const embed::RefinableMesh& mesh, const map::Distortion& d) {
  PolygonSurface s = polygon_surface(mesh);
  s.double_cell_data = {{"area_ratio", d.area_ratio},
                        {"conformal_ratio", d.conformal_ratio},
                        {"symmetric_dirichlet", d.symmetric_dirichlet}};
  s.int_cell_data = {{"flipped", std::vector<int>(d.flipped.begin(), d.flipped.end())}};
  return s;
}

bool write_distortion_image(const AtomicOutputDir& out, const embed::RefinableMesh& a, const embed::RefinableMesh& b,
                            const map::CrossParameterization& m, const DistortionImageOptions& options) {
  if (!display_available()) {
    std::cerr << "notice: no X display, distortion.png not rendered (run under xvfb-run -a for it)\n";
    return false;
  }
  render_distortion_png(out.file("distortion.png").string(), a, m.distortion_a_to_b, b, m.distortion_b_to_a,
                        m.a_to_b, options);
  return true;
}

bool write_texture_preview(const AtomicOutputDir& out, const embed::RefinableMesh& a, const embed::RefinableMesh& b,
                           const map::CrossParameterization& m, const std::string& name_a, const std::string& name_b,
                           const std::optional<Eigen::Vector3d>& up) {
  const std::vector<Eigen::Vector2d> uv_a = map::planar_texcoords(a);
  const auto ta = textured_surface(a, uv_a);
  const auto tb = textured_surface(b, map::transfer_texcoords(m.b_to_a, a, uv_a));
  const RgbImage checker = checkerboard_image(512, 8);
  write_textured_glb(out.file("a_textured.glb").string(), ta, checker);
  write_textured_glb(out.file("b_textured.glb").string(), tb, checker);
  if (!display_available()) {
    std::cerr << "notice: no X display, preview.png not rendered (run under xvfb-run -a for it)\n";
    return false;
  }
  RenderOptions options;
  options.width = 1600;
  options.height = 800;
  options.titles = {"A: " + name_a, "B: " + name_b};
  std::vector<Eigen::Vector3d> images;
  for (const auto& p : m.a_to_b.image) images.push_back(map::position(b, p));
  const View view_a = default_view(ta.points, {}, up);
  options.views = {view_a, matched_view(images, ta.points, view_a)};
  render_textured_png(out.file("preview.png").string(), {ta, tb}, checker, options);
  return true;
}

}  // namespace io
