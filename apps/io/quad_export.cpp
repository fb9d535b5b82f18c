#include "io/quad_export.hpp"

#include "io/embedding_export.hpp"
#include "io/gltf_writer.hpp"
#include "io/obj_writer.hpp"
#include "io/render.hpp"
#include "io/vtk_writer.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <utility>

namespace io {

namespace {

/// The quad mesh as polygons, with cell data "patch", "layout_face" and
/// "scaled_jacobian" (one per quad in `jacobians`).
PolygonSurface quad_surface(const quad::QuadMeshResult& r, const std::vector<double>& jacobians) {
  PolygonSurface s;
  s.points = r.mesh.points;
  std::vector<int> faces;
  for (size_t i = 0; i < r.mesh.quads.size(); ++i) {
    s.polygons.emplace_back(r.mesh.quads[i].begin(), r.mesh.quads[i].end());
    faces.push_back(r.layout.patch_face[r.mesh.quad_patch[i]]);
  }
  s.int_cell_data = {{"patch", r.mesh.quad_patch}, {"layout_face", faces}};
  s.double_cell_data = {{"scaled_jacobian", jacobians}};
  return s;
}

/// Binary glTF: the quads (two triangles each) coloured by patch, every quad
/// edge once as a line.
void write_quad_glb(const std::string& path, const quad::QuadMeshResult& r) {
  LabeledSurface triangles;
  LabeledPolylines lines;
  triangles.points = lines.points = r.mesh.points;
  for (size_t i = 0; i < r.mesh.quads.size(); ++i) {
    const auto& q = r.mesh.quads[i];
    triangles.triangles.push_back({q[0], q[1], q[2]});
    triangles.triangles.push_back({q[0], q[2], q[3]});
    triangles.face_labels.insert(triangles.face_labels.end(), 2, r.mesh.quad_patch[i]);
    for (int k = 0; k < 4; ++k)
      if (q[k] < q[(k + 1) % 4]) lines.lines.push_back({q[k], q[(k + 1) % 4]});  // each shared edge once
  }
  // Boundary edges of a disk are used by one quad only, possibly in the
  // direction skipped above: add them too.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& q : r.mesh.quads)
    for (int k = 0; k < 4; ++k) ++uses[{std::min(q[k], q[(k + 1) % 4]), std::max(q[k], q[(k + 1) % 4])}];
  for (const auto& q : r.mesh.quads)
    for (int k = 0; k < 4; ++k)
      if (q[k] > q[(k + 1) % 4] && uses[{q[(k + 1) % 4], q[k]}] == 1) lines.lines.push_back({q[k], q[(k + 1) % 4]});
  write_glb(path, triangles, lines);
}

/// Quad edges between two sub-patches, and on the boundary: the base complex.
std::vector<std::array<int, 2>> patch_boundaries(const quad::QuadMesh& mesh) {
  std::map<std::pair<int, int>, std::vector<int>> quads_at_edge;
  for (size_t i = 0; i < mesh.quads.size(); ++i) {
    const auto& q = mesh.quads[i];
    for (int k = 0; k < 4; ++k)
      quads_at_edge[{std::min(q[k], q[(k + 1) % 4]), std::max(q[k], q[(k + 1) % 4])}].push_back(static_cast<int>(i));
  }
  std::vector<std::array<int, 2>> segments;
  for (const auto& [edge, quads] : quads_at_edge)
    if (quads.size() != 2 || mesh.quad_patch[quads[0]] != mesh.quad_patch[quads[1]])
      segments.push_back({edge.first, edge.second});
  return segments;
}

/// Two renders from the same camera: quads coloured by patch, and by
/// scaled Jacobian; quad edges thin, patch boundaries wide. The quad mesh
/// lies on the target, so drawing the target as well would only z-fight.
void render_quads(const AtomicOutputDir& out, const quad::QuadMeshResult& r, const PolygonSurface& quads,
                  const std::vector<double>& jacobians, const std::optional<Eigen::Vector3d>& up) {
  RenderLayer mesh;
  mesh.surface.points = quads.points;
  mesh.surface.polygons = quads.polygons;
  mesh.show_edges = true;
  mesh.edge_color = {0.25f, 0.25f, 0.25f};
  mesh.segments = patch_boundaries(r.mesh);
  RenderOptions options;
  options.up = up;
  for (int patch : r.mesh.quad_patch) mesh.colors.push_back(label_color(patch));
  render_png(out.file("quads.png").string(), {mesh}, options);
  mesh.colors.clear();
  for (double j : jacobians) mesh.colors.push_back(quality_color(j));
  render_png(out.file("quads_quality.png").string(), {mesh}, options);
}

}  // namespace

bool write_quad_files(const AtomicOutputDir& out, const quad::QuadMeshResult& r, const std::vector<double>& jacobians,
                      const embed::PathNetwork& network, const std::optional<Eigen::Vector3d>& up) {
  const PolygonSurface surface = quad_surface(r, jacobians);
  write_obj(out.file("quads.obj").string(), surface);
  write_vtp(out.file("quads.vtp").string(), surface);
  write_quad_glb(out.file("quads.glb").string(), r);
  write_vtp(out.file("paths.vtp").string(), path_polylines(network), "layout_edge");
  if (!display_available()) {
    std::cerr << "notice: no X display, quads.png not rendered (run under xvfb-run -a for it)\n";
    return false;
  }
  render_quads(out, r, surface, jacobians, up);
  return true;
}

}  // namespace io
