#include "embed/conflicts.hpp"
#include "embed/layout.hpp"
#include "embed/shapes.hpp"
#include "invariants.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <set>

using namespace embed;
using namespace embed::testing;

namespace {


bool has_conflict(const ConflictSet& c, int a, int b, ConflictKind kind) {
  return std::any_of(c.conflicts.begin(), c.conflicts.end(), [&](const Conflict& x) {
    return x.kind == kind && std::min(a, b) == x.l_edge_a && std::max(a, b) == x.l_edge_b;
  });
}

/// Interior nodes of a candidate, plus the midpoint of every edge it walks along.
std::set<int> occupied(const Embedding& e, const VirtualPath& p) {
  std::set<int> out(p.nodes.begin() + 1, p.nodes.end() - 1);
  for (size_t i = 0; i + 1 < p.nodes.size(); ++i)
    if (VirtualNode::is_vertex(p.nodes[i]) && VirtualNode::is_vertex(p.nodes[i + 1]))
      out.insert(VirtualNode::of_edge(RefinableMesh::edge_of(
          e.mesh().find_halfedge(VirtualNode::index(p.nodes[i]), VirtualNode::index(p.nodes[i + 1])))));
  return out;
}

/// 2D segment intersection in the plane of a triangle (proper crossings only).
bool segments_cross(Eigen::Vector3d a, Eigen::Vector3d b, Eigen::Vector3d c, Eigen::Vector3d d,
                    const Eigen::Vector3d& n) {
  auto orient = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
    return n.dot((q - p).cross(r - p));
  };
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  const double eps = 1e-12;
  return ((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) &&
         ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps));
}

/// Independent intersection test of two candidates: shared occupied node, or
/// two of their segments crossing inside a common face (brute force).
bool candidates_intersect(const Embedding& e, const VirtualPath& p, const VirtualPath& q) {
  const auto op = occupied(e, p), oq = occupied(e, q);
  for (int x : op)
    if (oq.count(x)) return true;
  for (size_t i = 0; i + 1 < p.nodes.size(); ++i)
    for (size_t j = 0; j + 1 < q.nodes.size(); ++j) {
      const Eigen::Vector3d a = e.node_position(p.nodes[i]), b = e.node_position(p.nodes[i + 1]);
      const Eigen::Vector3d c = e.node_position(q.nodes[j]), d = e.node_position(q.nodes[j + 1]);
      if ((a - c).norm() > 0.5 || (a - d).norm() > 0.5) continue;  // far apart on a unit sphere
      // Coplanar test only makes sense for segments inside one face.
      const Eigen::Vector3d n = (b - a).cross(d - c);
      if (n.norm() < 1e-14) continue;
      const double offplane = std::abs(n.normalized().dot(c - a));
      if (offplane > 1e-9) continue;
      if (segments_cross(a, b, c, d, n.normalized())) return true;
    }
  return false;
}

}  // namespace

TEST_CASE("find_conflicts: intersections agree with a brute-force check", "[conflicts]") {
  const PolygonSoup sphere = shapes::icosphere(6);
  for (std::uint64_t seed : {11u, 12u, 13u, 14u}) {
    const LayoutMesh layout = make_layout_mesh(shapes::cube_layout());
    Embedding embedding(layout, RefinableMesh(sphere),
                        shapes::random_vertices(8, static_cast<int>(sphere.points.size()), seed));
    PathSearch search;
    // Check at the root and after each of a few insertions.
    for (int step = 0; step < 4; ++step) {
      const CandidatePaths candidates = compute_candidates(embedding, search);
      const ConflictSet conflicts = find_conflicts(embedding, candidates);
      for (int a = 0; a < 12; ++a)
        for (int b = a + 1; b < 12; ++b) {
          if (!candidates.paths[a] || !candidates.paths[b]) continue;
          INFO("seed " << seed << " step " << step << " edges " << a << " " << b);
          REQUIRE(has_conflict(conflicts, a, b, ConflictKind::Intersection) ==
                  candidates_intersect(embedding, *candidates.paths[a], *candidates.paths[b]));
        }
      int next = -1;
      for (int l_e = 0; l_e < 12 && next < 0; ++l_e)
        if (candidates.paths[l_e]) next = l_e;
      if (next < 0) break;
      embedding.insert_path(next, *candidates.paths[next]);
    }
  }
}

TEST_CASE("find_conflicts: a mirrored rotation conflicts at every vertex", "[conflicts]") {
  // Cube at its own positions, but with reversed faces: the layout's cyclic
  // order at every vertex is the opposite of what the shortest paths give.
  const PolygonSoup sphere = shapes::icosphere(8);
  const PolygonSoup cube = shapes::cube_layout();
  const LayoutMesh mirrored = make_layout_mesh(reversed(cube));
  Embedding embedding(mirrored, RefinableMesh(sphere), nearest_vertices(sphere, cube));
  PathSearch search;
  CandidatePaths candidates = compute_candidates(embedding, search);
  ConflictSet conflicts = find_conflicts(embedding, candidates);
  REQUIRE(conflicts.num_conflicting() == 12);
  for (auto l_v : mirrored.vertices()) {
    std::vector<int> edges;
    for (auto l_h : mirrored.voh_range(l_v)) edges.push_back(mirrored.edge_handle(l_h).idx());
    REQUIRE(has_conflict(conflicts, edges[0], edges[1], ConflictKind::CyclicOrder));
    REQUIRE(has_conflict(conflicts, edges[1], edges[2], ConflictKind::CyclicOrder));
  }
  // With one edge embedded at a vertex, its other two edges share a sector
  // and are still in the wrong order there.
  embedding.insert_path(0, *candidates.paths[0]);
  candidates = compute_candidates(embedding, search);
  conflicts = find_conflicts(embedding, candidates);
  const auto l_v = mirrored.from_vertex_handle(mirrored.halfedge_handle(mirrored.edge_handle(0), 0));
  std::vector<int> others;
  for (auto l_h : mirrored.voh_range(l_v))
    if (mirrored.edge_handle(l_h).idx() != 0) others.push_back(mirrored.edge_handle(l_h).idx());
  REQUIRE(candidates.paths[others[0]]);
  REQUIRE(candidates.paths[others[1]]);
  REQUIRE(has_conflict(conflicts, others[0], others[1], ConflictKind::SectorOrder));
}

TEST_CASE("find_conflicts: a conflict-free root gives one embedding for every order", "[conflicts]") {
  // The cube at its own positions: candidates are the 12 arcs and do not
  // conflict, so any insertion order must yield identical paths (Sec. 4.4.2).
  const PolygonSoup sphere = shapes::icosphere(8);
  const PolygonSoup cube = shapes::cube_layout();
  const LayoutMesh layout = make_layout_mesh(cube);
  const auto landmarks = nearest_vertices(sphere, cube);
  Embedding reference(layout, RefinableMesh(sphere), landmarks);
  PathSearch search;
  const CandidatePaths root = compute_candidates(reference, search);
  REQUIRE(find_conflicts(reference, root).num_conflicting() == 0);

  auto embed_in_order = [&](std::vector<int> order) {
    Embedding e(layout, RefinableMesh(sphere), landmarks);
    for (int l_e : order) {
      const auto p = search.shortest_path(e, l_e);
      REQUIRE(p);
      e.insert_path(l_e, *p);
    }
    // Compare paths by vertex positions (indices of split vertices depend on order).
    std::vector<std::vector<std::array<double, 3>>> geometry;
    for (int l_e = 0; l_e < 12; ++l_e) {
      geometry.emplace_back();
      for (int v : e.path(l_e)) {
        const auto& p = e.mesh().position(v);
        geometry.back().push_back({p.x(), p.y(), p.z()});
      }
    }
    return geometry;
  };
  std::vector<int> forward(12), backward(12);
  std::iota(forward.begin(), forward.end(), 0);
  std::reverse_copy(forward.begin(), forward.end(), backward.begin());
  std::vector<int> shuffled = {5, 0, 11, 3, 8, 1, 9, 2, 7, 10, 4, 6};
  const auto a = embed_in_order(forward);
  REQUIRE(a == embed_in_order(backward));
  REQUIRE(a == embed_in_order(shuffled));
}

TEST_CASE("update_candidates: kept candidates stay exact and near-shortest", "[conflicts]") {
  // A candidate kept after an insertion must still describe the path its
  // nodes trace (midpoint nodes of split edges would name other points), and
  // be a shortest path up to the refinement's new midpoints (Sec. 4.6).
  const PolygonSoup sphere = shapes::icosphere(8);
  int kept = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const LayoutMesh layout = make_layout_mesh(shapes::cube_layout());
    Embedding e(layout, RefinableMesh(sphere), shapes::random_vertices(8, static_cast<int>(sphere.points.size()), seed));
    PathSearch search;
    CandidatePaths c = compute_candidates(e, search);
    for (int step = 0; step < 8; ++step) {
      int next = -1;
      for (int l = 0; l < 12 && next < 0; ++l)
        if (c.paths[l]) next = l;
      if (next < 0) break;
      e.insert_path(next, *c.paths[next]);
      update_candidates(e, search, c, next);
      for (int l = 0; l < 12; ++l) {
        if (!c.paths[l]) continue;
        ++kept;
        const auto& nodes = c.paths[l]->nodes;
        double length = 0;
        for (size_t i = 0; i + 1 < nodes.size(); ++i)
          length += (e.node_position(nodes[i + 1]) - e.node_position(nodes[i])).norm();
        REQUIRE(c.paths[l]->length == Approx(length).epsilon(1e-12));
        REQUIRE(e.is_valid_path(l, *c.paths[l]));
        const auto fresh = search.shortest_path(e, l);
        REQUIRE(fresh);
        REQUIRE(c.paths[l]->length <= fresh->length * 1.01);
      }
    }
  }
  REQUIRE(kept > 100);
}

TEST_CASE("stale_candidates: the local filter misses no invalidated candidate", "[conflicts]") {
  // Brute force: every candidate that uses a midpoint the insertion split,
  // or is no longer a valid path, must be reported.
  const PolygonSoup sphere = shapes::icosphere(8);
  const PolygonSoup icosahedron = [] {
    PolygonSoup s = shapes::icosphere(1);
    s.source = "icosahedron";
    return s;
  }();
  int checked = 0, stale_total = 0;
  for (const PolygonSoup* layout_soup : {&icosahedron}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const LayoutMesh layout = make_layout_mesh(*layout_soup);
      const int n = static_cast<int>(layout.n_edges());
      Embedding e(layout, RefinableMesh(sphere),
                  shapes::random_vertices(static_cast<int>(layout_soup->points.size()),
                                          static_cast<int>(sphere.points.size()), seed));
      PathSearch search;
      CandidatePaths c = compute_candidates(e, search);
      for (int step = 0; step < n; ++step) {
        int next = -1;
        for (int l = 0; l < n && next < 0; ++l)
          if (c.paths[l]) next = (l * 7 + step) % n;  // vary the order a little
        if (next < 0 || !c.paths[next]) {
          for (int l = 0; l < n; ++l)
            if (c.paths[l]) next = l;
        }
        if (next < 0 || !c.paths[next]) break;
        e.insert_path(next, *c.paths[next]);
        std::vector<int> split;
        for (int node : e.last_insertion().path.nodes)
          if (!VirtualNode::is_vertex(node)) split.push_back(node);
        std::vector<int> expected;
        for (int l = 0; l < n; ++l) {
          if (l == next || !c.paths[l]) continue;
          const auto& nodes = c.paths[l]->nodes;
          const bool uses_split = std::any_of(nodes.begin(), nodes.end(), [&](int x) {
            return std::find(split.begin(), split.end(), x) != split.end();
          });
          if (uses_split || !e.is_valid_path(l, *c.paths[l])) expected.push_back(l);
        }
        REQUIRE(stale_candidates(e, c, next) == expected);
        ++checked;
        stale_total += static_cast<int>(expected.size());
        update_candidates(e, search, c, next);
      }
    }
  }
  REQUIRE(checked > 50);
  REQUIRE(stale_total > 10);
}
