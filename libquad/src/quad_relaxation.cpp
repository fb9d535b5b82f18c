#include "quad/quad_relaxation.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

namespace quad {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>>>;

Eigen::Vector3d vector(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

/// Barycentric coordinates of q, a point of triangle abc's plane; nullopt
/// for a triangle without area.
std::optional<Eigen::Vector3d> barycentric(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                           const Eigen::Vector3d& q) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  if (!(area2 > 0)) return std::nullopt;
  const double wa = (c - b).cross(q - b).dot(n) / area2, wb = (a - c).cross(q - c).dot(n) / area2;
  return Eigen::Vector3d(wa, wb, 1 - wa - wb);
}

}  // namespace

struct SurfaceProjection::Impl {
  Impl(const embed::RefinableMesh& mesh, const std::vector<char>& face_in_surface) : mesh_(mesh) {
    primitive_of_face_.assign(mesh.num_faces(), -1);
    for (int f = 0; f < mesh.num_faces(); ++f) {
      if (!face_in_surface[f]) continue;
      const auto v = mesh.face_vertices(f);
      auto p = [&](int k) { return K::Point_3(mesh.position(v[k]).x(), mesh.position(v[k]).y(), mesh.position(v[k]).z()); };
      primitive_of_face_[f] = static_cast<int>(triangles_.size());
      triangles_.emplace_back(p(0), p(1), p(2));
      faces_.push_back(f);
    }
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.accelerate_distance_queries();
    // Vertex normals weighted by the corner angles (Thuermer and Wuethrich
    // 1998) rather than by face area as RefinableMesh::vertex_normal: they
    // do not lean towards a vertex's large triangles, so on a coarse,
    // unevenly tessellated target the relaxation sees the smooth normal that
    // other tools and the independent check see (cow template, Kraevoy: 51
    // quads inverted by that check with area weights, 28 with these;
    // docs/BENCHMARKS.md). A closed target's surface is its unrefined mesh
    // (quad_surface); on a disk it is the refined one, where a vertex a path
    // put inside a face gets that face's normal.
    vertex_normals_.assign(mesh.num_vertices(), Eigen::Vector3d::Zero());
    for (int f : faces_) {
      const auto v = mesh.face_vertices(f);
      const Eigen::Vector3d n = mesh.face_area_normal(f);
      if (!(n.norm() > 0)) continue;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d a = mesh.position(v[(k + 1) % 3]) - mesh.position(v[k]),
                              b = mesh.position(v[(k + 2) % 3]) - mesh.position(v[k]);
        vertex_normals_[v[k]] += std::atan2(a.cross(b).norm(), a.dot(b)) * n.normalized();
      }
    }
    for (auto& n : vertex_normals_)
      if (n.norm() > 0) n.normalize();
    // The target's own normals where its file gives them and they face the
    // way their face does: a flat-shaded file (one normal per face) says the
    // surface is those facets, and the independent check measures against
    // them (the bundled fish: 6 quads inverted by it with the smooth normals,
    // 0 with these; docs/BENCHMARKS.md).
    if (const auto* file = mesh.file_normals()) {
      const int n = static_cast<int>(file->corners.size());
      usable_.assign(n, 0);
      for (int f = 0; f < n; ++f) {
        const auto& c = file->corners[f];
        const Eigen::Vector3d facet =
            (mesh.position(c[1]) - mesh.position(c[0])).cross(mesh.position(c[2]) - mesh.position(c[0]));
        usable_[f] = std::all_of(file->normals[f].begin(), file->normals[f].end(),
                                 [&](const Eigen::Vector3d& normal) { return normal.dot(facet) > 0; });
      }
    }
  }

  /// The file's normal at q on original face f, if usable, interpolated in
  /// f. On an edge of a flat-shaded file the normal jumps; q then has the
  /// normal of the face the closest-point search returned, as in the
  /// independent check (the mean of both faces' normals there gave the fish
  /// 21 quads that fold against one of them).
  std::optional<Eigen::Vector3d> file_normal(int f, const Eigen::Vector3d& q) const {
    if (usable_.empty() || !usable_[f]) return std::nullopt;
    const auto& c = mesh_.file_normals()->corners[f];
    const auto& normals = mesh_.file_normals()->normals[f];
    const auto w = barycentric(mesh_.position(c[0]), mesh_.position(c[1]), mesh_.position(c[2]), q);
    if (!w) return std::nullopt;
    const Eigen::Vector3d n = (*w)[0] * normals[0] + (*w)[1] * normals[1] + (*w)[2] * normals[2];
    if (!(n.norm() > 1e-12)) return std::nullopt;
    return n.normalized();
  }

  SurfaceProjection::Projection project(const Eigen::Vector3d& p, const SurfaceProjection::Projection* near) const {
    const K::Point_3 query(p.x(), p.y(), p.z());
    const bool hinted = near && near->face >= 0 && primitive_of_face_[near->face] >= 0;
    const auto [closest, primitive] =
        hinted ? tree_.closest_point_and_primitive(
                  query, {K::Point_3(near->position.x(), near->position.y(), near->position.z()),
                          triangles_.begin() + primitive_of_face_[near->face]})
            : tree_.closest_point_and_primitive(query);
    const Eigen::Vector3d q = vector(closest);
    const int f = faces_[primitive - triangles_.begin()];
    if (const auto normal = file_normal(mesh_.original_face(f), q)) return {q, *normal, f};
    const auto v = mesh_.face_vertices(f);
    const Eigen::Vector3d a = mesh_.position(v[0]), b = mesh_.position(v[1]), c = mesh_.position(v[2]);
    Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
    if (const auto w = barycentric(a, b, c, q)) {
      const Eigen::Vector3d smooth =
          (*w)[0] * vertex_normals_[v[0]] + (*w)[1] * vertex_normals_[v[1]] + (*w)[2] * vertex_normals_[v[2]];
      if (smooth.norm() > 1e-12) normal = smooth.normalized();
    }
    return {q, normal, f};
  }

  const embed::RefinableMesh& mesh_;
  std::vector<Triangle> triangles_;
  std::vector<int> faces_;                         ///< mesh face of each triangle
  std::vector<int> primitive_of_face_;             ///< the reverse (-1: not in the surface)
  std::vector<Eigen::Vector3d> vertex_normals_;    ///< angle-weighted, unit
  std::vector<char> usable_;                       ///< per original face: its file normals; empty: none
  Tree tree_;
};

SurfaceProjection::SurfaceProjection(const embed::RefinableMesh& mesh, const std::vector<char>& face_in_surface)
    : impl_(std::make_unique<Impl>(mesh, face_in_surface)) {}
SurfaceProjection::~SurfaceProjection() = default;

SurfaceProjection::Projection SurfaceProjection::project(const Eigen::Vector3d& p) const {
  return impl_->project(p, nullptr);
}

SurfaceProjection::Projection SurfaceProjection::project(const Eigen::Vector3d& p, const Projection& near) const {
  return impl_->project(p, &near);
}

void assign_surface_normals(QuadMesh& mesh, const SurfaceProjection& surface) {
  for (size_t v = 0; v < mesh.points.size(); ++v) mesh.point_normals[v] = surface.project(mesh.points[v]).normal;
}

RelaxationResult relax_quads(QuadMesh& mesh, const SurfaceProjection& surface, const std::vector<Hold>& hold,
                             const RelaxationOptions& options) {
  RelaxationResult result;
  const int num_points = static_cast<int>(mesh.points.size());
  if (hold.size() != mesh.points.size())
    throw std::invalid_argument("relax_quads: " + std::to_string(hold.size()) + " holds for " +
                                std::to_string(num_points) + " points");
  std::vector<std::vector<int>> quads_at(num_points);
  std::vector<std::set<int>> neighbours(num_points);
  for (size_t q = 0; q < mesh.quads.size(); ++q)
    for (int k = 0; k < 4; ++k) {
      quads_at[mesh.quads[q][k]].push_back(static_cast<int>(q));
      neighbours[mesh.quads[q][k]].insert(mesh.quads[q][(k + 1) % 4]);
      neighbours[mesh.quads[q][k]].insert(mesh.quads[q][(k + 3) % 4]);
    }
  // An anchored point's mean edge length at the start: the unit of its
  // reach and of its reported shift.
  std::vector<double> mean_edge(num_points, 0.0), reach(num_points, 0.0);
  for (int v = 0; v < num_points; ++v) {
    if (hold[v] != Hold::Anchored || neighbours[v].empty()) continue;
    for (int w : neighbours[v]) mean_edge[v] += (mesh.points[w] - mesh.points[v]).norm();
    mean_edge[v] /= static_cast<double>(neighbours[v].size());
    reach[v] = options.anchor_reach * mean_edge[v];
  }
  const std::vector<Eigen::Vector3d> start = mesh.points;
  // Each point's projection, where the searches for its moves start.
  std::vector<SurfaceProjection::Projection> projection(num_points);
  for (int v = 0; v < num_points; ++v) projection[v] = surface.project(mesh.points[v]);
  std::vector<double> quality = scaled_jacobians(mesh);
  auto count_inverted = [&] { return static_cast<int>(std::count_if(quality.begin(), quality.end(), [](double j) { return j <= 0; })); };
  result.inverted_before = count_inverted();
  result.min_scaled_jacobian_before = quality.empty() ? 0 : *std::min_element(quality.begin(), quality.end());

  // A point's candidates and verdict depend only on the positions and
  // normals of the points of its quads (its own projection among them),
  // on its hold, start and reach, and on the phase's settings: one that
  // stayed is tried again only once a point of its quads has moved since
  // (the same result in less time; reading anything else in `trial`,
  // quality[] say, would break that). Stamps count the moves made.
  long long moves_made = 0;
  std::vector<long long> moved_at(num_points, -1), stayed_at(num_points, -1);
  auto unchanged_since_stayed = [&](int v) {
    if (stayed_at[v] < 0) return false;
    for (int q : quads_at[v])
      for (int w : mesh.quads[q])
        if (moved_at[w] >= stayed_at[v]) return false;
    return true;
  };
  // Rounds over the points near poor quads (everywhere: all points), each
  // corner's shortfall below `target` penalized; with keep_lowest a move
  // must also not lower the lowest corner round the point.
  auto relax_rounds = [&](int rounds, double target, bool everywhere, bool keep_lowest) {
    std::fill(stayed_at.begin(), stayed_at.end(), -1);
    for (int round = 0; round < rounds; ++round) {
      std::vector<char> active(num_points, everywhere ? 1 : 0);
      if (!everywhere) {
        for (size_t q = 0; q < mesh.quads.size(); ++q)
          if (quality[q] < options.poor_quality)
            for (int v : mesh.quads[q]) active[v] = 1;
        for (int ring = 0; ring < options.rings; ++ring) {
          std::vector<char> grown = active;
          for (int v = 0; v < num_points; ++v)
            if (active[v])
              for (int w : neighbours[v]) grown[w] = 1;
          active = std::move(grown);
        }
      }
      int moves = 0;
      for (int v = 0; v < num_points; ++v) {
        const bool stays = hold[v] == Hold::Pinned || (hold[v] == Hold::Anchored && !(reach[v] > 0));
        if (!active[v] || stays || unchanged_since_stayed(v)) continue;
        const Eigen::Vector3d old_point = mesh.points[v], old_normal = mesh.point_normals[v];
        struct Trial {
          SurfaceProjection::Projection onto;
          double penalty = 0;  ///< sum over v's quads' corners of max(0, target - J)^2
          int inverted = 0;    ///< of v's quads
          double lowest = 1;   ///< the lowest corner J of v's quads
        };
        // v at `onto`, one of the surface's points.
        auto trial_at = [&](const SurfaceProjection::Projection& onto) {
          Trial t{onto};
          mesh.points[v] = t.onto.position;
          mesh.point_normals[v] = t.onto.normal;
          for (int q : quads_at[v]) {
            const auto corners = corner_scaled_jacobians(mesh, q);
            for (double j : corners) t.penalty += std::pow(std::max(0.0, target - j), 2);
            const double lowest = *std::min_element(corners.begin(), corners.end());
            t.inverted += lowest <= 0;
            t.lowest = std::min(t.lowest, lowest);
          }
          return t;
        };
        auto trial = [&](const Eigen::Vector3d& p) { return trial_at(surface.project(p, projection[v])); };
        auto stay = [&] {
          mesh.points[v] = old_point;
          mesh.point_normals[v] = old_normal;
          stayed_at[v] = moves_made;
        };
        const Trial before = trial_at(projection[v]);  // where v was projected last
        if (before.penalty <= 1e-12) {  // no candidate can be better
          stay();
          continue;
        }
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        double spacing = 0;
        for (int w : neighbours[v]) {
          mean += mesh.points[w];
          spacing += (mesh.points[w] - old_point).norm();
        }
        mean /= static_cast<double>(neighbours[v].size());
        spacing /= static_cast<double>(neighbours[v].size());
        // Candidates: towards the neighbours' mean, and down the penalty's
        // gradient in the tangent plane (central differences).
        Eigen::Vector3d to_mean = mean - old_point;
        to_mean -= old_normal * old_normal.dot(to_mean);
        std::vector<Eigen::Vector3d> candidates;
        for (double step : {1.0, 0.5, 0.25}) candidates.push_back(old_point + step * to_mean);
        const Eigen::Vector3d t1 = old_normal.unitOrthogonal(), t2 = old_normal.cross(t1);
        const double h = 0.01 * spacing;
        const Eigen::Vector3d gradient =
            (trial(old_point + h * t1).penalty - trial(old_point - h * t1).penalty) / (2 * h) * t1 +
            (trial(old_point + h * t2).penalty - trial(old_point - h * t2).penalty) / (2 * h) * t2;
        if (gradient.norm() > 0)
          for (double step : {0.5, 0.25, 0.1, 0.05}) candidates.push_back(old_point - step * spacing * gradient.normalized());
        std::optional<Trial> best;
        for (const auto& c : candidates) {
          const Trial t = trial(c);
          const bool within = hold[v] != Hold::Anchored || (t.onto.position - start[v]).norm() <= reach[v];
          if (within && t.penalty < (best ? best->penalty : before.penalty - 1e-12) && t.inverted <= before.inverted &&
              (!keep_lowest || t.lowest >= before.lowest))
            best = t;
        }
        if (!best) {
          stay();
          continue;
        }
        projection[v] = best->onto;
        mesh.points[v] = best->onto.position;
        mesh.point_normals[v] = best->onto.normal;
        for (int q : quads_at[v]) quality[q] = scaled_jacobian(mesh, q);
        moved_at[v] = moves_made++;
        stayed_at[v] = -1;
        ++moves;
      }
      result.moves += moves;
      if (moves == 0) break;
    }
  };
  relax_rounds(options.rounds, options.target_quality, false, false);
  // What single moves left inverted, moves of whole regions may mend. Their
  // quads come out just above 0; the smoothing rounds after may not lower
  // a lowest corner, and on the templates did not lift these.
  result.untangled = untangle_quads(mesh, surface, hold, options.untangling);
  if (result.untangled > 0) {
    for (int v = 0; v < num_points; ++v) projection[v] = surface.project(mesh.points[v]);
    quality = scaled_jacobians(mesh);
  }
  relax_rounds(options.smoothing_rounds, options.smoothing_target, true, true);
  for (int v = 0; v < num_points; ++v)
    if (hold[v] == Hold::Anchored && mean_edge[v] > 0)
      result.max_anchor_shift = std::max(result.max_anchor_shift, (mesh.points[v] - start[v]).norm() / mean_edge[v]);
  result.inverted_after = count_inverted();
  result.min_scaled_jacobian_after = quality.empty() ? 0 : *std::min_element(quality.begin(), quality.end());
  return result;
}

}  // namespace quad
