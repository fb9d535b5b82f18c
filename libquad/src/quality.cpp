#include "quad/quad_mesh.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

namespace quad {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>>>;

K::Point_3 point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

/// Largest distance from the sample points of `triangles` (vertices, edge
/// midpoints, centroids) to the surface in `tree`.
double max_distance(const std::vector<Triangle>& triangles, const Tree& tree) {
  double worst = 0;
  for (const auto& t : triangles) {
    const K::Point_3 samples[] = {t[0], t[1], t[2], CGAL::midpoint(t[0], t[1]), CGAL::midpoint(t[1], t[2]),
                                  CGAL::midpoint(t[2], t[0]), CGAL::centroid(t[0], t[1], t[2])};
    for (const auto& s : samples) worst = std::max(worst, tree.squared_distance(s));
  }
  return std::sqrt(worst);
}

}  // namespace

std::array<double, 4> corner_scaled_jacobians(const QuadMesh& mesh, int quad) {
  // Each corner against the surface normal under it: on a curved surface a
  // quad's mean normal can hide a corner that folds against its own normal
  // (the independent check, scripts/bench, measures it so too).
  const auto& q = mesh.quads[quad];
  std::array<double, 4> corners;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& p = mesh.points[q[k]];
    const Eigen::Vector3d a = mesh.points[q[(k + 1) % 4]] - p, b = mesh.points[q[(k + 3) % 4]] - p;
    const double denom = a.norm() * b.norm();
    corners[k] = denom > 0 ? a.cross(b).dot(mesh.point_normals[q[k]]) / denom : 0.0;
  }
  return corners;
}

double scaled_jacobian(const QuadMesh& mesh, int quad) {
  const auto corners = corner_scaled_jacobians(mesh, quad);
  return *std::min_element(corners.begin(), corners.end());
}

std::vector<double> scaled_jacobians(const QuadMesh& mesh) {
  std::vector<double> result;
  result.reserve(mesh.quads.size());
  for (size_t q = 0; q < mesh.quads.size(); ++q) result.push_back(scaled_jacobian(mesh, static_cast<int>(q)));
  return result;
}

std::vector<double> aspect_ratios(const QuadMesh& mesh) {
  std::vector<double> result;
  result.reserve(mesh.quads.size());
  for (const auto& quad : mesh.quads) {
    double pair[2] = {0, 0};
    for (int k = 0; k < 4; ++k) pair[k % 2] += (mesh.points[quad[(k + 1) % 4]] - mesh.points[quad[k]]).norm();
    const double shorter = std::min(pair[0], pair[1]), longer = std::max(pair[0], pair[1]);
    result.push_back(shorter > 0 ? longer / shorter : std::numeric_limits<double>::infinity());
  }
  return result;
}

QuadSurface quad_surface(const embed::RefinableMesh& refined_target, const std::vector<int>& refined_face_patch) {
  QuadSurface surface{refined_target, refined_face_patch};
  if (std::all_of(refined_face_patch.begin(), refined_face_patch.end(), [](int p) { return p >= 0; })) {
    while (surface.mesh.num_splits() > 0) surface.mesh.undo_split();
    surface.face_patch.assign(surface.mesh.num_faces(), 0);
  }
  return surface;
}

QuadQuality measure_quality(const QuadMesh& mesh, int patch_count, const embed::RefinableMesh& refined_target,
                            const std::vector<int>& refined_face_patch) {
  const QuadSurface surface = quad_surface(refined_target, refined_face_patch);
  const embed::RefinableMesh& target = surface.mesh;
  const std::vector<int>& face_patch = surface.face_patch;
  QuadQuality q;
  q.quad_count = static_cast<int>(mesh.quads.size());
  q.patch_count = patch_count;

  Eigen::Vector3d lo = target.position(0), hi = lo;
  for (int v = 0; v < target.num_vertices(); ++v) {
    lo = lo.cwiseMin(target.position(v));
    hi = hi.cwiseMax(target.position(v));
  }
  const double diagonal = (hi - lo).norm();

  const auto jacobians = scaled_jacobians(mesh);
  q.min_scaled_jacobian = jacobians.empty() ? 0 : *std::min_element(jacobians.begin(), jacobians.end());
  double sum = 0;
  for (double j : jacobians) sum += j;
  q.mean_scaled_jacobian = jacobians.empty() ? 0 : sum / jacobians.size();
  std::vector<double> aspects = aspect_ratios(mesh);
  auto percentile = [&](double fraction) {  // nearest rank
    if (aspects.empty()) return 0.0;
    const size_t rank = static_cast<size_t>(std::ceil(fraction * aspects.size())) - 1;
    std::nth_element(aspects.begin(), aspects.begin() + rank, aspects.end());
    return aspects[rank];
  };
  q.median_aspect_ratio = percentile(0.5);
  q.p90_aspect_ratio = percentile(0.9);
  for (size_t i = 0; i < mesh.quads.size(); ++i) {
    const auto& quad = mesh.quads[i];
    bool degenerate = false;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& p = mesh.points[quad[k]];
      const Eigen::Vector3d a = mesh.points[quad[(k + 1) % 4]] - p, b = mesh.points[quad[(k + 3) % 4]] - p;
      if (a.norm() < 1e-12 * diagonal) degenerate = true;
      if (a.norm() > 0 && b.norm() > 0) {
        const double angle = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
        q.max_angle_deviation_deg = std::max(q.max_angle_deviation_deg, std::abs(angle - 90));
      }
    }
    if (degenerate) ++q.degenerate_quads;
    else if (jacobians[i] <= 0) ++q.flipped_quads;
  }

  // Valences: quads per vertex; boundary vertices touch an edge used by one quad.
  std::vector<int> valence(mesh.points.size(), 0);
  std::unordered_map<long long, int> edge_use;
  auto key = [](int a, int b) { return (static_cast<long long>(std::min(a, b)) << 32) | std::max(a, b); };
  for (const auto& quad : mesh.quads)
    for (int k = 0; k < 4; ++k) {
      ++valence[quad[k]];
      ++edge_use[key(quad[k], quad[(k + 1) % 4])];
    }
  std::vector<char> on_boundary(mesh.points.size(), 0);
  for (const auto& [k, uses] : edge_use)
    if (uses == 1) on_boundary[k >> 32] = on_boundary[k & 0xffffffff] = 1;
  std::map<int, int> irregular;
  for (size_t v = 0; v < mesh.points.size(); ++v) {
    if (on_boundary[v]) ++q.boundary_vertices;
    else if (valence[v] != 4) ++irregular[valence[v]];
  }
  q.irregular_valences.assign(irregular.begin(), irregular.end());

  std::vector<Triangle> quad_triangles, target_triangles;
  for (const auto& quad : mesh.quads) {
    quad_triangles.emplace_back(point(mesh.points[quad[0]]), point(mesh.points[quad[1]]), point(mesh.points[quad[2]]));
    quad_triangles.emplace_back(point(mesh.points[quad[0]]), point(mesh.points[quad[2]]), point(mesh.points[quad[3]]));
  }
  for (int f = 0; f < target.num_faces(); ++f) {
    if (face_patch[f] < 0) continue;
    const auto v = target.face_vertices(f);
    target_triangles.emplace_back(point(target.position(v[0])), point(target.position(v[1])),
                                  point(target.position(v[2])));
  }
  if (!quad_triangles.empty() && diagonal > 0) {
    Tree target_tree(target_triangles.begin(), target_triangles.end());
    Tree quad_tree(quad_triangles.begin(), quad_triangles.end());
    target_tree.accelerate_distance_queries();
    quad_tree.accelerate_distance_queries();
    // The target's side: its vertices in patches, at most kMaxTargetSamples
    // of them at an even stride (a refined target can have millions).
    constexpr size_t kMaxTargetSamples = 200000;
    std::vector<char> in_patch(target.num_vertices(), 0);
    for (int f = 0; f < target.num_faces(); ++f)
      if (face_patch[f] >= 0)
        for (int v : target.face_vertices(f)) in_patch[v] = 1;
    std::vector<int> samples;
    for (int v = 0; v < target.num_vertices(); ++v)
      if (in_patch[v]) samples.push_back(v);
    const size_t stride = std::max<size_t>(1, (samples.size() + kMaxTargetSamples - 1) / kMaxTargetSamples);
    double target_side = 0;
    for (size_t i = 0; i < samples.size(); i += stride)
      target_side = std::max(target_side, quad_tree.squared_distance(point(target.position(samples[i]))));
    q.hausdorff_relative = std::max(max_distance(quad_triangles, target_tree), std::sqrt(target_side)) / diagonal;
  }
  return q;
}

}  // namespace quad
