#include "map/texture_transfer.hpp"

#include <algorithm>

namespace map {

std::vector<Eigen::Vector2d> planar_texcoords(const embed::RefinableMesh& mesh) {
  Eigen::Vector3d lo = mesh.position(0), hi = lo;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    lo = lo.cwiseMin(mesh.position(v));
    hi = hi.cwiseMax(mesh.position(v));
  }
  const Eigen::Vector3d extent = hi - lo;
  int normal_axis;
  extent.minCoeff(&normal_axis);
  const int u = (normal_axis + 1) % 3, w = (normal_axis + 2) % 3;
  const double size = std::max(extent[u], extent[w]);
  std::vector<Eigen::Vector2d> uv;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    uv.emplace_back((mesh.position(v)[u] - lo[u]) / size, (mesh.position(v)[w] - lo[w]) / size);
  return uv;
}

std::vector<Eigen::Vector2d> transfer_texcoords(const VertexMap& to_target, const embed::RefinableMesh& target,
                                                const std::vector<Eigen::Vector2d>& target_uv) {
  std::vector<Eigen::Vector2d> uv;
  uv.reserve(to_target.image.size());
  for (const auto& p : to_target.image) {
    const auto fv = target.face_vertices(p.face);
    uv.push_back(p.barycentric[0] * target_uv[fv[0]] + p.barycentric[1] * target_uv[fv[1]] +
                 p.barycentric[2] * target_uv[fv[2]]);
  }
  return uv;
}

}  // namespace map
