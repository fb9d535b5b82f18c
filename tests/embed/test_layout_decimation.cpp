// Layout templates by decimation: topology, orientation, landmark order,
// embeddability, and clear refusals.
#include "embed/embedding.hpp"
#include "embed/errors.hpp"
#include "embed/greedy.hpp"
#include "embed/landmarks.hpp"
#include "embed/layout.hpp"
#include "embed/layout_decimation.hpp"
#include "embed/mesh_validation.hpp"
#include "embed/refinable_mesh.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>

using namespace embed;
using namespace embed::testing;
using Catch::Matchers::Contains;

namespace {

/// Landmarks at the vertices nearest to the 8 corners of a cube.
std::vector<int> cube_corner_landmarks(const PolygonSoup& sphere) {
  return nearest_vertices(sphere, shapes::cube_layout());
}

/// Every undirected edge of the soup appears in exactly two faces, once in
/// each direction (consistent orientation, checked without check_surface).
void require_consistently_oriented(const PolygonSoup& soup) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : soup.faces)
    for (size_t i = 0; i < f.size(); ++i) ++directed[{f[i], f[(i + 1) % f.size()]}];
  for (const auto& [edge, count] : directed) {
    INFO("edge " << edge.first << " -> " << edge.second);
    REQUIRE(count == 1);
    REQUIRE(directed.count({edge.second, edge.first}) == 1);
  }
}

}  // namespace

TEST_CASE("decimating a sphere to 8 landmarks gives a genus-0 layout on them", "[decimation]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const std::vector<int> landmarks = cube_corner_landmarks(sphere);
  const LayoutDecimationResult r = decimate_to_landmarks(sphere, landmarks);

  const PolygonSoup& layout = r.layout;
  REQUIRE(layout.points.size() == 8);
  // A closed genus-0 triangulation with 8 vertices: E = 3V - 6, F = 2V - 4.
  REQUIRE(layout.faces.size() == 12);
  std::set<std::pair<int, int>> edges;
  for (const auto& f : layout.faces) {
    REQUIRE(f.size() == 3);
    for (int i = 0; i < 3; ++i) edges.insert(std::minmax(f[i], f[(i + 1) % 3]));
  }
  REQUIRE(edges.size() == 18);
  require_consistently_oriented(layout);
  const SurfaceTopology t = validate_layout(layout);
  REQUIRE(t.is_closed());
  REQUIRE(t.genus() == 0);
  REQUIRE(r.collapses == static_cast<int>(sphere.points.size()) - 8);
  // Layout vertex i is landmark i.
  for (int i = 0; i < 8; ++i) REQUIRE(layout.points[i] == sphere.points[landmarks[i]]);
  // Outward like the sphere: each face's normal points away from the centre.
  for (const auto& f : layout.faces) {
    const auto& p = layout.points;
    const Eigen::Vector3d n = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
    REQUIRE(n.dot(p[f[0]] + p[f[1]] + p[f[2]]) > 0);
  }
  REQUIRE(r.opposed_triangles == 0);
  // The nearest-landmark regions of adjacent cube corners share a side, so
  // the decimation (which contracts each region onto its landmark) keeps all
  // 12 cube edges; the other 6 edges are one diagonal per cube face.
  const PolygonSoup cube = shapes::cube_layout();
  for (const auto& f : cube.faces)
    for (size_t i = 0; i < f.size(); ++i) {
      INFO("cube edge " << f[i] << " - " << f[(i + 1) % f.size()]);
      REQUIRE(edges.count(std::minmax(f[i], f[(i + 1) % f.size()])) == 1);
    }
}

TEST_CASE("a decimated layout embeds into its own mesh with its landmarks", "[decimation]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const std::vector<int> landmarks = shapes::random_vertices(14, static_cast<int>(sphere.points.size()), 7);
  const LayoutDecimationResult r = decimate_to_landmarks(sphere, landmarks);
  REQUIRE(r.layout.points.size() == 14);
  REQUIRE(r.layout.faces.size() == 2 * 14 - 4);
  const LayoutMesh layout = make_layout_mesh(r.layout);
  const RefinableMesh target(sphere);
  Embedding embedding(layout, target, landmarks);
  GreedyOptions options;
  options.algorithm = GreedyAlgorithm::Kraevoy;
  const GreedyResult g = embed_greedy(embedding, options);
  REQUIRE(g.complete);
  REQUIRE(embedding.is_complete());
}

TEST_CASE("decimation keeps the genus and the disk boundary", "[decimation]") {
  SECTION("torus with 16 spread landmarks becomes a genus-1 layout") {
    const std::string torus = shared_data("synthetic/broken/target_genus1_torus/target.obj");
    const PolygonSoup mesh = read_polygon_soup(torus);
    // Landmarks on a regular 4 x 4 pattern of the torus' parameter grid would
    // need its structure; farthest-point sampling spreads them without it.
    std::vector<int> landmarks = {0};
    std::vector<double> d(mesh.points.size());
    for (size_t v = 0; v < d.size(); ++v) d[v] = (mesh.points[v] - mesh.points[0]).norm();
    while (landmarks.size() < 16) {
      const int far = static_cast<int>(std::max_element(d.begin(), d.end()) - d.begin());
      landmarks.push_back(far);
      for (size_t v = 0; v < d.size(); ++v) d[v] = std::min(d[v], (mesh.points[v] - mesh.points[far]).norm());
    }
    const LayoutDecimationResult r = decimate_to_landmarks(mesh, landmarks);
    REQUIRE(r.layout.points.size() == 16);
    REQUIRE(r.topology.euler_characteristic() == 0);
    REQUIRE(r.topology.is_closed());
    REQUIRE(check_surface(r.layout, "layout").genus() == 1);
    require_consistently_oriented(r.layout);
  }
  SECTION("a disk stays a disk with one boundary loop") {
    const PolygonSoup disk = shapes::grid_disk(12, 12);
    const std::vector<int> landmarks = nearest_vertices(disk, grid_disk_layout());
    const LayoutDecimationResult r = decimate_to_landmarks(disk, landmarks);
    REQUIRE(r.layout.points.size() == 9);
    REQUIRE(r.topology.num_boundary_loops == 1);
    REQUIRE(r.topology.euler_characteristic() == 1);
    REQUIRE(validate_layout(r.layout).num_boundary_loops == 1);
  }
}

TEST_CASE("where checked collapses run out (a hand's fingertips) the layout is still valid", "[decimation]") {
  const std::string hand = shared_data("github-patr-schm-surface-maps/data/meshes/hand/hand_plain.obj");
  const PolygonSoup mesh = read_polygon_soup(hand);
  const RefinableMesh target(mesh);
  const std::vector<int> landmarks =
      read_landmarks(shared_data("github-patr-schm-surface-maps/data/meshes/hand/hand_plain.pinned"), target);
  const LayoutDecimationResult r = decimate_to_landmarks(mesh, landmarks);
  REQUIRE(r.unoriented_collapses > 0);  // the fallback was needed here
  REQUIRE(r.layout.points.size() == 5);
  REQUIRE(r.layout.faces.size() == 6);
  require_consistently_oriented(r.layout);
  REQUIRE(validate_layout(r.layout).genus() == 0);
  const LayoutMesh layout = make_layout_mesh(r.layout);
  Embedding embedding(layout, target, landmarks);
  REQUIRE(embed_greedy(embedding, {}).complete);
}

TEST_CASE("decimation refuses what it cannot do, naming the file", "[decimation]") {
  SECTION("too few landmarks for the genus") {
    const std::string torus = shared_data("synthetic/broken/target_genus1_torus/target.obj");
    const PolygonSoup mesh = read_polygon_soup(torus);
    REQUIRE_THROWS_WITH(decimate_to_landmarks(mesh, {0, 100, 200, 300, 400, 500}),
                        Contains("target.obj") && Contains("genus 1 needs at least 7 vertices"));
  }
  SECTION("landmarks bunched on a torus leave vertices no collapse or flip can remove") {
    const std::string torus = shared_data("synthetic/broken/target_genus1_torus/target.obj");
    REQUIRE_THROWS_WITH(decimate_to_landmarks(read_polygon_soup(torus), {0, 10, 20, 30, 40, 50, 60, 70}),
                        Contains("cannot decimate to the 8 landmarks") && Contains("other vertices are left"));
  }
  SECTION("a sphere needs four") {
    const PolygonSoup sphere = shapes::icosphere(4);
    REQUIRE_THROWS_WITH(decimate_to_landmarks(sphere, {0, 5, 9}), Contains("needs at least 4 vertices"));
  }
  SECTION("non-triangle faces") {
    PolygonSoup cube = shapes::cube_layout();
    cube.source = "cube.obj";
    REQUIRE_THROWS_WITH(check_decimation_input(cube), Contains("cube.obj: face 0 has 4 corners"));
  }
}

TEST_CASE("landmarks for make-layout: id files of any count, or a mesh's positions", "[decimation]") {
  TempDir dir;
  const PolygonSoup sphere = shapes::icosphere(4);
  const RefinableMesh target(sphere);
  REQUIRE(read_landmarks(write_text(dir.file("l.vts"), "3 0 0 0\n7 1 1 1\n11 0 1 0\n"), target) ==
          std::vector<int>{3, 7, 11});
  REQUIRE(read_landmarks(write_text(dir.file("l.pinned"), "lk 5\nlk 2\n"), target) == std::vector<int>{5, 2});
  PolygonSoup near_vertices;
  near_vertices.points = {sphere.points[9] * 1.01, sphere.points[4] * 0.99, sphere.points[20] * 1.02};
  near_vertices.faces = {{0, 1, 2}};
  REQUIRE(read_landmarks(write_obj(dir.file("points.obj"), near_vertices), target) == std::vector<int>{9, 4, 20});
  REQUIRE_THROWS_WITH(read_landmarks(write_text(dir.file("dup.txt"), "4\n8\n4\n"), target),
                      Contains("dup.txt: landmarks 0 and 2 both sit on target vertex 4"));
  REQUIRE_THROWS_WITH(read_landmarks(write_text(dir.file("empty.txt"), "# nothing\n"), target),
                      Contains("empty.txt: contains no landmarks"));
}

TEST_CASE("decimate_to_landmarks: on a sphere the layout is the landmarks' convex hull", "[decimation]") {
  // Points on a sphere in general position (jittered, then back on the
  // sphere): their Delaunay triangulation is their convex hull, which the
  // flips after the collapses reach; the hull is found here by brute force.
  PolygonSoup sphere = shapes::icosphere(12);
  std::uint32_t state = 12345;
  auto jitter = [&] {
    state = state * 1664525u + 1013904223u;
    return 0.04 * (static_cast<double>(state >> 8) / (1u << 24) - 0.5);
  };
  for (auto& p : sphere.points) {
    p += Eigen::Vector3d(jitter(), jitter(), jitter());
    p.normalize();
  }
  // Unevenly spread: a dense cap and a sparse rest, where regions meeting
  // along mesh edges leave edges that are not Delaunay.
  std::vector<int> landmarks;
  for (int v = 0; v < static_cast<int>(sphere.points.size()) && landmarks.size() < 30; v += 37)
    if (sphere.points[v].z() > 0.6 || v % 3 == 0) landmarks.push_back(v);
  const auto r = decimate_to_landmarks(sphere, landmarks);
  const auto& p = r.layout.points;
  const int n = static_cast<int>(p.size());
  std::set<std::array<int, 3>> hull, layout;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const Eigen::Vector3d normal = (p[j] - p[i]).cross(p[k] - p[i]);
        int above = 0, below = 0;
        for (int l = 0; l < n; ++l) {
          const double d = normal.dot(p[l] - p[i]);
          above += d > 1e-12;
          below += d < -1e-12;
        }
        if (above == 0 || below == 0) hull.insert({i, j, k});
      }
  for (const auto& f : r.layout.faces) {
    std::array<int, 3> t{f[0], f[1], f[2]};
    std::sort(t.begin(), t.end());
    layout.insert(t);
  }
  INFO("landmarks " << n << ", Delaunay flips " << r.delaunay_flips);
  REQUIRE(hull.size() == static_cast<size_t>(2 * n - 4));
  REQUIRE(layout == hull);
}
