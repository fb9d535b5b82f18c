#include "quad/patch_parametrization.hpp"

#include <unordered_map>


#include <algorithm>
#include <cstdint>
#include <limits>
#include <cmath>
#include <stdexcept>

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

PatchParametrization::PatchParametrization(const PatchMesh& patch_mesh, int layout_face,
                                           std::vector<Eigen::Vector2d> corners)
    : patch_mesh_(&patch_mesh), layout_face_(layout_face), corners_(std::move(corners)) {
  const embed::RefinableMesh& mesh = patch_mesh.mesh;
  const auto& loop = patch_mesh.boundary[layout_face];
  const auto& corner_index = patch_mesh.corner_index[layout_face];
  if (corner_index.size() != corners_.size())
    throw std::invalid_argument("patch " + std::to_string(layout_face) + " has " +
                                std::to_string(corner_index.size()) + " corners but the domain " +
                                std::to_string(corners_.size()));
  const std::vector<Eigen::Vector2d> loop_uv = place_on_polygon(mesh, loop, corner_index, corners_);
  map_ = map_disk(mesh, patch_mesh.faces[layout_face], loop, loop_uv);
  if (map_.folded > 0)
    throw std::runtime_error("patch of layout face " + std::to_string(layout_face) + ": the map onto its polygon folds " +
                             std::to_string(map_.folded) + " triangles even with uniform weights");
  std::unordered_map<std::uint64_t, int> triangle_of_directed_edge;
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
  for (size_t t = 0; t < map_.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      triangle_of_directed_edge[key(map_.triangles[t][k], map_.triangles[t][(k + 1) % 3])] = static_cast<int>(t);
  neighbours_.resize(map_.triangles.size());
  for (size_t t = 0; t < map_.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = map_.triangles[t][(k + 1) % 3], b = map_.triangles[t][(k + 2) % 3];
      const auto it = triangle_of_directed_edge.find(key(b, a));
      neighbours_[t][k] = it == triangle_of_directed_edge.end() ? -1 : it->second;
    }
}

Eigen::Vector3d PatchParametrization::barycentric(int triangle, const Eigen::Vector2d& uv) const {
  const auto& tri = map_.triangles[triangle];
  const Eigen::Vector2d &a = map_.uv[tri[0]], &b = map_.uv[tri[1]], &c = map_.uv[tri[2]];
  const Eigen::Vector2d ab = b - a, ac = c - a, ap = uv - a;
  const double det = ab.x() * ac.y() - ab.y() * ac.x();
  const double beta = (ap.x() * ac.y() - ap.y() * ac.x()) / det;
  const double gamma = (ab.x() * ap.y() - ab.y() * ap.x()) / det;
  return {1 - beta - gamma, beta, gamma};
}

SurfacePoint PatchParametrization::surface_point(int triangle, const Eigen::Vector3d& barycentric) const {
  // Round-off can put a point on an edge slightly outside its triangle.
  Eigen::Vector3d bary = barycentric.cwiseMax(0.0);
  bary /= bary.sum();
  const embed::RefinableMesh& mesh = patch_mesh_->mesh;
  SurfacePoint p;
  p.face = map_.triangle_faces[triangle];
  p.barycentric = bary;
  for (int k = 0; k < 3; ++k) p.position += bary[k] * mesh.position(map_.vertices[map_.triangles[triangle][k]]);
  p.normal = mesh.face_area_normal(p.face).normalized();
  return p;
}

constexpr double kInsideTolerance = 1e-9;

std::optional<SurfacePoint> PatchParametrization::lift(const Eigen::Vector2d& uv, int* hint) const {
  // Visibility walk: step across the edge whose barycentric coordinate is
  // most negative. The domain is convex and the map injective, so the walk
  // ends at the triangle holding uv, or at the boundary if uv is outside.
  // A step limit guards against cycling on round-off; then a full scan.
  int t = hint && *hint >= 0 && *hint < static_cast<int>(map_.triangles.size()) ? *hint : 0;
  const int max_steps = 4 * static_cast<int>(map_.triangles.size()) + 16;
  for (int step = 0; step < max_steps; ++step) {
    const Eigen::Vector3d bary = barycentric(t, uv);
    int k;
    const double worst = bary.minCoeff(&k);
    if (worst >= -kInsideTolerance) {
      if (hint) *hint = t;
      return surface_point(t, bary);
    }
    if (neighbours_[t][k] < 0) break;  // outside, or a walk along the boundary: the scan decides
    t = neighbours_[t][k];
  }
  return lift_by_scan(uv);
}

std::optional<SurfacePoint> PatchParametrization::lift_by_scan(const Eigen::Vector2d& uv) const {
  int best = -1;
  double best_min = -std::numeric_limits<double>::infinity();
  for (int t = 0; t < static_cast<int>(map_.triangles.size()); ++t) {
    const double m = barycentric(t, uv).minCoeff();
    if (m > best_min) {
      best_min = m;
      best = t;
    }
  }
  if (best < 0 || best_min < -kInsideTolerance) return std::nullopt;
  return surface_point(best, barycentric(best, uv));
}

}  // namespace quad
