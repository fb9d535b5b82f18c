// Catmull-Clark limit points of a layout and the landmarks snapped from them.
// Expected values are derived by hand (in the comments), not printed by the code.
#include "embed/layout.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>

using namespace embed;
using namespace embed::testing;

namespace {

std::vector<Eigen::Vector3d> limits(const PolygonSoup& soup) {
  return subdivision_limit_points(make_layout_mesh(soup), soup.points);
}

/// A flat (nx x ny)-quad grid with spacing h, lifted onto z = x^2 + y^2.
PolygonSoup paraboloid_grid(int nx, int ny, double h) {
  PolygonSoup s;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = h * (i - nx / 2), y = h * (j - ny / 2);
      s.points.emplace_back(x, y, x * x + y * y);
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) s.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return s;
}

}  // namespace

TEST_CASE("subdivision_limit_points: the cube's corners go halfway to the centre", "[layout]") {
  // Cube [-1, 1]^3, corner (1, 1, 1): face points (1, 0, 0) and its turns,
  // edge points (0, 3/4, 3/4) and turns, vertex point 5/9 per coordinate;
  // limit (9 * 5/9 + 4 * 3/2 + 1) / 24 = 1/2 per coordinate.
  PolygonSoup cube = shapes::cube_layout();
  for (auto& p : cube.points) p *= std::sqrt(3.0);
  const auto limit = limits(cube);
  for (size_t v = 0; v < cube.points.size(); ++v) REQUIRE((limit[v] - 0.5 * cube.points[v]).norm() < 1e-12);
}

TEST_CASE("subdivision_limit_points: a tetrahedron's corners go 2/9 of the way out from its centroid", "[layout]") {
  // Regular tetrahedron about its centroid: face points -v_k / 3, edge
  // points (v0 + v1) / 3, vertex point 7 v0 / 27; limit
  // (9 * 7/27 + 4 * 2/3 + 1/3) / 24 v0 = 2/9 v0. Triangles are not quads:
  // this checks the first step's general-polygon rules.
  PolygonSoup tet = shapes::tetrahedron_layout();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : tet.points) centroid += p / 4;
  for (auto& p : tet.points) p += Eigen::Vector3d(0.3, -0.2, 0.5);  // any position: the rule is affine
  centroid += Eigen::Vector3d(0.3, -0.2, 0.5);
  const auto limit = limits(tet);
  for (size_t v = 0; v < 4; ++v)
    REQUIRE((limit[v] - (centroid + 2.0 / 9.0 * (tet.points[v] - centroid))).norm() < 1e-12);
}

TEST_CASE("subdivision_limit_points: a regular grid gives the bicubic B-spline's values", "[layout]") {
  // The uniform cubic B-spline through samples x^2 at spacing h takes
  // (x - h)^2 / 6 + 4 x^2 / 6 + (x + h)^2 / 6 = x^2 + h^2 / 3 at a knot; the
  // tensor product on z = x^2 + y^2 adds h^2 / 3 per direction inside, and
  // the boundary curve adds h^2 / 3 along the boundary only.
  const double h = 0.25;
  const int n = 6;
  const PolygonSoup grid = paraboloid_grid(n, n, h);
  const auto limit = limits(grid);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      const Eigen::Vector3d& p = grid.points[id(i, j)];
      REQUIRE((limit[id(i, j)] - Eigen::Vector3d(p.x(), p.y(), p.z() + 2 * h * h / 3)).norm() < 1e-12);
    }
  // On the edge y = -3h away from its ends, the curve runs along x.
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector3d& p = grid.points[id(i, 0)];
    REQUIRE((limit[id(i, 0)] - Eigen::Vector3d(p.x(), p.y(), p.z() + h * h / 3)).norm() < 1e-12);
  }
}

TEST_CASE("make_problem: a control mesh off the surface snaps its limit points", "[layout][validation]") {
  // A tetrahedron whose limit points lie on the unit sphere, about a
  // centroid off the sphere's centre: its own vertices lie 3.5 times as
  // far out and point elsewhere, so they snap to other sphere vertices.
  std::vector<Eigen::Vector3d> on_sphere = {Eigen::Vector3d(1, 0.2, 0.1).normalized(),
                                            Eigen::Vector3d(-0.5, 0.9, 0.1).normalized(),
                                            Eigen::Vector3d(-0.4, -0.8, 0.3).normalized(),
                                            Eigen::Vector3d(0.1, 0.1, -1).normalized()};
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : on_sphere) centroid += p / 4;
  PolygonSoup cage = shapes::tetrahedron_layout();
  for (int v = 0; v < 4; ++v) cage.points[v] = centroid + 4.5 * (on_sphere[v] - centroid);  // limit 2/9 of this
  cage.source = "cage.obj";
  PolygonSoup sphere = shapes::icosphere(12);
  sphere.source = "sphere.obj";
  PolygonSoup limit_points;
  limit_points.points = on_sphere;
  const std::vector<int> from_limits = nearest_vertices(sphere, limit_points);
  const std::vector<int> from_vertices = nearest_vertices(sphere, cage);
  REQUIRE(from_limits != from_vertices);

  ProblemOptions options;
  const Problem automatic = make_problem(sphere, cage, options);
  REQUIRE(automatic.snapped_limit_points);
  REQUIRE(automatic.landmarks == from_limits);
  options.snap = LayoutSnap::Vertices;
  const Problem vertices = make_problem(sphere, cage, options);
  REQUIRE_FALSE(vertices.snapped_limit_points);
  REQUIRE(vertices.landmarks == from_vertices);

  // A layout drawn on the surface keeps its vertices under auto, and takes
  // its limit points only when asked.
  PolygonSoup on_surface = shapes::cube_layout();
  on_surface.source = "cube.obj";
  options.snap = LayoutSnap::Auto;
  const Problem drawn = make_problem(sphere, on_surface, options);
  REQUIRE_FALSE(drawn.snapped_limit_points);
  options.snap = LayoutSnap::LimitPoints;
  REQUIRE(make_problem(sphere, on_surface, options).snapped_limit_points);
}


TEST_CASE("without_valence_two: edge midpoints leave, corners and boundary vertices stay", "[layout]") {
  std::vector<int> kept;
  const PolygonSoup cube = without_valence_two(octagon_cube(), kept);
  REQUIRE(kept == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7});
  REQUIRE(cube.faces == shapes::cube_layout().faces);
  REQUIRE(cube.points == shapes::cube_layout().points);

  // A disk's corners have two edges too, but they shape its boundary.
  PolygonSoup disk;
  disk.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  disk.faces = {{0, 1, 2, 3}};
  REQUIRE(without_valence_two(disk, kept).faces == disk.faces);
  REQUIRE(kept.size() == 4);

  // Two triangles glued along all three edges: nothing would be left.
  PolygonSoup pillow;
  pillow.source = "pillow.obj";
  pillow.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  pillow.faces = {{0, 1, 2}, {0, 2, 1}};
  REQUIRE_THROWS_WITH(without_valence_two(pillow, kept),
                      Catch::Matchers::Contains("pillow.obj") && Catch::Matchers::Contains("face 0"));
}

TEST_CASE("make_problem: dropped valence-2 vertices skip their landmarks", "[layout][validation]") {
  PolygonSoup sphere = shapes::icosphere(12);
  sphere.source = "sphere.obj";
  const PolygonSoup octagons = octagon_cube();
  // One landmark per vertex of the file, each its nearest sphere vertex.
  const std::vector<int> per_file_vertex = nearest_vertices(sphere, octagons);
  ProblemOptions options;
  options.landmarks = per_file_vertex;
  options.drop_valence_two = true;
  const Problem dropped = make_problem(sphere, octagons, options);
  REQUIRE(dropped.layout.n_vertices() == 8);
  REQUIRE(dropped.layout.n_faces() == 6);
  REQUIRE(dropped.landmarks == std::vector<int>(per_file_vertex.begin(), per_file_vertex.begin() + 8));
  options.drop_valence_two = false;
  const Problem kept = make_problem(sphere, octagons, options);
  REQUIRE(kept.layout.n_vertices() == 20);
  REQUIRE(kept.landmarks == per_file_vertex);
}

TEST_CASE("reversed: the corners' normals follow their corners, turned to the new front", "[embed]") {
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  soup.faces = {{0, 1, 2}, {1, 3, 2}};
  for (int k = 0; k < 6; ++k) soup.corner_normals.push_back(Eigen::Vector3d(k, 0, 1));
  const PolygonSoup r = reversed(soup);
  CHECK(r.faces[0] == std::vector<int>{2, 1, 0});
  CHECK(r.faces[1] == std::vector<int>{2, 3, 1});
  const std::vector<int> from = {2, 1, 0, 5, 4, 3};
  for (int k = 0; k < 6; ++k) CHECK(r.corner_normals[k] == -soup.corner_normals[from[k]]);
}
