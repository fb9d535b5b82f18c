#include "quad/tutte_map.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <cmath>

namespace quad {

using embed::RefinableMesh;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

/// tan(angle between a and b / 2), stable for small angles.
double tan_half_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.cross(b).norm() / (a.norm() * b.norm() + a.dot(b));
}

/// Solves for the interior positions; false if the weights or the solve fail.
bool solve(const RefinableMesh& mesh, DiskMap& map, DiskMapWeights weights) {
  const int num_interior = static_cast<int>(map.vertices.size()) - map.num_boundary;
  if (num_interior == 0) return true;
  // Row i: sum_j w_ij (u_i - u_j) = 0 over the neighbours j of interior vertex i.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(num_interior, 2);
  auto add = [&](int i, int j, double w) {
    const int row = i - map.num_boundary;
    entries.emplace_back(row, row, w);
    if (j >= map.num_boundary) entries.emplace_back(row, j - map.num_boundary, -w);
    else rhs.row(row) += w * map.uv[j].transpose();
  };
  for (const auto& tri : map.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int i = tri[k], j = tri[(k + 1) % 3], l = tri[(k + 2) % 3];
      if (i < map.num_boundary) continue;
      if (weights == DiskMapWeights::Uniform) {
        // Each interior edge lies in two triangles: half a unit from each.
        add(i, j, 0.5);
        add(i, l, 0.5);
        continue;
      }
      const Eigen::Vector3d xi = mesh.position(map.vertices[i]);
      const Eigen::Vector3d dj = mesh.position(map.vertices[j]) - xi, dl = mesh.position(map.vertices[l]) - xi;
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
  for (int r = 0; r < num_interior; ++r) map.uv[map.num_boundary + r] = x.row(r).transpose();
  return true;
}

}  // namespace

int count_folded(const DiskMap& map) {
  int folded = 0;
  for (const auto& t : map.triangles) {
    const Kernel::Point_2 a(map.uv[t[0]].x(), map.uv[t[0]].y()), b(map.uv[t[1]].x(), map.uv[t[1]].y()),
        c(map.uv[t[2]].x(), map.uv[t[2]].y());
    if (CGAL::orientation(a, b, c) != CGAL::LEFT_TURN) ++folded;
  }
  return folded;
}

DiskMap map_disk(const RefinableMesh& mesh, const std::vector<int>& faces, const std::vector<int>& loop,
                 const std::vector<Eigen::Vector2d>& loop_uv) {
  DiskMap map;
  std::vector<int> local(mesh.num_vertices(), -1);
  for (size_t i = 0; i < loop.size(); ++i) {
    local[loop[i]] = static_cast<int>(i);
    map.vertices.push_back(loop[i]);
  }
  map.num_boundary = static_cast<int>(loop.size());
  for (int f : faces) {
    std::array<int, 3> tri;
    const auto fv = mesh.face_vertices(f);
    for (int k = 0; k < 3; ++k) {
      if (local[fv[k]] == -1) {
        local[fv[k]] = static_cast<int>(map.vertices.size());
        map.vertices.push_back(fv[k]);
      }
      tri[k] = local[fv[k]];
    }
    map.triangles.push_back(tri);
    map.triangle_faces.push_back(f);
  }
  map.uv.assign(map.vertices.size(), Eigen::Vector2d::Zero());
  for (size_t i = 0; i < loop.size(); ++i) map.uv[i] = loop_uv[i];

  for (auto weights : {DiskMapWeights::MeanValue, DiskMapWeights::Uniform}) {
    map.weights = weights;
    map.folded = solve(mesh, map, weights) ? count_folded(map) : static_cast<int>(map.triangles.size());
    if (map.folded == 0) break;
  }
  return map;
}

}  // namespace quad
