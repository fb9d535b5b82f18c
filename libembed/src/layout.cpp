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

std::vector<Eigen::Vector3d> subdivision_limit_points(const LayoutMesh& layout,
                                                      const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> face_point(layout.n_faces(), Eigen::Vector3d::Zero());
  for (auto f : layout.faces()) {
    int n = 0;
    for (auto v : layout.fv_range(f)) face_point[f.idx()] += points[v.idx()], ++n;
    face_point[f.idx()] /= n;
  }
  std::vector<Eigen::Vector3d> limit(points.size());
  for (auto v : layout.vertices()) {
    const Eigen::Vector3d& p = points[v.idx()];
    if (layout.is_boundary(v)) {
      // The boundary halfedge leaving v and the one arriving at it.
      OpenMesh::SmartHalfedgeHandle out;
      for (auto h : layout.voh_range(v))
        if (h.is_boundary()) out = h;
      limit[v.idx()] = (points[out.prev().from().idx()] + 4 * p + points[out.to().idx()]) / 6;
      continue;
    }
    // The first subdivision step's points round v: the new vertex point
    // (Q + 2 R + (n - 3) v) / n and, per edge, (v + w + both face points) / 4.
    Eigen::Vector3d face_sum = Eigen::Vector3d::Zero(), midpoint_sum = Eigen::Vector3d::Zero(),
                    edge_point_sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (auto h : layout.voh_range(v)) {
      const Eigen::Vector3d& w = points[h.to().idx()];
      face_sum += face_point[h.face().idx()];
      midpoint_sum += (p + w) / 2;
      edge_point_sum += (p + w + face_point[h.face().idx()] + face_point[h.opp().face().idx()]) / 4;
      ++n;
    }
    const Eigen::Vector3d vertex_point = (face_sum / n + 2 * midpoint_sum / n + (n - 3) * p) / n;
    limit[v.idx()] = (n * n * vertex_point + 4 * edge_point_sum + face_sum) / (n * (n + 5));
  }
  return limit;
}

PolygonSoup reversed(const PolygonSoup& soup) {
  PolygonSoup out = soup;
  for (auto& f : out.faces) std::reverse(f.begin(), f.end());
  return out;
}

}  // namespace embed
