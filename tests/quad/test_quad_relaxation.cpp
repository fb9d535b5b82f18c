// libquad: the final relaxation of a quad mesh on its target, on a flat
// grid where the answer is known: a point pushed across its neighbours folds
// the quads round it, and the grid position unfolds them; a point pushed
// less shears them, and the last rounds bring it back.
#include "embed/polygon_soup.hpp"
#include "embed/refinable_mesh.hpp"
#include "embed/shapes.hpp"
#include "quad/quad_relaxation.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>

namespace {

constexpr int kCells = 4;  // quads per side of the unit square
constexpr double kSpacing = 1.0 / kCells;

int grid_index(int i, int j) { return j * (kCells + 1) + i; }

/// The unit square in the plane z = 0, two triangles per cell of a finer grid.
embed::RefinableMesh flat_square() {
  constexpr int n = 2 * kCells;
  embed::PolygonSoup soup;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) soup.points.emplace_back(double(i) / n, double(j) / n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      soup.faces.push_back({a, b, c});
      soup.faces.push_back({a, c, d});
    }
  return embed::RefinableMesh(soup);
}

/// The 4 x 4 quad grid on the square, its centre point moved to (x, y).
quad::QuadMesh grid_with_centre_at(double x, double y) {
  quad::QuadMesh mesh;
  for (int j = 0; j <= kCells; ++j)
    for (int i = 0; i <= kCells; ++i) {
      mesh.points.emplace_back(i * kSpacing, j * kSpacing, 0.0);
      mesh.point_normals.emplace_back(0.0, 0.0, 1.0);
    }
  mesh.points[grid_index(2, 2)] = Eigen::Vector3d(x, y, 0.0);
  for (int j = 0; j < kCells; ++j)
    for (int i = 0; i < kCells; ++i) {
      mesh.quads.push_back({grid_index(i, j), grid_index(i + 1, j), grid_index(i + 1, j + 1), grid_index(i, j + 1)});
      mesh.quad_patch.push_back(0);
    }
  return mesh;
}

int inverted(const quad::QuadMesh& mesh) {
  const std::vector<double> j = quad::scaled_jacobians(mesh);
  return static_cast<int>(std::count_if(j.begin(), j.end(), [](double s) { return s <= 0; }));
}

}  // namespace

TEST_CASE("relax_quads: a layout vertex moves within its reach, a pinned point not at all", "[quad]") {
  const embed::RefinableMesh square = flat_square();
  const quad::SurfaceProjection surface(square, std::vector<char>(square.num_faces(), 1));
  // The centre, at (0.5, 0.5) on the grid, pushed past its right
  // neighbour (0.75, 0.5): the quads round it fold.
  const Eigen::Vector3d pushed(0.5 + 1.2 * kSpacing, 0.5 + 0.3 * kSpacing, 0.0);
  const quad::QuadMesh folded = grid_with_centre_at(pushed.x(), pushed.y());
  REQUIRE(inverted(folded) > 0);
  const int centre = grid_index(2, 2);
  // Every other point is pinned, so only the centre can mend it.
  std::vector<quad::Hold> hold(folded.points.size(), quad::Hold::Pinned);

  SECTION("free, it unfolds the quads") {
    quad::QuadMesh mesh = folded;
    hold[centre] = quad::Hold::Free;
    const quad::RelaxationResult r = quad::relax_quads(mesh, surface, hold);
    REQUIRE(r.inverted_before == inverted(folded));
    REQUIRE(inverted(mesh) == 0);
    REQUIRE(r.inverted_after == 0);
    REQUIRE(r.max_anchor_shift == 0);  // nothing anchored
    for (size_t v = 0; v < mesh.points.size(); ++v)
      if (static_cast<int>(v) != centre) REQUIRE(mesh.points[v] == folded.points[v]);
  }
  SECTION("anchored, it stays within its reach of where it started, and reports its shift") {
    // Its mean edge at the start, from the four neighbours.
    double edge = 0;
    for (int n : {grid_index(1, 2), grid_index(3, 2), grid_index(2, 1), grid_index(2, 3)})
      edge += (folded.points[n] - pushed).norm() / 4;
    hold[centre] = quad::Hold::Anchored;
    for (double reach : {0.25, 1.0}) {
      INFO("reach " << reach);
      quad::QuadMesh mesh = folded;
      quad::RelaxationOptions options;
      options.anchor_reach = reach;
      const quad::RelaxationResult r = quad::relax_quads(mesh, surface, hold, options);
      const double shift = (mesh.points[centre] - pushed).norm();
      // A gradient step can end exactly at the reach: round-off allowed.
      REQUIRE(shift <= reach * edge * (1 + 1e-12));
      REQUIRE(r.max_anchor_shift == Approx(shift / edge));
      REQUIRE(mesh.points[centre].z() == Approx(0).margin(1e-12));  // still on the square
      REQUIRE(inverted(mesh) <= inverted(folded));
    }
    // A full edge of reach is enough here to get back inside the neighbours.
    quad::QuadMesh mesh = folded;
    quad::relax_quads(mesh, surface, hold);
    REQUIRE(inverted(mesh) == 0);
  }
  SECTION("with no reach, an anchored point stays where it is") {
    quad::QuadMesh mesh = folded;
    hold[centre] = quad::Hold::Anchored;
    quad::RelaxationOptions options;
    options.anchor_reach = 0;
    const quad::RelaxationResult r = quad::relax_quads(mesh, surface, hold, options);
    REQUIRE(mesh.points == folded.points);
    REQUIRE(r.moves == 0);
    REQUIRE(r.inverted_after == r.inverted_before);
  }
}

TEST_CASE("relax_quads: the last rounds square sheared quads, the worst corner never lower", "[quad]") {
  const embed::RefinableMesh square = flat_square();
  const quad::SurfaceProjection surface(square, std::vector<char>(square.num_faces(), 1));
  // The centre a third of a cell off: its four quads sheared (every corner
  // above the first rounds' 0.5, so only the last rounds move it).
  const Eigen::Vector3d off(0.5 + 0.3 * kSpacing, 0.5 + 0.2 * kSpacing, 0.0);
  const quad::QuadMesh sheared = grid_with_centre_at(off.x(), off.y());
  auto corners = [](const quad::QuadMesh& mesh) {
    std::vector<double> all;
    for (size_t q = 0; q < mesh.quads.size(); ++q)
      for (double j : quad::corner_scaled_jacobians(mesh, static_cast<int>(q))) all.push_back(j);
    return all;
  };
  const std::vector<double> before = corners(sheared);
  REQUIRE(*std::min_element(before.begin(), before.end()) > 0.5);
  std::vector<quad::Hold> hold(sheared.points.size(), quad::Hold::Pinned);
  const int centre = grid_index(2, 2);
  hold[centre] = quad::Hold::Free;

  SECTION("without them nothing moves") {
    quad::QuadMesh mesh = sheared;
    quad::RelaxationOptions options;
    options.smoothing_rounds = 0;
    REQUIRE(quad::relax_quads(mesh, surface, hold, options).moves == 0);
    REQUIRE(mesh.points == sheared.points);
  }
  SECTION("with them the centre goes back towards the grid's") {
    quad::QuadMesh mesh = sheared;
    const quad::RelaxationResult r = quad::relax_quads(mesh, surface, hold);
    REQUIRE(r.moves > 0);
    const std::vector<double> after = corners(mesh);
    auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
    REQUIRE(mean(after) > mean(before));
    REQUIRE(*std::min_element(after.begin(), after.end()) >= *std::min_element(before.begin(), before.end()));
    REQUIRE((mesh.points[centre] - Eigen::Vector3d(0.5, 0.5, 0)).norm() < 0.5 * (off - Eigen::Vector3d(0.5, 0.5, 0)).norm());
    REQUIRE(mesh.points[centre].z() == Approx(0).margin(1e-12));
  }
}

TEST_CASE("untangle_quads: a grid's inner block turned over unfolds, the boundary and a layout vertex stay", "[quad]") {
  const embed::RefinableMesh square = flat_square();
  const quad::SurfaceProjection surface(square, std::vector<char>(square.num_faces(), 1));
  // The 3 x 3 inner points mirrored in x = 0.5.
  const quad::QuadMesh grid = grid_with_centre_at(0.5, 0.5);
  quad::QuadMesh folded = grid;
  for (int j = 1; j < kCells; ++j)
    for (int i = 1; i < kCells; ++i) folded.points[grid_index(i, j)].x() = 1 - grid.points[grid_index(i, j)].x();
  const int before = inverted(folded);
  // The 4 inner cells turn over, the 4 middle cells of the bottom and top
  // rows twist; those of the left and right columns only stretch.
  REQUIRE(before == 8);
  std::vector<quad::Hold> hold(folded.points.size(), quad::Hold::Free);
  for (int j = 0; j <= kCells; ++j)
    for (int i = 0; i <= kCells; ++i)
      if (i == 0 || j == 0 || i == kCells || j == kCells) hold[grid_index(i, j)] = quad::Hold::Pinned;
  const int centre = grid_index(2, 2);
  hold[centre] = quad::Hold::Anchored;

  quad::QuadMesh mesh = folded;
  REQUIRE(quad::untangle_quads(mesh, surface, hold) == before);
  REQUIRE(inverted(mesh) == 0);
  for (size_t v = 0; v < mesh.points.size(); ++v) {
    INFO("point " << v);
    if (hold[v] != quad::Hold::Free) REQUIRE(mesh.points[v] == folded.points[v]);
    REQUIRE(mesh.points[v].z() == Approx(0).margin(1e-12));  // on the square
    REQUIRE(mesh.points[v].x() >= -1e-12);
    REQUIRE(mesh.points[v].x() <= 1 + 1e-12);
  }
  SECTION("a fold the held points force stays as it was") {
    // The right column pulled past the left one: no place of the free
    // points unfolds that.
    quad::QuadMesh forced = folded;
    for (int j = 1; j < kCells; ++j) forced.points[grid_index(kCells, j)].x() = -0.5;
    const std::vector<Eigen::Vector3d> held = forced.points;
    REQUIRE(quad::untangle_quads(forced, surface, hold) == 0);
    REQUIRE(forced.points == held);
  }
  SECTION("no regions left to try, nothing moves") {
    quad::QuadMesh budgetless = folded;
    quad::UntangleOptions options;
    options.max_regions = 0;
    REQUIRE(quad::untangle_quads(budgetless, surface, hold, options) == 0);
    REQUIRE(budgetless.points == folded.points);
  }
  SECTION("nothing inverted, nothing moves") {
    quad::QuadMesh regular = grid;
    REQUIRE(quad::untangle_quads(regular, surface, hold) == 0);
    REQUIRE(regular.points == grid.points);
  }
  SECTION("the relaxation does it after its rounds round poor quads (here none), and says so") {
    quad::QuadMesh relaxed = folded;
    quad::RelaxationOptions options;
    options.rounds = 0;
    const quad::RelaxationResult r = quad::relax_quads(relaxed, surface, hold, options);
    REQUIRE(r.inverted_before == before);
    REQUIRE(r.inverted_after == 0);
    REQUIRE(r.untangled == before);
  }
}

TEST_CASE("SurfaceProjection: the file's normals where it gives them, also on a refined mesh", "[quad]") {
  // The octahedron, refined. The file's normal at a corner leans from the
  // facet's normal towards that corner (unlike the facet's and the smooth
  // ones), except at face 0, whose normals face against it and are not used.
  embed::PolygonSoup soup = embed::shapes::octahedron_layout();
  auto facet_of = [&](int f) {
    const auto& c = soup.faces[f];
    return (soup.points[c[1]] - soup.points[c[0]]).cross(soup.points[c[2]] - soup.points[c[0]]).normalized();
  };
  for (int f = 0; f < static_cast<int>(soup.faces.size()); ++f)
    for (int v : soup.faces[f])
      soup.corner_normals.push_back((f == 0 ? -3.0 : 2.0) * (facet_of(f) + 0.5 * soup.points[v]));
  embed::RefinableMesh mesh(soup);
  for (int k = 0; k < 30; ++k) mesh.split_edge((k * 7) % mesh.num_edges(), 0.4);
  const quad::SurfaceProjection projection(mesh, std::vector<char>(mesh.num_faces(), 1));
  for (int f = 0; f < static_cast<int>(soup.faces.size()); ++f) {
    const auto& c = soup.faces[f];
    for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.6, 0.3, 0.1), Eigen::Vector3d(0.2, 0.2, 0.6)}) {
      INFO("face " << f << ", barycentric " << w.transpose());
      Eigen::Vector3d on = Eigen::Vector3d::Zero(), file = on;
      for (int k = 0; k < 3; ++k) {
        on += w[k] * soup.points[c[k]];
        file += w[k] * soup.corner_normals[3 * f + k].normalized();
      }
      const auto p = projection.project(on + 0.01 * facet_of(f));
      REQUIRE((p.position - on).norm() < 1e-12);
      REQUIRE(mesh.original_face(p.face) == f);
      if (f == 0)  // the refined mesh's own smooth normal, on the facet's side
        REQUIRE(p.normal.dot(facet_of(f)) > 0.5);
      else
        REQUIRE((p.normal - file.normalized()).norm() < 1e-12);
    }
  }
}
