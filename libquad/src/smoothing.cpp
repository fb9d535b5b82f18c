#include "quad/smoothing.hpp"

#include "quad/tutte_map.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

namespace quad {

using embed::LayoutMesh;
using embed::PathNetwork;
using embed::RefinableMesh;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

bool is_ccw(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return CGAL::orientation(Kernel::Point_2(a.x(), a.y()), Kernel::Point_2(b.x(), b.y()),
                           Kernel::Point_2(c.x(), c.y())) == CGAL::LEFT_TURN;
}

/// Boundary of the patch left of `skip` from the end of halfedge `skip`'s path
/// around to (not including) its start.
std::vector<int> boundary_without(const PathNetwork& net, OpenMesh::HalfedgeHandle skip) {
  const LayoutMesh& layout = net.layout_mesh();
  std::vector<int> loop;
  for (auto l_h = layout.next_halfedge_handle(skip); l_h != skip; l_h = layout.next_halfedge_handle(l_h)) {
    const auto path = net.oriented_path(l_h);
    loop.insert(loop.end(), path.begin(), path.end() - 1);
  }
  return loop;
}

/// Positions along one half of the unit circle, by arc length: vertices
/// `chain` followed by `end`, from angle `from` to `from + pi` (exclusive).
void place_on_half_circle(const RefinableMesh& mesh, const std::vector<int>& chain, int end, double from,
                          std::vector<Eigen::Vector2d>& uv) {
  std::vector<double> arc{0};
  for (size_t i = 0; i < chain.size(); ++i) {
    const int next = i + 1 < chain.size() ? chain[i + 1] : end;
    arc.push_back(arc.back() + (mesh.position(next) - mesh.position(chain[i])).norm());
  }
  for (size_t i = 0; i < chain.size(); ++i) {
    const double angle = from + M_PI * arc[i] / arc.back();
    uv.emplace_back(std::cos(angle), std::sin(angle));
  }
}

/// Re-traces layout edge l_e; false (and nothing changed) if it cannot be.
bool retrace(PathNetwork& net, std::vector<std::vector<int>>& patch_faces, OpenMesh::EdgeHandle l_e) {
  const LayoutMesh& layout = net.layout_mesh();
  const auto h0 = layout.halfedge_handle(l_e, 0), h1 = layout.halfedge_handle(l_e, 1);
  if (layout.is_boundary(h0) || layout.is_boundary(h1)) return false;
  const auto l_f1 = layout.face_handle(h0), l_f2 = layout.face_handle(h1);
  if (l_f1 == l_f2) return false;
  const int f1 = l_f1.idx(), f2 = l_f2.idx();
  RefinableMesh& mesh = net.mesh;
  const int a = net.landmarks[layout.from_vertex_handle(h0).idx()];
  const int b = net.landmarks[layout.to_vertex_handle(h0).idx()];

  // The region: both patches, a disk when its boundary loop is simple. b
  // sits at (1, 0), a at (-1, 0); f1 (left of a -> b) above, f2 below.
  const std::vector<int> upper = boundary_without(net, h0);  // b ... (then a)
  const std::vector<int> lower = boundary_without(net, h1);  // a ... (then b)
  std::vector<int> loop = upper;
  loop.insert(loop.end(), lower.begin(), lower.end());
  std::unordered_map<int, int> local;
  for (size_t i = 0; i < loop.size(); ++i)
    if (!local.emplace(loop[i], static_cast<int>(i)).second) return false;  // pinched: not a disk
  std::vector<Eigen::Vector2d> loop_uv;
  place_on_half_circle(mesh, upper, a, 0.0, loop_uv);
  place_on_half_circle(mesh, lower, b, M_PI, loop_uv);
  loop_uv[0] = {1, 0};
  loop_uv[upper.size()] = {-1, 0};
  std::vector<int> faces = patch_faces[f1];
  faces.insert(faces.end(), patch_faces[f2].begin(), patch_faces[f2].end());
  DiskMap map = map_disk(mesh, faces, loop, loop_uv);
  if (map.folded > 0) return false;
  for (size_t i = 0; i < map.vertices.size(); ++i) local[map.vertices[i]] = static_cast<int>(i);
  auto uv_of = [&](int v) -> Eigen::Vector2d& { return map.uv[local.at(v)]; };

  std::vector<int> edges;
  for (int f : faces) {
    int h = mesh.face_halfedge(f);
    for (int k = 0; k < 3; ++k, h = mesh.next(h)) edges.push_back(RefinableMesh::edge_of(h));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  // Interior vertices very close to the line are moved onto it (in the map
  // only) when that folds nothing: the path then runs through them instead
  // of cutting slivers off their edges.
  constexpr double kSnap = 0.1;
  std::vector<std::vector<int>> triangles_at(map.vertices.size());
  for (size_t t = 0; t < map.triangles.size(); ++t)
    for (int i : map.triangles[t]) triangles_at[i].push_back(static_cast<int>(t));
  auto try_snap = [&](int i) {
    if (i < map.num_boundary || map.uv[i].y() == 0) return;
    const Eigen::Vector2d old = map.uv[i];
    map.uv[i].y() = 0;
    for (int t : triangles_at[i]) {
      const auto& tri = map.triangles[t];
      if (!is_ccw(map.uv[tri[0]], map.uv[tri[1]], map.uv[tri[2]])) {
        map.uv[i] = old;
        return;
      }
    }
  };
  for (int e : edges) {
    const int u = local.at(mesh.from_vertex(2 * e)), v = local.at(mesh.to_vertex(2 * e));
    const double yu = map.uv[u].y(), yv = map.uv[v].y();
    if (!(yu * yv < 0)) continue;
    const double t = yu / (yu - yv);
    if (t < kSnap) try_snap(u);
    else if (t > 1 - kSnap) try_snap(v);
  }

  // The new path: vertices on the line and crossings of edges, ordered along it.
  struct Point {
    double x;
    int vertex;  // or -1 for a crossing
    int edge;
    double t;
  };
  std::vector<Point> points;
  for (size_t i = 0; i < map.vertices.size(); ++i)
    if (map.uv[i].y() == 0) points.push_back({map.uv[i].x(), map.vertices[i], -1, 0});
  for (int e : edges) {
    const Eigen::Vector2d &pu = uv_of(mesh.from_vertex(2 * e)), &pv = uv_of(mesh.to_vertex(2 * e));
    if (!(pu.y() * pv.y() < 0)) continue;
    const double t = pu.y() / (pu.y() - pv.y());
    points.push_back({(1 - t) * pu.x() + t * pv.x(), -1, e, t});
  }
  std::sort(points.begin(), points.end(), [](const Point& p, const Point& q) { return p.x < q.x; });
  if (points.front().vertex != a || points.back().vertex != b) return false;
  for (size_t i = 0; i + 1 < points.size(); ++i)
    if (!(points[i].x < points[i + 1].x)) return false;

  const int splits_before = mesh.num_splits();
  const int faces_before = mesh.num_faces();
  std::vector<int> path;
  for (auto& p : points) {
    if (p.vertex == -1) {
      p.vertex = mesh.split_edge(p.edge, p.t);
      map.uv.emplace_back(p.x, 0.0);
      local[p.vertex] = static_cast<int>(map.uv.size()) - 1;
    }
    path.push_back(p.vertex);
  }
  auto undo = [&] {
    while (mesh.num_splits() > splits_before) mesh.undo_split();
  };
  for (size_t i = 0; i + 1 < path.size(); ++i)
    if (mesh.find_halfedge(path[i], path[i + 1]) == RefinableMesh::kInvalid) {
      undo();
      return false;
    }

  // Faces above the line are f1's, below f2's.
  for (int f = faces_before; f < mesh.num_faces(); ++f) faces.push_back(f);
  std::vector<int> side(faces.size());
  for (size_t k = 0; k < faces.size(); ++k) {
    double y = 0;
    for (int v : mesh.face_vertices(faces[k])) y += uv_of(v).y();
    if (y == 0) {
      undo();
      return false;
    }
    side[k] = y > 0 ? f1 : f2;
  }
  net.face_patch.resize(mesh.num_faces(), -1);
  patch_faces[f1].clear();
  patch_faces[f2].clear();
  for (size_t k = 0; k < faces.size(); ++k) {
    net.face_patch[faces[k]] = side[k];
    patch_faces[side[k]].push_back(faces[k]);
  }
  net.paths[l_e.idx()] = std::move(path);
  return true;
}

}  // namespace

SmoothingResult smooth_paths(PathNetwork& network, const SmoothingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SmoothingResult result;
  result.length_before = network.total_length();
  const LayoutMesh& layout = network.layout_mesh();
  std::vector<std::vector<int>> patch_faces(layout.n_faces());
  for (int f = 0; f < network.mesh.num_faces(); ++f)
    if (network.face_patch[f] >= 0) patch_faces[network.face_patch[f]].push_back(f);
  for (int round = 0; round < options.rounds; ++round) {
    for (auto l_e : layout.edges()) {
      if (retrace(network, patch_faces, l_e)) ++result.retraced;
      else ++result.kept;
    }
    result.length_after_round.push_back(network.total_length());
  }
  result.length_after = network.total_length();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace quad
