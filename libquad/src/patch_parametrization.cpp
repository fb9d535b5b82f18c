#include "quad/patch_parametrization.hpp"

#include <cmath>

namespace quad {

PatchMesh make_patch_mesh(const embed::PathNetwork& network) {
  const auto& layout = network.layout_mesh();
  PatchMesh pm;
  pm.mesh = network.mesh;
  pm.face_patch = network.face_patch;

  // Floater's condition: an edge inside a patch between two of its boundary
  // vertices would be mapped onto a chord of the polygon, possibly along a
  // side. Splitting it adds an interior vertex. Vertices on a path or at a
  // landmark next to a patch face are on that patch's boundary.
  const std::vector<char> vertex_on_path = network.vertices_on_paths();
  const std::vector<char> edge_on_path = network.edges_on_paths();
  std::vector<int> dividing;
  for (int e = 0; e < pm.mesh.num_edges(); ++e) {
    if (pm.mesh.is_boundary_edge(e) || edge_on_path[e]) continue;
    const int h = embed::RefinableMesh::halfedge_of(e);
    if (pm.face_patch[pm.mesh.face(h)] < 0) continue;
    if (vertex_on_path[pm.mesh.from_vertex(h)] && vertex_on_path[pm.mesh.to_vertex(h)]) dividing.push_back(e);
  }
  for (int e : dividing) {
    const int p = pm.face_patch[pm.mesh.face(embed::RefinableMesh::halfedge_of(e))];
    pm.mesh.split_edge(e);
    pm.face_patch.resize(pm.mesh.num_faces(), p);  // the two new faces
  }
  pm.dividing_edges_split = static_cast<int>(dividing.size());

  const int num_faces = static_cast<int>(layout.n_faces());
  pm.faces.resize(num_faces);
  for (int f = 0; f < pm.mesh.num_faces(); ++f)
    if (pm.face_patch[f] >= 0) pm.faces[pm.face_patch[f]].push_back(f);
  pm.boundary.resize(num_faces);
  pm.corner_index.resize(num_faces);
  for (int f = 0; f < num_faces; ++f) pm.boundary[f] = network.patch_boundary(f, &pm.corner_index[f]);
  return pm;
}

std::vector<Eigen::Vector2d> place_on_polygon(const embed::RefinableMesh& mesh, const std::vector<int>& loop,
                                              const std::vector<int>& corner_at,
                                              const std::vector<Eigen::Vector2d>& polygon) {
  const int n = static_cast<int>(loop.size()), m = static_cast<int>(corner_at.size());
  std::vector<Eigen::Vector2d> uv(n);
  for (int k = 0; k < m; ++k) {
    const int begin = corner_at[k];
    const int length = (corner_at[(k + 1) % m] - begin + n) % n;
    std::vector<double> arc{0};
    for (int i = 0; i < length; ++i)
      arc.push_back(arc.back() + (mesh.position(loop[(begin + i + 1) % n]) - mesh.position(loop[(begin + i) % n])).norm());
    const Eigen::Vector2d &c0 = polygon[k], &c1 = polygon[(k + 1) % m];
    for (int i = 0; i < length; ++i) uv[(begin + i) % n] = c0 + (arc[i] / arc.back()) * (c1 - c0);
  }
  return uv;
}

std::vector<Eigen::Vector2d> regular_polygon(int n) {
  std::vector<Eigen::Vector2d> corners;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    corners.emplace_back(std::cos(a), std::sin(a));
  }
  return corners;
}

}  // namespace quad
