#include "quad/patch_parametrization.hpp"


#include <algorithm>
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
  // Each side's vertices spaced by arc length between its corners.
  std::vector<Eigen::Vector2d> loop_uv(loop.size());
  const int n = static_cast<int>(corner_index.size());
  const int num_boundary = static_cast<int>(loop.size());
  for (int k = 0; k < n; ++k) {
    const int begin = corner_index[k];
    const int end = k + 1 < n ? corner_index[k + 1] : num_boundary;
    std::vector<double> arc{0};
    for (int i = begin; i < end; ++i) {
      const int a = loop[i], b = loop[(i + 1) % num_boundary];
      arc.push_back(arc.back() + (mesh.position(a) - mesh.position(b)).norm());
    }
    const Eigen::Vector2d &c0 = corners_[k], &c1 = corners_[(k + 1) % n];
    for (int i = begin; i < end; ++i) loop_uv[i] = c0 + (arc[i - begin] / arc.back()) * (c1 - c0);
  }
  map_ = embed::map_disk(mesh, patch_mesh.faces[layout_face], loop, loop_uv);
  if (map_.folded > 0)
    throw std::runtime_error("patch of layout face " + std::to_string(layout_face) + ": the map onto its polygon folds " +
                             std::to_string(map_.folded) + " triangles even with uniform weights");
  build_grid();
}

void PatchParametrization::build_grid() {
  Eigen::Vector2d lo = map_.uv[0], hi = map_.uv[0];
  for (const auto& p : map_.uv) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  grid_n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(map_.triangles.size()))));
  grid_min_ = lo;
  grid_cell_ = ((hi - lo) / grid_n_).cwiseMax(Eigen::Vector2d::Constant(1e-300));
  grid_.assign(static_cast<size_t>(grid_n_) * grid_n_, {});
  auto cell = [&](double x, double lo_x, double size) {
    return std::clamp(static_cast<int>((x - lo_x) / size), 0, grid_n_ - 1);
  };
  for (int t = 0; t < static_cast<int>(map_.triangles.size()); ++t) {
    Eigen::Vector2d tlo = map_.uv[map_.triangles[t][0]], thi = tlo;
    for (int v : map_.triangles[t]) {
      tlo = tlo.cwiseMin(map_.uv[v]);
      thi = thi.cwiseMax(map_.uv[v]);
    }
    for (int i = cell(tlo.x(), grid_min_.x(), grid_cell_.x()); i <= cell(thi.x(), grid_min_.x(), grid_cell_.x()); ++i)
      for (int j = cell(tlo.y(), grid_min_.y(), grid_cell_.y()); j <= cell(thi.y(), grid_min_.y(), grid_cell_.y()); ++j)
        grid_[static_cast<size_t>(i) * grid_n_ + j].push_back(t);
  }
}

std::optional<SurfacePoint> PatchParametrization::lift(const Eigen::Vector2d& uv) const {
  const int i = std::clamp(static_cast<int>((uv.x() - grid_min_.x()) / grid_cell_.x()), 0, grid_n_ - 1);
  const int j = std::clamp(static_cast<int>((uv.y() - grid_min_.y()) / grid_cell_.y()), 0, grid_n_ - 1);
  // The triangle whose smallest barycentric coordinate is largest: the one
  // containing uv, or the nearest for points on edges up to round-off.
  int best = -1;
  double best_min = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_bary;
  for (int t : grid_[static_cast<size_t>(i) * grid_n_ + j]) {
    const Eigen::Vector2d &a = map_.uv[map_.triangles[t][0]], &b = map_.uv[map_.triangles[t][1]], &c = map_.uv[map_.triangles[t][2]];
    const Eigen::Vector2d ab = b - a, ac = c - a, ap = uv - a;
    const double det = ab.x() * ac.y() - ab.y() * ac.x();
    const double beta = (ap.x() * ac.y() - ap.y() * ac.x()) / det;
    const double gamma = (ab.x() * ap.y() - ab.y() * ap.x()) / det;
    const Eigen::Vector3d bary(1 - beta - gamma, beta, gamma);
    if (bary.minCoeff() > best_min) {
      best_min = bary.minCoeff();
      best = t;
      best_bary = bary;
    }
  }
  if (best < 0 || best_min < -1e-9) return std::nullopt;
  best_bary = best_bary.cwiseMax(0.0);
  best_bary /= best_bary.sum();
  const embed::RefinableMesh& mesh = patch_mesh_->mesh;
  SurfacePoint p;
  p.face = map_.triangle_faces[best];
  p.barycentric = best_bary;
  for (int k = 0; k < 3; ++k) p.position += best_bary[k] * mesh.position(map_.vertices[map_.triangles[best][k]]);
  p.normal = mesh.face_area_normal(p.face).normalized();
  return p;
}

}  // namespace quad
