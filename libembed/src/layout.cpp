#include "embed/layout.hpp"

#include "embed/errors.hpp"
#include "embed/polygon_soup.hpp"

#include <algorithm>

namespace embed {

LayoutMesh make_layout_mesh(const PolygonSoup& soup) {
  LayoutMesh mesh;
  std::vector<LayoutMesh::VertexHandle> l_vertices;
  l_vertices.reserve(soup.points.size());
  for (const auto& p : soup.points) l_vertices.push_back(mesh.add_vertex({p.x(), p.y(), p.z()}));
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    std::vector<LayoutMesh::VertexHandle> corners;
    for (int v : soup.faces[f]) corners.push_back(l_vertices[v]);
    if (!mesh.add_face(corners).is_valid())
      throw InputError(soup.source + ": layout: face " + std::to_string(f) +
                       " cannot be added (non-manifold configuration)");
  }
  return mesh;
}

PolygonSoup reversed(const PolygonSoup& soup) {
  PolygonSoup out = soup;
  for (auto& f : out.faces) std::reverse(f.begin(), f.end());
  return out;
}

}  // namespace embed
