#include "embed/layout.hpp"

#include "embed/errors.hpp"
#include "embed/polygon_soup.hpp"

#include <algorithm>
#include <map>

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

PolygonSoup without_valence_two(const PolygonSoup& soup, std::vector<int>& kept) {
  // Per vertex: how many distinct edges it has, and whether one of them has only one face.
  std::map<std::pair<int, int>, int> edge_faces;
  for (const auto& f : soup.faces)
    for (size_t k = 0; k < f.size(); ++k) ++edge_faces[std::minmax(f[k], f[(k + 1) % f.size()])];
  std::vector<int> valence(soup.points.size(), 0);
  std::vector<char> on_boundary(soup.points.size(), 0);
  for (const auto& [edge, faces] : edge_faces) {
    ++valence[edge.first], ++valence[edge.second];
    if (faces == 1) on_boundary[edge.first] = on_boundary[edge.second] = 1;
  }
  std::vector<int> new_index(soup.points.size(), -1);
  PolygonSoup out;
  out.source = soup.source;
  kept.clear();
  for (size_t v = 0; v < soup.points.size(); ++v)
    if (valence[v] != 2 || on_boundary[v]) {
      new_index[v] = static_cast<int>(kept.size());
      kept.push_back(static_cast<int>(v));
      out.points.push_back(soup.points[v]);
    }
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    std::vector<int> corners;
    for (int v : soup.faces[f])
      if (new_index[v] >= 0) corners.push_back(new_index[v]);
    if (corners.size() < 3)
      throw InputError(soup.source + ": layout: face " + std::to_string(f) + " keeps " +
                       std::to_string(corners.size()) + " corners without its valence-2 vertices");
    out.faces.push_back(std::move(corners));
  }
  return out;
}

PolygonSoup reversed(const PolygonSoup& soup) {
  PolygonSoup out = soup;
  std::size_t corners = 0;
  for (const auto& f : out.faces) corners += f.size();
  if (out.corner_normals.size() != corners) out.corner_normals.clear();  // not one per corner: not kept
  std::size_t first_corner = 0;
  for (auto& f : out.faces) {
    std::reverse(f.begin(), f.end());
    if (!out.corner_normals.empty()) {  // the corners' normals follow them, turned to the new front
      const auto begin = out.corner_normals.begin() + first_corner;
      std::reverse(begin, begin + f.size());
      for (auto it = begin; it != begin + f.size(); ++it) *it = -*it;
    }
    first_corner += f.size();
  }
  return out;
}

}  // namespace embed
