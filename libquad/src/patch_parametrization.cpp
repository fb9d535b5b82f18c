#include "quad/patch_parametrization.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quad {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

bool is_on_layout(const embed::Embedding& embedding, int t_v) {
  return embedding.layout_vertex_at(t_v) != -1 || embedding.path_through_vertex(t_v) != -1;
}

/// Mesh vertices of the path of layout halfedge l_h, from its start to its end.
std::vector<int> oriented_path(const embed::Embedding& embedding, OpenMesh::HalfedgeHandle l_h) {
  const auto& layout = embedding.layout();
  std::vector<int> path = embedding.path(layout.edge_handle(l_h).idx());
  if (l_h.idx() % 2 == 1) std::reverse(path.begin(), path.end());
  return path;
}

/// tan(angle between a and b / 2), stable for small angles.
double tan_half_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.cross(b).norm() / (a.norm() * b.norm() + a.dot(b));
}

}  // namespace

PatchMesh make_patch_mesh(const embed::Embedding& embedding, const embed::Patches& patches) {
  const auto& layout = embedding.layout();
  PatchMesh pm;
  pm.mesh = embedding.mesh();
  pm.face_patch = patches.face_patch;

  // Floater's condition: an edge inside a patch between two of its boundary
  // vertices would be mapped onto a chord of the polygon, possibly along a
  // side. Splitting it adds an interior vertex. Vertices on a path or at a
  // landmark next to a patch face are on that patch's boundary.
  const embed::RefinableMesh& mesh = pm.mesh;
  std::vector<int> dividing;
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (mesh.is_boundary_edge(e) || embedding.path_on_edge(e) != -1) continue;
    const int h = embed::RefinableMesh::halfedge_of(e);
    if (pm.face_patch[mesh.face(h)] < 0) continue;
    if (is_on_layout(embedding, mesh.from_vertex(h)) && is_on_layout(embedding, mesh.to_vertex(h)))
      dividing.push_back(e);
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
  for (auto l_f : layout.faces()) {
    auto& loop = pm.boundary[l_f.idx()];
    for (auto l_h : layout.fh_range(l_f)) {
      pm.corner_index[l_f.idx()].push_back(static_cast<int>(loop.size()));
      const auto path = oriented_path(embedding, l_h);
      loop.insert(loop.end(), path.begin(), path.end() - 1);  // the end is the next side's start
    }
  }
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

  // Local vertices: the boundary loop first, then the interior.
  std::vector<int> local(mesh.num_vertices(), -1);
  for (int v : loop) {
    local[v] = static_cast<int>(vertices_.size());
    vertices_.push_back(v);
  }
  num_boundary_ = static_cast<int>(vertices_.size());
  for (int f : patch_mesh.faces[layout_face]) {
    std::array<int, 3> tri;
    const auto fv = mesh.face_vertices(f);
    for (int k = 0; k < 3; ++k) {
      if (local[fv[k]] == -1) {
        local[fv[k]] = static_cast<int>(vertices_.size());
        vertices_.push_back(fv[k]);
      }
      tri[k] = local[fv[k]];
    }
    triangles_.push_back(tri);
    triangle_faces_.push_back(f);
  }

  // Boundary: each side's vertices spaced by arc length between its corners.
  uv_.assign(vertices_.size(), Eigen::Vector2d::Zero());
  const int n = static_cast<int>(corner_index.size());
  for (int k = 0; k < n; ++k) {
    const int begin = corner_index[k];
    const int end = k + 1 < n ? corner_index[k + 1] : num_boundary_;
    std::vector<double> arc{0};
    for (int i = begin; i < end; ++i) {
      const int a = loop[i], b = loop[(i + 1) % num_boundary_];
      arc.push_back(arc.back() + (mesh.position(a) - mesh.position(b)).norm());
    }
    const Eigen::Vector2d &c0 = corners_[k], &c1 = corners_[(k + 1) % n];
    for (int i = begin; i < end; ++i) uv_[i] = c0 + (arc[i - begin] / arc.back()) * (c1 - c0);
  }

  if (!solve(Weights::MeanValue) || count_folded() > 0) {
    weights_ = Weights::Uniform;
    if (!solve(Weights::Uniform) || count_folded() > 0)
      throw std::runtime_error("patch of layout face " + std::to_string(layout_face) +
                               ": the map onto its polygon folds " + std::to_string(count_folded()) +
                               " triangles even with uniform weights");
  }
  build_grid();
}

bool PatchParametrization::solve(Weights weights) {
  const embed::RefinableMesh& mesh = patch_mesh_->mesh;
  const int num_vertices = static_cast<int>(vertices_.size());
  const int num_interior = num_vertices - num_boundary_;
  if (num_interior == 0) return true;
  // Row i: sum_j w_ij (u_i - u_j) = 0 over the neighbours j of interior vertex i.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(num_interior, 2);
  auto add = [&](int i, int j, double w) {
    const int row = i - num_boundary_;
    entries.emplace_back(row, row, w);
    if (j >= num_boundary_) entries.emplace_back(row, j - num_boundary_, -w);
    else rhs.row(row) += w * uv_[j].transpose();
  };
  for (const auto& tri : triangles_) {
    for (int k = 0; k < 3; ++k) {
      const int i = tri[k], j = tri[(k + 1) % 3], l = tri[(k + 2) % 3];
      if (i < num_boundary_) continue;
      if (weights == Weights::Uniform) {
        // Each interior edge lies in two triangles: half a unit from each.
        add(i, j, 0.5);
        add(i, l, 0.5);
        continue;
      }
      const Eigen::Vector3d xi = mesh.position(vertices_[i]);
      const Eigen::Vector3d dj = mesh.position(vertices_[j]) - xi, dl = mesh.position(vertices_[l]) - xi;
      const double t = tan_half_angle(dj, dl);
      const double wj = t / dj.norm(), wl = t / dl.norm();
      if (!std::isfinite(wj) || !std::isfinite(wl) || wj <= 0 || wl <= 0) return false;
      add(i, j, wj);
      add(i, l, wl);
    }
  }
  Eigen::SparseMatrix<double> a(num_interior, num_interior);
  a.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success) return false;
  const Eigen::MatrixXd x = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !x.allFinite()) return false;
  for (int r = 0; r < num_interior; ++r) uv_[num_boundary_ + r] = x.row(r).transpose();
  return true;
}

int PatchParametrization::count_folded() const {
  int folded = 0;
  for (const auto& t : triangles_) {
    const Kernel::Point_2 a(uv_[t[0]].x(), uv_[t[0]].y()), b(uv_[t[1]].x(), uv_[t[1]].y()),
        c(uv_[t[2]].x(), uv_[t[2]].y());
    if (CGAL::orientation(a, b, c) != CGAL::LEFT_TURN) ++folded;
  }
  return folded;
}

void PatchParametrization::build_grid() {
  Eigen::Vector2d lo = uv_[0], hi = uv_[0];
  for (const auto& p : uv_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  grid_n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(triangles_.size()))));
  grid_min_ = lo;
  grid_cell_ = ((hi - lo) / grid_n_).cwiseMax(Eigen::Vector2d::Constant(1e-300));
  grid_.assign(static_cast<size_t>(grid_n_) * grid_n_, {});
  auto cell = [&](double x, double lo_x, double size) {
    return std::clamp(static_cast<int>((x - lo_x) / size), 0, grid_n_ - 1);
  };
  for (int t = 0; t < num_triangles(); ++t) {
    Eigen::Vector2d tlo = uv_[triangles_[t][0]], thi = tlo;
    for (int v : triangles_[t]) {
      tlo = tlo.cwiseMin(uv_[v]);
      thi = thi.cwiseMax(uv_[v]);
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
    const Eigen::Vector2d &a = uv_[triangles_[t][0]], &b = uv_[triangles_[t][1]], &c = uv_[triangles_[t][2]];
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
  p.face = triangle_faces_[best];
  p.barycentric = best_bary;
  for (int k = 0; k < 3; ++k) p.position += best_bary[k] * mesh.position(vertices_[triangles_[best][k]]);
  p.normal = mesh.face_area_normal(p.face).normalized();
  return p;
}

}  // namespace quad
