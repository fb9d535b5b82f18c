#include "embed/embedding_file.hpp"
#include "embed/errors.hpp"
#include "embed/greedy.hpp"
#include "embed/layout.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <fstream>
#include <set>
#include <sstream>

using namespace embed;
using namespace embed::testing;
using Catch::Matchers::Contains;

TEST_CASE("embedding file: save, load, same embedding", "[io]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const PolygonSoup cube = shapes::cube_layout();
  const LayoutMesh layout = make_layout_mesh(cube);
  const RefinableMesh target(sphere);
  const auto landmarks = shapes::random_vertices(8, target.num_vertices(), 5);
  Embedding original(layout, target, landmarks);
  embed_greedy(original, {GreedyAlgorithm::Kraevoy});
  REQUIRE(original.mesh().num_splits() > 0);

  TempDir dir;
  const std::string path = dir.file("e.embedding");
  write_embedding(path, original);
  const Embedding loaded = read_embedding(path, layout, target);
  REQUIRE(loaded.mesh().num_vertices() == original.mesh().num_vertices());
  REQUIRE(loaded.mesh().num_faces() == original.mesh().num_faces());
  REQUIRE(loaded.insertion_sequence() == original.insertion_sequence());
  REQUIRE(loaded.cost() == original.cost());
  for (int l_e = 0; l_e < original.num_layout_edges(); ++l_e) REQUIRE(loaded.path(l_e) == original.path(l_e));
  for (int v = 0; v < original.mesh().num_vertices(); ++v)
    REQUIRE(loaded.mesh().position(v) == original.mesh().position(v));
}

TEST_CASE("embedding file: refuses files that do not fit", "[io]") {
  const PolygonSoup sphere = shapes::icosphere(4);
  const LayoutMesh layout = make_layout_mesh(shapes::tetrahedron_layout());
  const RefinableMesh target(sphere);
  TempDir dir;
  SECTION("not an embedding") {
    const auto p = write_text(dir.file("x"), "hello\n");
    REQUIRE_THROWS_WITH(read_embedding(p, layout, target), Contains("not a layout-embedding file"));
  }
  SECTION("other target") {
    const auto p = write_text(dir.file("x"), "layout-embedding 1\ntarget_vertices 3\n");
    REQUIRE_THROWS_WITH(read_embedding(p, layout, target), Contains("target with 3 vertices"));
  }
  SECTION("truncated") {
    Embedding e(layout, target, {0, 10, 20, 30});
    embed_greedy(e);
    std::ostringstream text;
    write_embedding(text, e);
    const std::string full = text.str();
    const auto p = write_text(dir.file("x"), full.substr(0, full.size() / 2));
    REQUIRE_THROWS_AS(read_embedding(p, layout, target), InputError);
  }
  SECTION("crossing paths") {
    // Two opposite edges of the tetrahedron (no common landmark, so no
    // cyclic order involved), both along mesh edges only (no splits): the
    // second through an interior vertex of the first is refused, the same
    // second routed around the first loads. So the refusal is the crossing.
    const std::vector<int> landmarks = {0, 10, 20, 30};
    auto ends = [&](int l_e) {
      const auto h = layout.halfedge_handle(layout.edge_handle(l_e), 0);
      return std::array<int, 2>{landmarks[layout.from_vertex_handle(h).idx()],
                                landmarks[layout.to_vertex_handle(h).idx()]};
    };
    int a = 0, b = -1;
    for (int l_e = 1; l_e < 6 && b < 0; ++l_e) {
      const auto x = ends(a), y = ends(l_e);
      if (x[0] != y[0] && x[0] != y[1] && x[1] != y[0] && x[1] != y[1]) b = l_e;
    }
    REQUIRE(b > 0);
    // Breadth-first search along mesh edges, avoiding `blocked`.
    auto route = [&](int from, int to, std::set<int> blocked) {
      std::vector<int> parent(target.num_vertices(), -1);
      std::vector<int> queue{from};
      parent[from] = from;
      for (std::size_t i = 0; i < queue.size() && parent[to] < 0; ++i) {
        const int v = queue[i];
        const int h0 = target.out_halfedge(v);
        int h = h0;
        do {
          const int w = target.to_vertex(h);
          if (parent[w] < 0 && !blocked.count(w)) {
            parent[w] = v;
            queue.push_back(w);
          }
          h = target.ccw_rotated(h);
        } while (h != h0);
      }
      REQUIRE(parent[to] >= 0);
      std::vector<int> path{to};
      while (path.back() != from) path.push_back(parent[path.back()]);
      std::reverse(path.begin(), path.end());
      return path;
    };
    auto others = [&](std::array<int, 2> keep) {
      std::set<int> s(landmarks.begin(), landmarks.end());
      s.erase(keep[0]);
      s.erase(keep[1]);
      return s;
    };
    const std::vector<int> first = route(ends(a)[0], ends(a)[1], others(ends(a)));
    REQUIRE(first.size() >= 3);
    const int middle = first[first.size() / 2];
    std::set<int> around_first = others(ends(b));
    around_first.insert(first.begin(), first.end());
    around_first.erase(middle);
    // Through `middle`: one half to it, the other from it, each avoiding the first path.
    std::vector<int> crossing = route(ends(b)[0], middle, around_first);
    std::set<int> second_half = around_first;
    second_half.insert(crossing.begin(), crossing.end() - 1);
    const std::vector<int> rest = route(middle, ends(b)[1], second_half);
    crossing.insert(crossing.end(), rest.begin() + 1, rest.end());
    around_first.insert(middle);
    const std::vector<int> around = route(ends(b)[0], ends(b)[1], around_first);
    auto file = [&](const std::vector<int>& second) {
      std::string text = "layout-embedding 1\ntarget_vertices " + std::to_string(target.num_vertices()) +
                         "\nlayout 4 6\nlandmark 0 0\nlandmark 1 10\nlandmark 2 20\nlandmark 3 30\n";
      for (const auto& [l_e, p] : {std::pair<int, const std::vector<int>&>{a, first}, {b, second}}) {
        text += "path " + std::to_string(l_e) + " " + std::to_string(p.size());
        for (int v : p) text += " " + std::to_string(v);
        text += "\n";
      }
      return write_text(dir.file("x"), text);
    };
    const Embedding loaded = read_embedding(file(around), layout, target);
    REQUIRE(loaded.num_embedded() == 2);
    REQUIRE_THROWS_WITH(read_embedding(file(crossing), layout, target),
                        Contains("path of layout edge " + std::to_string(b)) && Contains("crossing"));
  }
}
