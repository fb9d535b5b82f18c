#include "quad/seamless_parametrization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace quad {

namespace {

std::uint64_t directed_edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

constexpr double kInsideTolerance = 1e-9;

}  // namespace

Eigen::Vector2d SeamlessParametrization::Motion::apply(const Eigen::Vector2d& p) const {
  return rotation * p + offset;
}

SeamlessParametrization::Motion SeamlessParametrization::Motion::after(const Motion& first) const {
  return {rotation * first.rotation, rotation * first.offset + offset};
}

SeamlessParametrization::Motion SeamlessParametrization::Motion::inverse() const {
  return {rotation.transpose(), -(rotation.transpose() * offset)};
}

SeamlessParametrization::SeamlessParametrization(const PatchMesh& patch_mesh, std::vector<PolygonPatch> patches,
                                                 const SeamlessSettings& settings)
    : patch_mesh_(&patch_mesh), patches_(std::move(patches)) {
  const embed::RefinableMesh& mesh = patch_mesh.mesh;
  const int num_patches = static_cast<int>(patches_.size());

  // Start maps: every patch onto its polygon, each side by arc length
  // between its corners and T-junctions. A side is cut at its T-junctions
  // into segments, each glued to one neighbour.
  struct Segment {
    int begin = 0, end = 0;  ///< loop positions
    Eigen::Vector2d from, to;
  };
  std::vector<std::vector<Segment>> segments(num_patches);
  std::vector<DiskMap> maps;
  std::vector<std::vector<int>> loop_segment(num_patches);  // segment of each loop position (-1: a corner or T-junction)
  std::unordered_map<std::uint64_t, std::pair<int, int>> segment_of_edge;  // directed loop edge -> (patch, segment)
  for (int p = 0; p < num_patches; ++p) {
    const PolygonPatch& polygon = patches_[p];
    if (polygon.loop_corner.size() != polygon.corners.size() || polygon.corners.size() < 3)
      throw std::invalid_argument("seamless parametrization: patch of layout face " +
                                  std::to_string(polygon.layout_face) + " has " +
                                  std::to_string(polygon.corners.size()) + " corners and " +
                                  std::to_string(polygon.loop_corner.size()) + " corner positions");
    const auto& loop = patch_mesh.boundary[polygon.layout_face];
    const int n = static_cast<int>(loop.size());
    std::vector<std::pair<int, Eigen::Vector2d>> breaks;
    for (size_t k = 0; k < polygon.corners.size(); ++k) breaks.push_back({polygon.loop_corner[k], polygon.corners[k]});
    breaks.insert(breaks.end(), polygon.side_nodes.begin(), polygon.side_nodes.end());
    const int first = polygon.loop_corner[0];
    std::sort(breaks.begin(), breaks.end(),
              [&](const auto& x, const auto& y) { return (x.first - first + n) % n < (y.first - first + n) % n; });
    loop_segment[p].assign(n, -1);
    std::vector<int> break_at;
    std::vector<Eigen::Vector2d> break_uv;
    for (size_t i = 0; i < breaks.size(); ++i) {
      const auto& [begin, from] = breaks[i];
      const auto& [end, to] = breaks[(i + 1) % breaks.size()];
      const int s = static_cast<int>(segments[p].size());
      segments[p].push_back({begin, end, from, to});
      const int length = (end - begin + n) % n;
      for (int j = 0; j < length; ++j) {
        segment_of_edge[directed_edge_key(loop[(begin + j) % n], loop[(begin + j + 1) % n])] = {p, s};
        if (j > 0) loop_segment[p][(begin + j) % n] = s;
      }
      break_at.push_back(begin);
      break_uv.push_back(from);
    }
    const std::vector<Eigen::Vector2d> loop_uv = place_on_polygon(mesh, loop, break_at, break_uv);
    maps.push_back(map_disk(mesh, patch_mesh.faces[polygon.layout_face], loop, loop_uv));
    uniform_weight_patches_ += maps.back().weights == DiskMapWeights::Uniform;
    if (maps.back().folded > 0)
      throw std::runtime_error("patch of layout face " + std::to_string(polygon.layout_face) +
                               ": the map onto its polygon folds " + std::to_string(maps.back().folded) +
                               " triangles even with uniform weights");
  }

  // Transitions: segment s of patch p is glued to the segment of the patch
  // across its first edge; the motion takes p's segment onto that one, reversed.
  std::vector<std::vector<int>> partner_patch(num_patches);
  std::vector<std::vector<Motion>> transition(num_patches);
  for (int p = 0; p < num_patches; ++p) {
    const auto& loop = patch_mesh.boundary[patches_[p].layout_face];
    const int n = static_cast<int>(loop.size());
    partner_patch[p].assign(segments[p].size(), -1);
    transition[p].resize(segments[p].size());
    for (size_t s = 0; s < segments[p].size(); ++s) {
      const Segment& seg = segments[p][s];
      const auto it = segment_of_edge.find(directed_edge_key(loop[(seg.begin + 1) % n], loop[seg.begin]));
      if (it == segment_of_edge.end()) continue;  // the boundary of a disk layout
      const auto [q, j] = it->second;
      partner_patch[p][s] = q;
      const Eigen::Vector2d p0 = seg.from, p1 = seg.to;
      const Eigen::Vector2d q0 = segments[q][j].to, q1 = segments[q][j].from;
      const Eigen::Vector2d dp = p1 - p0, dq = q1 - q0;
      const double length2 = dp.squaredNorm();
      if (std::abs(length2 - dq.squaredNorm()) > 1e-12 * length2)
        throw std::runtime_error("layout faces " + std::to_string(patches_[p].layout_face) + " and " +
                                 std::to_string(patches_[q].layout_face) + " give their common side the lengths " +
                                 std::to_string(dp.norm()) + " and " + std::to_string(dq.norm()));
      // The rotation taking dp to dq: exact for the axis-parallel integer
      // sides of rectangles, so their transitions are exact quarter turns.
      const double cosine = dp.dot(dq) / length2, sine = (dp.x() * dq.y() - dp.y() * dq.x()) / length2;
      Motion m;
      m.rotation << cosine, -sine, sine, cosine;
      m.offset = q0 - m.rotation * p0;
      transition[p][s] = m;
    }
  }

  // Movable nodes: each occurrence (a break of a patch's loop) with the
  // polygon's angle there; a node that is a corner of every polygon round it
  // and round which they turn once gets, per patch, the motion from its
  // first patch's chart into that patch's, found by crossing the segments
  // that end at it.
  std::unordered_map<std::uint64_t, Motion> node_motion;  // key (patch, vertex) -> from the owner's chart
  std::unordered_map<int, int> node_owner;                 // vertex -> its first patch
  {
    const std::unordered_set<int> movable(settings.movable_nodes.begin(), settings.movable_nodes.end());
    struct Occurrence {
      int patch, segment;  ///< the segment that begins at the node
    };
    std::unordered_map<int, std::vector<Occurrence>> occurrences;
    for (int p = 0; p < num_patches; ++p) {
      const auto& loop = patch_mesh.boundary[patches_[p].layout_face];
      for (size_t s = 0; s < segments[p].size(); ++s)
        if (movable.count(loop[segments[p][s].begin])) occurrences[loop[segments[p][s].begin]].push_back({p, int(s)});
    }
    for (const auto& [v, occ] : occurrences) {
      double turn = 0;
      bool glued = true, corner_everywhere = true;
      for (const Occurrence& o : occ) {
        const auto& segs = segments[o.patch];
        const int before = (o.segment + static_cast<int>(segs.size()) - 1) % static_cast<int>(segs.size());
        const Eigen::Vector2d next = segs[o.segment].to - segs[o.segment].from;
        const Eigen::Vector2d previous = segs[before].from - segs[o.segment].from;
        double angle = std::atan2(next.x() * previous.y() - next.y() * previous.x(), next.dot(previous));
        if (angle <= 0) angle += 2 * M_PI;
        corner_everywhere = corner_everywhere && std::abs(angle - M_PI) > 1e-9;
        turn += angle;
        glued = glued && partner_patch[o.patch][o.segment] >= 0 && partner_patch[o.patch][before] >= 0;
      }
      std::unordered_map<int, int> seen;
      for (const Occurrence& o : occ) ++seen[o.patch];
      const bool once_per_patch = std::all_of(seen.begin(), seen.end(), [](const auto& e) { return e.second == 1; });
      if (!glued || !corner_everywhere || !once_per_patch || std::abs(turn - 2 * M_PI) > 1e-9) continue;
      std::unordered_map<int, int> segment_at;  // patch -> its segment beginning at v
      for (const Occurrence& o : occ) segment_at[o.patch] = o.segment;
      std::vector<int> queue{occ.front().patch};
      std::unordered_map<int, Motion> motion{{occ.front().patch, Motion{}}};
      for (size_t i = 0; i < queue.size(); ++i) {
        const int p = queue[i];
        const int s = segment_at.at(p), n = static_cast<int>(segments[p].size());
        for (int side : {s, (s + n - 1) % n}) {
          const int q = partner_patch[p][side];
          if (motion.count(q) || !segment_at.count(q)) continue;
          motion[q] = transition[p][side].after(motion.at(p));
          queue.push_back(q);
        }
      }
      if (motion.size() != occ.size()) continue;
      // The crossings the search did not take (the one closing the loop
      // round the node) must agree too: the charts then fit round it.
      bool consistent = true;
      for (const Occurrence& o : occ) {
        const int n = static_cast<int>(segments[o.patch].size());
        for (int side : {o.segment, (o.segment + n - 1) % n}) {
          const Motion crossed = transition[o.patch][side].after(motion.at(o.patch));
          const Motion& known = motion.at(partner_patch[o.patch][side]);
          consistent = consistent && (crossed.rotation - known.rotation).norm() <= 1e-9 &&
                       (crossed.offset - known.offset).norm() <= 1e-9 * (1 + known.offset.norm());
        }
      }
      if (!consistent) continue;
      for (const auto& [p, m] : motion) node_motion[directed_edge_key(p, v)] = m;
      node_owner[v] = occ.front().patch;
      ++moved_nodes_;
    }
  }

  // Variables: one per interior vertex, one per vertex inside a glued side
  // (owned by the first patch that meets it; the other sees it through the
  // transition), one per movable node (owned by its first patch), none for
  // other corners and the sides of a disk layout's boundary.
  struct Owner {
    int variable = -1, patch = -1, side = -1;
  };
  std::unordered_map<int, int> node_variable;
  std::unordered_map<int, Owner> side_vertex_owner;
  std::vector<std::vector<CornerSource>> sources(num_patches);
  for (int p = 0; p < num_patches; ++p) {
    const DiskMap& map = maps[p];
    sources[p].resize(map.vertices.size());
    for (size_t lv = 0; lv < map.vertices.size(); ++lv) {
      CornerSource& source = sources[p][lv];
      const int side = lv < static_cast<size_t>(map.num_boundary) ? loop_segment[p][lv] : -2;
      if (side == -1 && node_owner.count(map.vertices[lv])) {
        const int v = map.vertices[lv];
        if (node_owner.at(v) == p) {  // the first patch of v: patches are visited in order
          node_variable[v] = problem_.num_variables++;
          x_.push_back(map.uv[lv]);
        }
        const Motion& m = node_motion.at(directed_edge_key(p, v));
        source = {node_variable.at(v), m.rotation, m.offset};
        continue;
      }
      const bool pinned = side == -1 || (side >= 0 && partner_patch[p][side] < 0);
      if (pinned) {
        source.offset = map.uv[lv];
        continue;
      }
      if (side >= 0) {
        const auto it = side_vertex_owner.find(map.vertices[lv]);
        if (it != side_vertex_owner.end()) {
          const Motion& m = transition[it->second.patch][it->second.side];
          source = {it->second.variable, m.rotation, m.offset};
          continue;
        }
      }
      source.variable = problem_.num_variables++;
      x_.push_back(map.uv[lv]);
      if (side >= 0) side_vertex_owner[map.vertices[lv]] = {source.variable, p, side};
    }
  }

  // Triangles, and how a walk crosses from one to the next.
  std::vector<int> face_triangle(mesh.num_faces(), -1);
  first_triangle_.assign(num_patches, -1);
  const double scale = 1 / settings.unit_length;
  for (int p = 0; p < num_patches; ++p) {
    const DiskMap& map = maps[p];
    first_triangle_[p] = static_cast<int>(problem_.rest.size());
    for (size_t t = 0; t < map.triangles.size(); ++t) {
      std::array<Eigen::Vector3d, 3> rest;
      std::array<CornerSource, 3> corners;
      for (int k = 0; k < 3; ++k) {
        rest[k] = scale * mesh.position(map.vertices[map.triangles[t][k]]);
        corners[k] = sources[p][map.triangles[t][k]];
      }
      face_triangle[map.triangle_faces[t]] = static_cast<int>(problem_.rest.size());
      problem_.rest.push_back(rest);
      problem_.corners.push_back(corners);
      triangle_patch_.push_back(p);
      triangle_face_.push_back(map.triangle_faces[t]);
    }
  }
  neighbours_.resize(problem_.rest.size());
  crossing_.resize(problem_.rest.size());
  for (size_t t = 0; t < problem_.rest.size(); ++t) {
    const auto fv = mesh.face_vertices(triangle_face_[t]);
    for (int k = 0; k < 3; ++k) {
      const int a = fv[(k + 1) % 3], b = fv[(k + 2) % 3];
      const int across = mesh.face(embed::RefinableMesh::twin(mesh.find_halfedge(a, b)));
      neighbours_[t][k] = across == embed::RefinableMesh::kInvalid ? -1 : face_triangle[across];
      if (neighbours_[t][k] >= 0 && triangle_patch_[neighbours_[t][k]] != triangle_patch_[t]) {
        const auto [p, side] = segment_of_edge.at(directed_edge_key(a, b));
        crossing_[t][k] = transition[p][side];
      }
    }
  }

  if (settings.corner_weight > 0) {
    std::vector<std::vector<Eigen::Vector3d>> corner_points(num_patches);  // in the rest shapes' units
    for (int p = 0; p < num_patches; ++p)
      for (int k : patches_[p].loop_corner)
        corner_points[p].push_back(scale * mesh.position(patch_mesh.boundary[patches_[p].layout_face][k]));
    problem_.isometric_weight.resize(problem_.rest.size());
    for (size_t t = 0; t < problem_.rest.size(); ++t) {
      const Eigen::Vector3d centroid = (problem_.rest[t][0] + problem_.rest[t][1] + problem_.rest[t][2]) / 3;
      double d2 = std::numeric_limits<double>::infinity();
      for (const auto& c : corner_points[triangle_patch_[t]]) d2 = std::min(d2, (c - centroid).squaredNorm());
      problem_.isometric_weight[t] =
          settings.corner_weight * std::exp(-d2 / (settings.corner_radius * settings.corner_radius));
    }
  }
  if (problem_.num_variables > settings.max_variables) {
    energy_ = {distortion_energy(problem_, x_, settings.solver)};
    return;
  }
  // No solver kept here: quad meshing would hold its factorization through
  // the extraction; reoptimize makes one.
  DistortionResult solved = minimize_distortion(problem_, x_, settings.solver);
  x_ = std::move(solved.x);
  energy_ = std::move(solved.energy);
  optimized_ = true;
  if (settings.max_aspect > 1 && settings.aspect_rounds > 0) free_aspect(settings);
}

void SeamlessParametrization::free_aspect(const SeamlessSettings& settings) {
  const double bound = std::log(settings.max_aspect);
  const size_t num_triangles = problem_.rest.size();
  problem_.plane_metric.assign(num_triangles, PlaneMetric{});
  DistortionSolver solver(problem_);
  DistortionSettings round_settings = settings.solver;
  round_settings.max_iterations = settings.aspect_round_iterations;
  for (int round = 0; round < settings.aspect_rounds; ++round) {
    for (size_t t = 0; t < num_triangles; ++t) {
      const Eigen::Matrix2d rest = rest_edge_matrix(problem_.rest[t]);
      const auto uv = triangle_uv(static_cast<int>(t));
      Eigen::Matrix2d plane;
      plane << uv[1] - uv[0], uv[2] - uv[0];
      // Columns: the model vectors per unit of u and of v.
      const Eigen::Matrix2d inverse_map = rest * plane.inverse();
      const double log_ratio = std::log(inverse_map.col(0).norm() / inverse_map.col(1).norm());
      if (!std::isfinite(log_ratio)) continue;  // a sliver: it has no energy
      const double r = std::clamp(log_ratio, -bound, bound);
      problem_.plane_metric[t].at = Eigen::Vector2d(std::exp(r / 2), std::exp(-r / 2)).asDiagonal();
    }
    DistortionResult solved = solver.minimize(problem_, x_, round_settings);
    x_ = std::move(solved.x);
    aspect_iterations_ += static_cast<int>(solved.energy.size()) - 1;
  }
}

std::array<Eigen::Vector2d, 3> SeamlessParametrization::triangle_uv(int triangle) const {
  const auto& c = problem_.corners[triangle];
  return {corner_position(c[0], x_), corner_position(c[1], x_), corner_position(c[2], x_)};
}

Eigen::Vector3d SeamlessParametrization::barycentric(int triangle, const Eigen::Vector2d& uv) const {
  const auto c = triangle_uv(triangle);
  const Eigen::Vector2d ab = c[1] - c[0], ac = c[2] - c[0], ap = uv - c[0];
  const double det = ab.x() * ac.y() - ab.y() * ac.x();
  const double beta = (ap.x() * ac.y() - ap.y() * ac.x()) / det;
  const double gamma = (ab.x() * ap.y() - ab.y() * ap.x()) / det;
  return {1 - beta - gamma, beta, gamma};
}

SurfacePoint SeamlessParametrization::surface_point(const Location& location) const {
  Eigen::Vector3d bary = location.barycentric.cwiseMax(0.0);  // round-off just outside an edge
  bary /= bary.sum();
  const embed::RefinableMesh& mesh = patch_mesh_->mesh;
  SurfacePoint p;
  p.face = triangle_face_[location.triangle];
  p.barycentric = bary;
  const auto fv = mesh.face_vertices(p.face);
  for (int k = 0; k < 3; ++k) p.position += bary[k] * mesh.position(fv[k]);
  p.normal = mesh.face_area_normal(p.face).normalized();
  return p;
}

std::optional<SurfacePoint> SeamlessParametrization::lift(int patch, const Eigen::Vector2d& uv, int* hint) const {
  const auto location = locate(patch, uv, hint);
  if (!location) return std::nullopt;
  return surface_point(*location);
}

std::vector<double> SeamlessParametrization::reoptimize(std::vector<PlaneMetric> plane_metric,
                                                        const DistortionSettings& settings) {
  problem_.plane_metric = std::move(plane_metric);
  if (!solver_) solver_ = std::make_unique<DistortionSolver>(problem_);
  DistortionResult solved = solver_->minimize(problem_, x_, settings);
  x_ = std::move(solved.x);
  return solved.energy;
}

void SeamlessParametrization::set_variables(std::vector<Eigen::Vector2d> x) {
  if (x.size() != x_.size() || count_inverted(problem_, x) > 0)
    throw std::invalid_argument("seamless parametrization: variables that do not fit or invert a triangle");
  x_ = std::move(x);
}

std::optional<SeamlessParametrization::Location> SeamlessParametrization::walk(const Location& from,
                                                                               const Eigen::Vector2d& uv) const {
  // Visibility walk across the charts: on crossing into another patch the
  // query point is carried along by the transition.
  const int num_triangles = static_cast<int>(problem_.rest.size());
  int t = from.triangle;
  Motion into_current = from.into_triangle_chart;
  for (int step = 0; step < 4 * num_triangles + 16; ++step) {
    const Eigen::Vector3d bary = barycentric(t, into_current.apply(uv));
    int k;
    if (bary.minCoeff(&k) >= -kInsideTolerance) return Location{t, into_current, bary};
    const int next = neighbours_[t][k];
    if (next < 0) break;
    into_current = crossing_[t][k].after(into_current);
    t = next;
  }
  return std::nullopt;
}

std::optional<SeamlessParametrization::Location> SeamlessParametrization::locate(int patch, const Eigen::Vector2d& uv,
                                                                                 int* hint) const {
  const int num_triangles = static_cast<int>(problem_.rest.size());
  const int t = hint && *hint >= 0 && *hint < num_triangles && triangle_patch_[*hint] == patch ? *hint
                                                                                              : first_triangle_[patch];
  if (const auto found = walk({t, Motion{}, {}}, uv)) {
    if (hint && triangle_patch_[found->triangle] == patch) *hint = found->triangle;
    return found;
  }
  // The walk cycled on round-off or left the layout: scan this chart and
  // those up to two patches away, each seen through the first chain of
  // transitions that reaches it.
  std::unordered_map<int, Motion> motion_into_patch{{patch, Motion{}}};
  std::vector<int> frontier{patch};
  for (int hop = 0; hop < 2; ++hop) {
    std::vector<int> reached;
    for (int s = 0; s < num_triangles; ++s) {
      const auto from = std::find(frontier.begin(), frontier.end(), triangle_patch_[s]);
      if (from == frontier.end()) continue;
      for (int k = 0; k < 3; ++k) {
        const int n = neighbours_[s][k];
        if (n < 0 || motion_into_patch.count(triangle_patch_[n])) continue;
        motion_into_patch[triangle_patch_[n]] = crossing_[s][k].after(motion_into_patch.at(triangle_patch_[s]));
        reached.push_back(triangle_patch_[n]);
      }
    }
    frontier = std::move(reached);
  }
  Location best;
  double best_min = -std::numeric_limits<double>::infinity();
  for (int s = 0; s < num_triangles; ++s) {
    const auto it = motion_into_patch.find(triangle_patch_[s]);
    if (it == motion_into_patch.end()) continue;
    const Eigen::Vector3d bary = barycentric(s, it->second.apply(uv));
    if (bary.minCoeff() > best_min) {
      best_min = bary.minCoeff();
      best = {s, it->second, bary};
    }
  }
  if (best.triangle < 0 || best_min < -kInsideTolerance) return std::nullopt;
  return best;
}

}  // namespace quad
