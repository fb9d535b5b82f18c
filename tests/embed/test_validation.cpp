#include "embed/errors.hpp"
#include "embed/mesh_validation.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace embed;
using namespace embed::testing;
using Catch::Matchers::Contains;

namespace {
PolygonSoup tetrahedron() {
  PolygonSoup s = shapes::tetrahedron_layout();
  s.source = "tet.obj";
  return s;
}

PolygonSoup torus(int n, int m) {
  PolygonSoup s;
  s.source = "torus.obj";
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      s.points.emplace_back((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      s.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

void require_refused(const PolygonSoup& soup, const std::string& fragment) {
  REQUIRE_THROWS_WITH(validate_target(soup), Contains(fragment) && Contains(soup.source));
}
}  // namespace

TEST_CASE("validate_target: accepts a sphere and a disk", "[validation]") {
  auto sphere = shapes::icosphere(4);
  const auto t = validate_target(sphere);
  REQUIRE(t.euler_characteristic() == 2);
  REQUIRE(t.genus() == 0);
  const auto d = validate_target(shapes::grid_disk(4, 4));
  REQUIRE(d.num_boundary_loops == 1);
  REQUIRE(d.euler_characteristic() == 1);
}

TEST_CASE("validate_target: refuses non-triangles", "[validation]") {
  PolygonSoup cube = shapes::cube_layout();
  require_refused(cube, "face 0 has 4 corners");
}

TEST_CASE("validate_target: refuses a non-manifold edge", "[validation]") {
  PolygonSoup s = tetrahedron();
  s.faces.push_back(s.faces[0]);  // duplicate face: three faces on its edges
  require_refused(s, "non-manifold edge");
}

TEST_CASE("validate_target: refuses a non-manifold vertex", "[validation]") {
  // Two tetrahedra sharing one vertex.
  PolygonSoup s = tetrahedron();
  const int n = static_cast<int>(s.points.size());
  for (int i = 1; i < 4; ++i) s.points.push_back(-s.points[i]);
  const auto faces = s.faces;
  for (auto f : faces) {
    for (int& v : f) v = v == 0 ? 0 : v + n - 1;
    std::reverse(f.begin(), f.end());
    s.faces.push_back(f);
  }
  require_refused(s, "non-manifold vertex 0");
}

TEST_CASE("validate_target: refuses several components", "[validation]") {
  PolygonSoup s = tetrahedron();
  const int n = static_cast<int>(s.points.size());
  for (int i = 0; i < n; ++i) s.points.push_back(s.points[i] + Eigen::Vector3d(5, 0, 0));
  const auto faces = s.faces;
  for (auto f : faces) {
    for (int& v : f) v += n;
    s.faces.push_back(f);
  }
  require_refused(s, "2 connected components");
}

TEST_CASE("validate_target: refuses genus 1", "[validation]") {
  require_refused(torus(12, 8), "genus 1");
}

TEST_CASE("validate_target: refuses two boundary loops", "[validation]") {
  PolygonSoup s = torus(12, 8);
  // Cut the torus open along one meridian ring of faces: an annulus.
  s.faces.erase(s.faces.begin(), s.faces.begin() + 16);
  require_refused(s, "2 boundary loops");
}

TEST_CASE("validate_target: a third face on an edge is non-manifold whatever the face order", "[validation]") {
  // Faces 0 and 1 share edge (0, 1) in the same direction; face 2 is the
  // third on it. Reported as a non-manifold edge, not as a flipped face.
  PolygonSoup s;
  s.source = "fan.obj";
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}};
  s.faces = {{0, 1, 2}, {0, 1, 3}, {1, 0, 4}};
  require_refused(s, "non-manifold edge (0, 1)");
}

TEST_CASE("validate_target: refuses two faces on the same corners", "[validation]") {
  PolygonSoup pillow;
  pillow.source = "pillow.obj";
  pillow.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  pillow.faces = {{0, 1, 2}, {0, 2, 1}};
  require_refused(pillow, "have the same corners");
}

TEST_CASE("validate_target: judges degeneracy independently of scale", "[validation]") {
  for (double scale : {1e-200, 1e-6, 1e6, 1e90}) {
    PolygonSoup s = shapes::icosphere(2);
    for (auto& p : s.points) p *= scale;
    INFO("scale " << scale);
    REQUIRE_NOTHROW(validate_target(s));
  }
  PolygonSoup huge = shapes::icosphere(2);
  huge.points[7].x() = 1e300;
  REQUIRE_THROWS_WITH(validate_target(huge), Contains("vertex 7"));
}

TEST_CASE("validate_target: refuses inconsistent orientation", "[validation]") {
  PolygonSoup s = shapes::icosphere(2);
  std::reverse(s.faces[5].begin(), s.faces[5].end());
  require_refused(s, "oriented inconsistently");
}

TEST_CASE("validate_target: refuses inward orientation", "[validation]") {
  PolygonSoup s = shapes::icosphere(2);
  for (auto& f : s.faces) std::reverse(f.begin(), f.end());
  require_refused(s, "oriented inward");
}

TEST_CASE("validate_target: refuses degenerate and NaN geometry", "[validation]") {
  PolygonSoup s = shapes::icosphere(2);
  s.points[s.faces[3][0]] = s.points[s.faces[3][1]];
  REQUIRE_THROWS_WITH(validate_target(s), Contains("degenerate"));
  PolygonSoup t = shapes::icosphere(2);
  t.points[4].x() = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(validate_target(t), Contains("vertex 4 has a non-finite coordinate"));
}

TEST_CASE("validate_target: refuses unused vertices and empty meshes", "[validation]") {
  PolygonSoup s = shapes::icosphere(2);
  s.points.emplace_back(9, 9, 9);
  REQUIRE_THROWS_WITH(validate_target(s), Contains("is not used by any face"));
  PolygonSoup empty;
  empty.source = "empty.obj";
  REQUIRE_THROWS_WITH(validate_target(empty), Contains("contains no faces"));
}

TEST_CASE("validate_layout: refuses inconsistent orientation and accepts polygons", "[validation]") {
  PolygonSoup cube = shapes::cube_layout();
  REQUIRE(validate_layout(cube).euler_characteristic() == 2);
  std::reverse(cube.faces[2].begin(), cube.faces[2].end());
  REQUIRE_THROWS_WITH(validate_layout(cube), Contains("oriented inconsistently"));
}

TEST_CASE("validate_layout: refuses a layout in two pieces and a non-manifold one", "[validation]") {
  PolygonSoup two = shapes::tetrahedron_layout();
  two.source = "layout.obj";
  for (int i = 0; i < 4; ++i) two.points.push_back(two.points[i] + Eigen::Vector3d(3, 0, 0));
  for (int f = 0; f < 4; ++f) {
    auto face = two.faces[f];
    for (int& v : face) v += 4;
    two.faces.push_back(face);
  }
  REQUIRE_THROWS_WITH(validate_layout(two), Contains("layout.obj") && Contains("2 connected components"));
  PolygonSoup pinched = shapes::cube_layout();
  pinched.faces.push_back({0, 3, 5});  // a third face on edge (0, ...) region: non-manifold
  REQUIRE_THROWS_AS(validate_layout(pinched), InputError);
}

namespace {
struct ProblemFiles {
  TempDir dir;
  std::string target, layout;
  ProblemFiles(const PolygonSoup& t, const PolygonSoup& l) {
    target = write_obj(dir.file("target.obj"), t);
    layout = write_obj(dir.file("layout.obj"), l);
  }
  ProblemOptions options(const std::string& landmarks = "") const {
    ProblemOptions o;
    o.target_path = target;
    o.layout_path = layout;
    o.landmarks_path = landmarks;
    return o;
  }
};
}  // namespace

TEST_CASE("load_problem: refuses a layout whose Euler characteristic differs", "[validation]") {
  PolygonSoup disk_layout;
  disk_layout.points = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  disk_layout.faces = {{0, 1, 2}};
  ProblemFiles files(shapes::icosphere(3), disk_layout);
  REQUIRE_THROWS_WITH(load_problem(files.options()), Contains("must match") && Contains("layout.obj"));
}

TEST_CASE("load_problem: refuses bad landmark files", "[validation]") {
  ProblemFiles files(shapes::icosphere(3), shapes::tetrahedron_layout());
  const auto& dir = files.dir;
  SECTION("duplicate") {
    const auto path = write_text(dir.file("dup.txt"), "1\n5\n5\n9\n");
    REQUIRE_THROWS_WITH(load_problem(files.options(path)),
                        Contains("landmarks 1 and 2 both sit on target vertex 5"));
  }
  SECTION("out of range") {
    const auto path = write_text(dir.file("range.txt"), "1\n2\n3\n100000\n");
    REQUIRE_THROWS_WITH(load_problem(files.options(path)), Contains("line 4") && Contains("out of range"));
  }
  SECTION("count mismatch") {
    const auto path = write_text(dir.file("short.txt"), "1\n2\n3\n");
    REQUIRE_THROWS_WITH(load_problem(files.options(path)), Contains("has 3 landmarks but the layout has 4"));
  }
  SECTION("garbage") {
    const auto path = write_text(dir.file("bad.txt"), "1\n2\nthree\n4\n");
    REQUIRE_THROWS_WITH(load_problem(files.options(path)), Contains("line 3"));
  }
  SECTION("all three forms are read") {
    const auto path = write_text(dir.file("mixed.txt"), "# comment\n1\nlk 2\n3 0.1 0.2 0.3\n\n4 # the last\n");
    REQUIRE(load_problem(files.options(path)).landmarks == std::vector<int>{1, 2, 3, 4});
  }
  SECTION("coordinates of 'id x y z' are not read") {
    const auto path = write_text(dir.file("vts.txt"), "1 nan nan nan\n2 0 0 0\n3 a b c\n4 1 2 3\n");
    REQUIRE(load_problem(files.options(path)).landmarks == std::vector<int>{1, 2, 3, 4});
  }
  SECTION("a directory") {
    std::filesystem::create_directories(dir.file("lmdir"));
    REQUIRE_THROWS_WITH(load_problem(files.options(dir.file("lmdir"))), Contains("is a directory"));
  }
  SECTION("binary junk is quoted safely") {
    const auto path = write_text(dir.file("junk.txt"), std::string("ab\x01\x02" "cd\n"));
    REQUIRE_THROWS_WITH(load_problem(files.options(path)), Contains("'ab??cd'"));
  }
}

TEST_CASE("load_problem: refuses a landmark on the boundary", "[validation]") {
  PolygonSoup layout;
  layout.points = {{1, 1, 0}, {3, 1, 0}, {2, 3, 0}};
  layout.faces = {{0, 1, 2}};
  ProblemFiles files(shapes::grid_disk(5, 5), layout);
  const auto path = write_text(files.dir.file("lm.txt"), "7\n0\n20\n");
  REQUIRE_THROWS_WITH(load_problem(files.options(path)), Contains("lies on the target boundary"));
}

TEST_CASE("load_problem: flips a mirrored layout and keeps it on request", "[validation]") {
  PolygonSoup mirrored = shapes::cube_layout();
  for (auto& f : mirrored.faces) std::reverse(f.begin(), f.end());
  ProblemFiles files(shapes::icosphere(6), mirrored);
  Problem p = load_problem(files.options());
  REQUIRE(p.layout_flipped);
  REQUIRE(p.opposed_area_fraction > 0.99);
  REQUIRE_FALSE(p.warnings.empty());
  auto keep = files.options();
  keep.orientation = OrientationPolicy::Keep;
  REQUIRE_FALSE(load_problem(keep).layout_flipped);

  ProblemFiles right(shapes::icosphere(6), shapes::cube_layout());
  Problem q = load_problem(right.options());
  REQUIRE_FALSE(q.layout_flipped);
  REQUIRE(q.opposed_area_fraction < 0.01);
  auto flip = right.options();
  flip.orientation = OrientationPolicy::Flip;
  REQUIRE(load_problem(flip).layout_flipped);
}

TEST_CASE("load_problem: snapped landmarks are distinct nearest vertices", "[validation]") {
  ProblemFiles files(shapes::icosphere(6), shapes::cube_layout());
  Problem p = load_problem(files.options());
  REQUIRE(p.landmarks.size() == 8);
  std::set<int> distinct(p.landmarks.begin(), p.landmarks.end());
  REQUIRE(distinct.size() == 8);
  // Independent check: brute-force nearest vertex.
  const auto cube = shapes::cube_layout();
  for (int i = 0; i < 8; ++i) {
    int best = 0;
    for (int v = 0; v < p.target.num_vertices(); ++v)
      if ((p.target.position(v) - cube.points[i]).norm() < (p.target.position(best) - cube.points[i]).norm())
        best = v;
    REQUIRE(p.landmarks[i] == best);
  }
}

TEST_CASE("load_problem: refuses the broken inputs in the shared data", "[validation][data]") {
  struct Case {
    const char* folder;
    const char* fragment;
  };
  const Case cases[] = {
      {"target_genus1_torus_with_cube_layout", "genus 1"},
      {"target_open_one_face_removed", "must match"},
      {"target_inward_orientation", "oriented inward"},
      {"target_inconsistent_orientation", "oriented inconsistently"},
      {"target_nonmanifold_duplicate_face", "non-manifold edge"},
      {"layout_duplicate_landmark", "both sit on target vertex"},
      {"layout_inconsistent_orientation", "oriented inconsistently"},
  };
  for (const auto& c : cases) {
    const std::string base = std::string("synthetic/broken/") + c.folder + "/";
    const std::string target = shared_data(base + "target.obj");
    ProblemOptions o;
    o.target_path = target;
    o.layout_path = shared_data(base + "layout_cube.obj");
    o.landmarks_path = shared_data(base + "landmarks_cube.vts");
    INFO(c.folder);
    REQUIRE_THROWS_WITH(load_problem(o), Contains(c.fragment));
  }
}
