#include "embed/conflicts.hpp"
#include "embed/embedding.hpp"
#include "embed/greedy.hpp"
#include "embed/layout.hpp"
#include "embed/mesh_validation.hpp"
#include "embed/patches.hpp"
#include "embed/path_search.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"
#include "invariants.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

using namespace embed;
using namespace embed::testing;

namespace {

const GreedyAlgorithm kAllGreedy[] = {GreedyAlgorithm::ShortestFirst, GreedyAlgorithm::Praun,
                                      GreedyAlgorithm::Kraevoy, GreedyAlgorithm::Schreiner};


void require_valid_complete(const Embedding& embedding, bool layout_is_disk = false) {
  REQUIRE(embedding.is_complete());
  const auto problems = check_paths(embedding);
  for (const auto& p : problems) INFO(p);
  REQUIRE(problems.empty());
  REQUIRE(embedding.cost() == Approx(recomputed_cost(embedding)).epsilon(1e-12));
  const Regions regions = face_regions(embedding);
  const int faces = static_cast<int>(embedding.layout().n_faces());
  REQUIRE(regions.count == faces + (layout_is_disk ? 1 : 0));
  int disks = 0;
  for (int e : regions.euler) disks += e == 1;
  REQUIRE(disks == faces);
  const Patches patches = compute_patches(embedding);
  const auto patch_problems = check_patches(embedding, patches);
  for (const auto& p : patch_problems) INFO(p);
  REQUIRE(patch_problems.empty());
}

}  // namespace

TEST_CASE("embed_greedy: cube layout on a sphere with random landmarks", "[embed]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const LayoutMesh layout = make_layout_mesh(shapes::cube_layout());
  const RefinableMesh target(sphere);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    // Random landmarks scramble the cube: the layout's orientation must be
    // chosen to fit, exactly as load_problem does.
    const auto landmarks = shapes::random_vertices(8, target.num_vertices(), seed);
    const bool flip = opposed_area_fraction(layout, target, landmarks) >= 0.8;
    const LayoutMesh oriented = flip ? make_layout_mesh(reversed(shapes::cube_layout())) : layout;
    for (auto algo : kAllGreedy) {
      INFO("seed " << seed << " algorithm " << to_string(algo));
      Embedding embedding(oriented, target, landmarks);
      const GreedyResult r = embed_greedy(embedding, {algo});
      REQUIRE(r.cost == embedding.cost());
      REQUIRE(r.sequence.size() + r.missing_edges.size() == 12);
      // Kraevoy never inserts an edge that blocks another while it has a choice.
      if (algo == GreedyAlgorithm::Kraevoy) REQUIRE(r.complete);
      if (r.complete) {
        require_valid_complete(embedding);
      } else {
        const auto problems = check_paths(embedding);
        REQUIRE(problems.empty());
      }
    }
  }
}

TEST_CASE("embed_greedy: shortest-first blocks an edge where Kraevoy does not", "[embed]") {
  // Seeded random cube landmarks on which inserting the shortest candidate
  // first closes off the only sector some later edge may use.
  const RefinableMesh target(shapes::icosphere(8));
  const auto landmarks = shapes::random_vertices(8, target.num_vertices(), 3);
  const LayoutMesh layout = make_layout_mesh(shapes::cube_layout());
  REQUIRE(opposed_area_fraction(layout, target, landmarks) < 0.8);
  Embedding naive(layout, target, landmarks);
  const GreedyResult blocked = embed_greedy(naive, {GreedyAlgorithm::ShortestFirst});
  REQUIRE_FALSE(blocked.complete);
  REQUIRE_FALSE(blocked.missing_edges.empty());
  PathSearch search;
  for (int l_e : blocked.missing_edges) {
    REQUIRE_FALSE(search.shortest_path(naive, l_e));
    // Independent of the search: the sectors at both ends open into different regions.
    REQUIRE_FALSE(sectors_share_region(naive, l_e));
  }
  REQUIRE(check_paths(naive).empty());
  Embedding careful(layout, target, landmarks);
  REQUIRE(embed_greedy(careful, {GreedyAlgorithm::Kraevoy}).complete);
  require_valid_complete(careful);
}

TEST_CASE("embed_greedy: tetrahedron on a sphere at the layout's own positions", "[embed]") {
  const PolygonSoup sphere = shapes::icosphere(6);
  const PolygonSoup tet = shapes::tetrahedron_layout();
  const LayoutMesh layout = make_layout_mesh(tet);
  const auto landmarks = nearest_vertices(sphere, tet);
  for (auto algo : kAllGreedy) {
    INFO(to_string(algo));
    Embedding embedding(layout, RefinableMesh(sphere), landmarks);
    const GreedyResult r = embed_greedy(embedding, {algo});
    require_valid_complete(embedding);
    // Six great-circle arcs between tetrahedron corners: acos(-1/3) each.
    // Paths on the mesh are no shorter than the arcs' chords and should be
    // close to the arcs themselves.
    const double arc = std::acos(-1.0 / 3.0);
    REQUIRE(r.cost > 6 * 2 * std::sin(arc / 2));
    REQUIRE(r.cost < 6 * arc * 1.08);
  }
}

TEST_CASE("embed_greedy: disk layout on a disk mesh", "[embed]") {
  // 2x2 quads over a 12x12 grid, landmarks on the grid lines.
  const PolygonSoup layout_soup = grid_disk_layout();
  const PolygonSoup grid = shapes::grid_disk(12, 12);
  REQUIRE(validate_layout(layout_soup).euler_characteristic() == validate_target(grid).euler_characteristic());
  const LayoutMesh layout = make_layout_mesh(layout_soup);
  for (auto algo : kAllGreedy) {
    INFO(to_string(algo));
    Embedding embedding(layout, RefinableMesh(grid), nearest_vertices(grid, layout_soup));
    const GreedyResult r = embed_greedy(embedding, {algo});
    require_valid_complete(embedding, true);
    // Every layout edge is a straight run of 4 grid edges.
    REQUIRE(r.cost == Approx(12 * 4.0));
  }
}

TEST_CASE("Embedding: a path squeezes between two paths inside one triangle strip", "[embed]") {
  // Layout: quad P Q R S split by the diagonal P-R. P, Q lie on grid row 2,
  // S, R on row 3, so once the quad's sides are embedded the diagonal can
  // only run through edge midpoints of the one-cell strip between the rows.
  const PolygonSoup grid = shapes::grid_disk(6, 5);
  PolygonSoup layout_soup;
  layout_soup.points = {{1, 2, 0}, {5, 2, 0}, {5, 3, 0}, {1, 3, 0}};  // P Q R S
  layout_soup.faces = {{0, 1, 2}, {0, 2, 3}};
  const LayoutMesh layout = make_layout_mesh(layout_soup);
  Embedding embedding(layout, RefinableMesh(grid), nearest_vertices(grid, layout_soup));
  PathSearch search;
  auto edge_between = [&](int a, int b) {
    for (auto e : layout.edges()) {
      const auto h = layout.halfedge_handle(e, 0);
      const int x = layout.from_vertex_handle(h).idx(), y = layout.to_vertex_handle(h).idx();
      if ((x == a && y == b) || (x == b && y == a)) return e.idx();
    }
    return -1;
  };
  for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {2, 3}, {3, 0}}) {
    const auto p = search.shortest_path(embedding, edge_between(a, b));
    REQUIRE(p);
    embedding.insert_path(edge_between(a, b), *p);
  }
  REQUIRE(embedding.path(edge_between(0, 1)).size() == 5);  // straight along row 2
  const int diagonal = edge_between(0, 2);
  const auto p = search.shortest_path(embedding, diagonal);
  REQUIRE(p);
  for (size_t i = 1; i + 1 < p->nodes.size(); ++i) REQUIRE_FALSE(VirtualNode::is_vertex(p->nodes[i]));
  const int vertices_before = embedding.mesh().num_vertices();
  embedding.insert_path(diagonal, *p);
  REQUIRE(embedding.mesh().num_vertices() == vertices_before + static_cast<int>(p->nodes.size()) - 2);
  require_valid_complete(embedding, true);
  // The diagonal stays inside the strip: all its vertices have 2 <= y <= 3.
  for (int v : embedding.path(diagonal)) {
    REQUIRE(embedding.mesh().position(v).y() >= 2.0);
    REQUIRE(embedding.mesh().position(v).y() <= 3.0);
  }
}

namespace {
/// Everything insert_path changes: the refined mesh's connectivity and
/// positions, and which path owns each vertex and edge.
struct EmbeddingSnapshot {
  std::vector<int> to, next, face, out, face_halfedge, vertex_path, edge_path;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::vector<int>> paths;
  double cost = 0;
  bool operator==(const EmbeddingSnapshot& o) const {
    return to == o.to && next == o.next && face == o.face && out == o.out && face_halfedge == o.face_halfedge &&
           vertex_path == o.vertex_path && edge_path == o.edge_path && positions == o.positions &&
           paths == o.paths && cost == o.cost;
  }
};
EmbeddingSnapshot snapshot(const Embedding& e) {
  EmbeddingSnapshot s;
  const RefinableMesh& m = e.mesh();
  for (int h = 0; h < m.num_halfedges(); ++h) {
    s.to.push_back(m.to_vertex(h));
    s.next.push_back(m.next(h));
    s.face.push_back(m.face(h));
  }
  for (int v = 0; v < m.num_vertices(); ++v) {
    s.out.push_back(m.out_halfedge(v));
    s.positions.push_back(m.position(v));
    s.vertex_path.push_back(e.path_through_vertex(v));
  }
  for (int f = 0; f < m.num_faces(); ++f) s.face_halfedge.push_back(m.face_halfedge(f));
  for (int t_e = 0; t_e < m.num_edges(); ++t_e) s.edge_path.push_back(e.path_on_edge(t_e));
  for (int l_e = 0; l_e < e.num_layout_edges(); ++l_e) s.paths.push_back(e.path(l_e));
  s.cost = e.cost();
  return s;
}
}  // namespace

TEST_CASE("Embedding: insert then undo restores the state", "[embed]") {
  const PolygonSoup sphere = shapes::icosphere(5);
  const LayoutMesh layout = make_layout_mesh(shapes::cube_layout());
  Embedding embedding(layout, RefinableMesh(sphere), nearest_vertices(sphere, shapes::cube_layout()));
  PathSearch search;
  const auto first = search.shortest_path(embedding, 0);
  REQUIRE(first);
  embedding.insert_path(0, *first);
  // A snapshot after each insertion; undoing must give each back exactly.
  std::vector<EmbeddingSnapshot> history{snapshot(embedding)};
  const int splits_after_first = embedding.mesh().num_splits();
  for (int l_e : {3, 5, 7}) {
    const auto p = search.shortest_path(embedding, l_e);
    REQUIRE(p);
    embedding.insert_path(l_e, *p);
    REQUIRE_FALSE(snapshot(embedding) == history.back());  // the comparison sees insertions
    history.push_back(snapshot(embedding));
  }
  REQUIRE(embedding.mesh().num_splits() > splits_after_first);  // so undo has splits to take back
  for (int k = 3; k >= 1; --k) {
    embedding.undo_last();
    REQUIRE(snapshot(embedding) == history[k - 1]);
  }
  REQUIRE(embedding.num_embedded() == 1);
  // The same query gives the same path again.
  const auto again = search.shortest_path(embedding, 3);
  REQUIRE(again);
}

TEST_CASE("PathSearch: A* finds the same length as a plain Dijkstra", "[embed]") {
  // Independent reference: Dijkstra without heuristic over the same virtual
  // graph on an empty embedding (only landmarks blocked).
  const PolygonSoup sphere = shapes::icosphere(6);
  const LayoutMesh layout = make_layout_mesh(shapes::cube_layout());
  const auto landmarks = shapes::random_vertices(8, static_cast<int>(sphere.points.size()), 7);
  Embedding embedding(layout, RefinableMesh(sphere), landmarks);
  const RefinableMesh& mesh = embedding.mesh();
  PathSearch search;
  for (int l_e = 0; l_e < 12; ++l_e) {
    const auto h = layout.halfedge_handle(layout.edge_handle(l_e), 0);
    const int s = VirtualNode::of_vertex(landmarks[layout.from_vertex_handle(h).idx()]);
    const int t = VirtualNode::of_vertex(landmarks[layout.to_vertex_handle(h).idx()]);
    std::vector<double> dist(2 * std::max(mesh.num_vertices(), mesh.num_edges()) + 2, 1e300);
    std::set<std::pair<double, int>> queue = {{0.0, s}};
    dist[s] = 0;
    auto neighbours = [&](int u) {
      std::vector<int> out;
      for (int f = 0; f < mesh.num_faces(); ++f) {
        std::vector<int> nodes;
        int hh = mesh.face_halfedge(f);
        for (int k = 0; k < 3; ++k, hh = mesh.next(hh)) {
          nodes.push_back(VirtualNode::of_vertex(mesh.from_vertex(hh)));
          nodes.push_back(VirtualNode::of_edge(RefinableMesh::edge_of(hh)));
        }
        const auto it = std::find(nodes.begin(), nodes.end(), u);
        if (it == nodes.end()) continue;
        const int pos = static_cast<int>(it - nodes.begin());
        // Steps cross the face (positions 2..4 away on its boundary loop):
        // never along half an edge.
        for (int q = 0; q < 6; ++q) {
          const int d = (q - pos + 6) % 6;
          if (d >= 2 && d <= 4) out.push_back(nodes[q]);
        }
      }
      return out;
    };
    while (!queue.empty()) {
      auto [d, u] = *queue.begin();
      queue.erase(queue.begin());
      if (u == t) break;
      if (u != s && VirtualNode::is_vertex(u) && embedding.layout_vertex_at(VirtualNode::index(u)) >= 0) continue;
      for (int w : neighbours(u)) {
        const double nd = d + (embedding.node_position(w) - embedding.node_position(u)).norm();
        if (nd < dist[w]) {
          queue.erase({dist[w], w});
          dist[w] = nd;
          queue.insert({nd, w});
        }
      }
    }
    const auto p = search.shortest_path(embedding, l_e);
    REQUIRE(p);
    REQUIRE(p->length == Approx(dist[t]).epsilon(1e-12));
  }
}
