#include "embed/embedding_file.hpp"
#include "embed/errors.hpp"
#include "embed/greedy.hpp"
#include "embed/layout.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <fstream>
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
    // Two paths through the same vertex: 0 -> 5 -> 10 and 20 -> 5 -> 30 are
    // rejected whatever the mesh looks like around vertex 5.
    const auto p = write_text(dir.file("x"),
                              "layout-embedding 1\ntarget_vertices " + std::to_string(target.num_vertices()) +
                                  "\nlayout 4 6\nlandmark 0 0\nlandmark 1 10\nlandmark 2 20\nlandmark 3 30\n"
                                  "path 0 3 0 5 10\n");
    REQUIRE_THROWS_AS(read_embedding(p, layout, target), InputError);
  }
}
