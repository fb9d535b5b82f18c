#include "io/embedding_export.hpp"

#include "io/render.hpp"

#include <iostream>
#include <unordered_map>

namespace io {

LabeledSurface refined_surface(const embed::PathNetwork& network) {
  const embed::RefinableMesh& mesh = network.mesh;
  LabeledSurface surface;
  surface.points.reserve(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) surface.points.push_back(mesh.position(v));
  surface.triangles.reserve(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) surface.triangles.push_back(mesh.face_vertices(f));
  surface.face_labels = network.face_patch;
  return surface;
}

LabeledPolylines path_polylines(const embed::PathNetwork& network) {
  LabeledPolylines lines;
  std::unordered_map<int, int> point_of_vertex;
  for (size_t l_e = 0; l_e < network.paths.size(); ++l_e) {
    const auto& path = network.paths[l_e];
    if (path.empty()) continue;
    std::vector<int> line;
    for (int v : path) {
      auto [it, inserted] = point_of_vertex.emplace(v, static_cast<int>(lines.points.size()));
      if (inserted) lines.points.push_back(network.mesh.position(v));
      line.push_back(it->second);
    }
    lines.lines.push_back(std::move(line));
    lines.line_ids.push_back(static_cast<int>(l_e));
  }
  return lines;
}

bool write_embedding_png(const AtomicOutputDir& out, const std::string& name, const embed::PathNetwork& network) {
  if (!display_available()) {
    std::cerr << "notice: no X display, " << name << " not rendered (run under xvfb-run -a for it)\n";
    return false;
  }
  const LabeledSurface surface = refined_surface(network);
  RenderLayer layer;
  layer.surface.points = surface.points;
  for (const auto& t : surface.triangles) layer.surface.polygons.push_back({t[0], t[1], t[2]});
  for (int label : surface.face_labels) layer.colors.push_back(label_color(label));
  for (const auto& path : network.paths)
    for (std::size_t k = 1; k < path.size(); ++k) layer.segments.push_back({path[k - 1], path[k]});
  render_png(out.file(name).string(), {layer});
  return true;
}

}  // namespace io
