// The distortion solver: injective at every step, never uphill, and at the
// isometry where one exists (energy 4 by definition of the energy).
#include "quad/tutte_map.hpp"
#include "embed/shapes.hpp"
#include "quad/distortion_solver.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

using namespace quad;

namespace {

/// A flat 8 x 8 grid disk whose boundary is pinned at `boundary` of where it
/// is, the interior free and started from the Tutte map onto that boundary.
/// With the identity, the only minimum is the identity, energy 4.
struct FlatGrid {
  DistortionProblem problem;
  std::vector<Eigen::Vector2d> start;
  std::vector<Eigen::Vector2d> truth;
};

FlatGrid flat_grid(const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& boundary) {
  const embed::PolygonSoup grid = embed::shapes::grid_disk(8, 8);
  const embed::RefinableMesh mesh(grid);
  FlatGrid g;
  std::vector<int> variable(mesh.num_vertices(), -1);
  std::vector<int> faces(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) faces[f] = f;
  // Boundary loop, counter-clockwise, for the Tutte start.
  std::vector<int> loop;
  int h0 = -1;
  for (int h = 0; h < mesh.num_halfedges(); ++h)
    if (mesh.is_boundary_halfedge(h)) h0 = embed::RefinableMesh::twin(h);
  for (int h = embed::RefinableMesh::twin(h0);;) {
    loop.push_back(mesh.from_vertex(h));
    h = mesh.next(h);
    if (h == embed::RefinableMesh::twin(h0)) break;
  }
  std::reverse(loop.begin(), loop.end());
  std::vector<Eigen::Vector2d> loop_uv;
  for (int v : loop) loop_uv.push_back(boundary(mesh.position(v).head<2>()));
  const quad::DiskMap start = quad::map_disk(mesh, faces, loop, loop_uv);
  REQUIRE(start.folded == 0);
  for (size_t i = start.num_boundary; i < start.vertices.size(); ++i) {
    variable[start.vertices[i]] = g.problem.num_variables++;
    g.start.push_back(start.uv[i]);
    g.truth.push_back(mesh.position(start.vertices[i]).head<2>());
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto v = mesh.face_vertices(f);
    std::array<Eigen::Vector3d, 3> rest;
    std::array<CornerSource, 3> corners;
    for (int k = 0; k < 3; ++k) {
      rest[k] = mesh.position(v[k]);
      corners[k].variable = variable[v[k]];
      if (variable[v[k]] < 0) corners[k].offset = boundary(mesh.position(v[k]).head<2>());
    }
    g.problem.rest.push_back(rest);
    g.problem.corners.push_back(corners);
  }
  return g;
}

/// The unit right triangle with corners (0, 0) and (1, 0) pinned and the
/// third free.
DistortionProblem unit_triangle_one_free_corner() {
  DistortionProblem p;
  p.rest = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}};
  CornerSource o, x_axis, free_corner{0};
  x_axis.offset = {1, 0};
  p.corners = {{o, x_axis, free_corner}};
  p.num_variables = 1;
  return p;
}

}  // namespace

namespace {

/// From a start away from the optimum (every interior vertex pushed by a
/// smooth swirl), the solver comes back to the grid itself, energy 4.
void require_return_to_identity(const FlatGrid& g, const DistortionSettings& settings) {
  std::vector<Eigen::Vector2d> start = g.start;
  for (auto& x : start) x += 0.3 * Eigen::Vector2d(std::sin(x.y()), std::cos(x.x()) - 1) * std::sin(x.x() / 8 * M_PI);
  REQUIRE(count_inverted(g.problem, start) == 0);
  const DistortionResult r = minimize_distortion(g.problem, start, settings);
  REQUIRE(r.converged);
  REQUIRE(r.energy.back() == Approx(4).epsilon(1e-7));
  for (size_t i = 0; i < r.x.size(); ++i) REQUIRE((r.x[i] - g.truth[i]).norm() < 1e-4);
}

}  // namespace

TEST_CASE("minimize_distortion: a flat grid returns to the identity", "[quad][solver]") {
  const FlatGrid g = flat_grid([](const Eigen::Vector2d& p) { return p; });
  for (const auto& [c, p] : {std::pair{0.0, 0.0}, {0.9, 0.5}, {1.0, 0.0}}) {
    INFO("conformal " << c << " plane area " << p);
    DistortionSettings settings;
    settings.conformal_weight = c;
    settings.plane_area_weight = p;
    require_return_to_identity(g, settings);
  }
}

TEST_CASE("minimize_distortion: isometric weights keep the flat grid's identity", "[quad][solver]") {
  // Uneven extra weights (as near a layout's corners) must not move the
  // optimum of an isometric problem: the symmetric Dirichlet energy they add
  // is least at the isometry too.
  FlatGrid g = flat_grid([](const Eigen::Vector2d& p) { return p; });
  g.problem.isometric_weight.resize(g.problem.rest.size());
  for (size_t t = 0; t < g.problem.rest.size(); ++t) {
    const Eigen::Vector3d centroid = (g.problem.rest[t][0] + g.problem.rest[t][1] + g.problem.rest[t][2]) / 3;
    g.problem.isometric_weight[t] = 10 * std::exp(-centroid.head<2>().squaredNorm());
  }
  DistortionSettings settings;
  settings.conformal_weight = 0.9;
  settings.plane_area_weight = 0.5;
  require_return_to_identity(g, settings);
}

TEST_CASE("distortion_energy: an isometric weight adds the symmetric Dirichlet energy", "[quad][solver]") {
  // Two equal rest triangles, all corners pinned: one placed isometrically,
  // one stretched twice along x (MIPS 2 |J|^2 / det = 5, symmetric Dirichlet
  // |J|^2 (1 + 1/det^2) = 6.25).
  DistortionProblem p;
  const std::array<Eigen::Vector3d, 3> rest{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                            Eigen::Vector3d(0, 1, 0)};
  p.rest = {rest, rest};
  auto pinned = [](double x, double y) {
    CornerSource c;
    c.offset = {x, y};
    return c;
  };
  p.corners = {{pinned(0, 0), pinned(1, 0), pinned(0, 1)}, {pinned(5, 0), pinned(7, 0), pinned(5, 1)}};
  DistortionSettings mips;
  mips.conformal_weight = 1;
  REQUIRE(distortion_energy(p, {}, mips) == Approx((4 + 5) / 2.0));
  // Weight 3 on the stretched one: (5 + 3 * 6.25) / 4 there, counted 4 times.
  p.isometric_weight = {0, 3};
  REQUIRE(distortion_energy(p, {}, mips) == Approx((4 + 4 * (5 + 3 * 6.25) / 4) / 5));
  p.isometric_weight = {1};
  REQUIRE_THROWS_AS(distortion_energy(p, {}, mips), std::invalid_argument);
}

TEST_CASE("minimize_distortion: every step is injective and lowers the energy", "[quad][solver]") {
  // The boundary bent into a trapezoid, squeezed on one side: no isometry,
  // and the Tutte start (affine on each row, not overall) is not optimal.
  const FlatGrid g = flat_grid([](const Eigen::Vector2d& p) { return Eigen::Vector2d(p.x(), p.y() * (0.4 + 0.1 * p.x())); });
  DistortionSettings settings;
  settings.conformal_weight = 0.9;
  settings.plane_area_weight = 0.5;
  int steps = 0;
  double previous = distortion_energy(g.problem, g.start, settings);
  settings.progress = [&](int, double energy, const std::vector<Eigen::Vector2d>& x) {
    ++steps;
    REQUIRE(count_inverted(g.problem, x) == 0);
    REQUIRE(energy <= previous);
    REQUIRE(energy == Approx(distortion_energy(g.problem, x, settings)));
    previous = energy;
  };
  const DistortionResult r = minimize_distortion(g.problem, g.start, settings);
  REQUIRE(steps > 0);
  REQUIRE(r.energy.back() < r.energy.front());
  REQUIRE(r.energy.back() > 4);
}

TEST_CASE("minimize_distortion: copies related by a quarter turn", "[quad][solver]") {
  // Two unit right triangles sharing the edge (1,0)-(0,1). The second sees
  // its corners through a quarter turn plus a shift, as a seamless chart
  // across a layout edge would; the isometry exists, so the energy ends at 4.
  DistortionProblem p;
  p.rest = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)},
            {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(0, 1, 0)}};
  const Eigen::Vector2d shift(5, 2);
  CornerSource pinned;  // (0, 0)
  const Eigen::Matrix2d turn = (Eigen::Matrix2d() << 0, -1, 1, 0).finished();  // a quarter turn
  CornerSource a{0}, b{1};
  CornerSource a_turned{0, turn, shift}, b_turned{1, turn, shift}, c_turned{2, turn, shift};
  p.corners = {{pinned, a, b}, {a_turned, c_turned, b_turned}};
  p.num_variables = 3;
  const std::vector<Eigen::Vector2d> start = {{1.3, 0.1}, {0.2, 0.8}, {1.1, 0.9}};
  REQUIRE(count_inverted(p, start) == 0);
  const DistortionResult r = minimize_distortion(p, start);
  REQUIRE(r.energy.back() == Approx(4).epsilon(1e-9));
  // Corner c of the second triangle sits at (1, 1) relative to the first: |a - b| = sqrt 2, |c - a| = 1.
  REQUIRE((r.x[0] - r.x[1]).norm() == Approx(std::sqrt(2.0)).epsilon(1e-6));
  REQUIRE((r.x[2] - r.x[0]).norm() == Approx(1).epsilon(1e-6));
  REQUIRE(r.x[0].norm() == Approx(1).epsilon(1e-6));
}

TEST_CASE("minimize_distortion: copies related by a rotation of 60 degrees", "[quad][solver]") {
  // Two equilateral triangles sharing an edge, the second seen through a
  // rotation by 60 degrees plus a shift (as polygon charts of a triangle
  // layout are glued); the isometry exists, so the energy ends at 4.
  DistortionProblem p;
  const double h = std::sqrt(3.0) / 2;
  p.rest = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.5, h, 0)},
            {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1.5, h, 0), Eigen::Vector3d(0.5, h, 0)}};
  const Eigen::Matrix2d turn = Eigen::Rotation2Dd(M_PI / 3).toRotationMatrix();
  const Eigen::Vector2d shift(-3, 7);
  CornerSource pinned, a{0}, b{1};
  CornerSource a_turned{0, turn, shift}, b_turned{1, turn, shift}, c_turned{2, turn, shift};
  p.corners = {{pinned, a, b}, {a_turned, c_turned, b_turned}};
  p.num_variables = 3;
  const std::vector<Eigen::Vector2d> start = {{1.2, 0.1}, {0.4, 0.7}, {1.3, 1.0}};
  REQUIRE(count_inverted(p, start) == 0);
  const DistortionResult r = minimize_distortion(p, start);
  REQUIRE(r.energy.back() == Approx(4).epsilon(1e-9));
  // In the first chart: |a| = |b| = |a - b| = 1, and the far corner c seen
  // through the rotation is at distance 1 from both a and b.
  REQUIRE(r.x[0].norm() == Approx(1).epsilon(1e-6));
  REQUIRE(r.x[1].norm() == Approx(1).epsilon(1e-6));
  REQUIRE((r.x[0] - r.x[1]).norm() == Approx(1).epsilon(1e-6));
  const Eigen::Vector2d a2 = turn * r.x[0] + shift, b2 = turn * r.x[1] + shift, c2 = turn * r.x[2] + shift;
  REQUIRE((c2 - a2).norm() == Approx(1).epsilon(1e-6));
  REQUIRE((c2 - b2).norm() == Approx(1).epsilon(1e-6));
}

TEST_CASE("minimize_distortion: a plane metric measures the map after it", "[quad][solver]") {
  // One right triangle, two corners pinned. With the shear L = [1 1; 0 1]
  // as plane metric the energy is that of L J, whose isometry puts the free
  // corner at L^-1 (0, 1) = (-1, 1) given the pinned corner L^-1 (1, 0) = (1, 0).
  DistortionProblem p = unit_triangle_one_free_corner();
  p.plane_metric = {PlaneMetric{(Eigen::Matrix2d() << 1, 1, 0, 1).finished()}};
  const DistortionResult r = minimize_distortion(p, {{0.3, 0.4}});
  REQUIRE(r.energy.back() == Approx(4).epsilon(1e-9));
  REQUIRE((r.x[0] - Eigen::Vector2d(-1, 1)).norm() < 1e-6);
  // Without the metric the same start goes to the identity.
  p.plane_metric.clear();
  const DistortionResult plain = minimize_distortion(p, {{0.3, 0.4}});
  REQUIRE((plain.x[0] - Eigen::Vector2d(0, 1)).norm() < 1e-6);
  // A metric that reverses orientation is refused.
  p.plane_metric = {PlaneMetric{Eigen::Vector2d(-1, 1).asDiagonal()}};
  REQUIRE_THROWS_AS(minimize_distortion(p, {{0.3, 0.4}}), std::invalid_argument);
}

TEST_CASE("minimize_distortion: a plane metric that moves with the triangle", "[quad][solver]") {
  // The metric grows along x and shears along y with the centroid: the
  // solver's gradient must include that motion, or it stops where a small
  // move of the free corner still lowers the energy.
  DistortionProblem p = unit_triangle_one_free_corner();
  PlaneMetric metric;
  metric.origin = {0.4, 0.3};
  metric.slope = {(Eigen::Matrix2d() << 0.8, 0, 0, 0.3).finished(), (Eigen::Matrix2d() << 0, 0.5, 0, 0).finished()};
  p.plane_metric = {metric};
  DistortionSettings settings;
  settings.relative_tolerance = 1e-14;
  const DistortionResult r = minimize_distortion(p, {{0.2, 0.9}}, settings);
  for (size_t i = 1; i < r.energy.size(); ++i) REQUIRE(r.energy[i] <= r.energy[i - 1]);
  const double best = distortion_energy(p, r.x);
  REQUIRE(best == Approx(r.energy.back()));
  for (const Eigen::Vector2d& step : {Eigen::Vector2d(1e-4, 0), Eigen::Vector2d(-1e-4, 0), Eigen::Vector2d(0, 1e-4),
                                     Eigen::Vector2d(0, -1e-4)})
    REQUIRE(distortion_energy(p, {r.x[0] + step}) >= best - 1e-12);
  // Held still at the start's metric, the optimum is elsewhere.
  PlaneMetric still = metric;
  still.slope = {Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
  p.plane_metric = {still};
  const DistortionResult frozen = minimize_distortion(p, {{0.2, 0.9}}, settings);
  REQUIRE((frozen.x[0] - r.x[0]).norm() > 1e-2);
}

TEST_CASE("minimize_distortion: refuses an inverted start", "[quad][solver]") {
  DistortionProblem p;
  p.rest = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}};
  CornerSource o, b{0}, c;
  c.offset = {0, 1};
  p.corners = {{o, b, c}};
  p.num_variables = 1;
  REQUIRE(count_inverted(p, {{-1, 0}}) == 1);
  REQUIRE_THROWS_AS(minimize_distortion(p, {{-1, 0}}), std::invalid_argument);
  REQUIRE(std::isinf(distortion_energy(p, {{-1, 0}})));
}

TEST_CASE("DistortionSolver: one solver for many problems of one shape", "[quad][solver]") {
  // The flat grid under a plane metric that changes from call to call (as
  // an inter-surface map's rounds change theirs): each call must give what
  // a fresh minimize_distortion gives, although the solver keeps its
  // sparsity and factorization analysis from the first.
  FlatGrid g = flat_grid([](const Eigen::Vector2d& p) { return p; });
  DistortionSolver solver(g.problem);
  DistortionSettings settings;
  settings.max_iterations = 3;
  std::vector<Eigen::Vector2d> x = g.start;
  for (auto& p : x) p += 0.3 * Eigen::Vector2d(std::sin(p.y()), std::cos(p.x()) - 1) * std::sin(p.x() / 8 * M_PI);
  for (int call = 0; call < 4; ++call) {
    const double shear = 0.1 * call;
    g.problem.plane_metric.assign(g.problem.rest.size(), PlaneMetric{(Eigen::Matrix2d() << 1, shear, 0, 1).finished()});
    const DistortionResult fresh = minimize_distortion(g.problem, x, settings);
    const DistortionResult reused = solver.minimize(g.problem, x, settings);
    REQUIRE(reused.energy == fresh.energy);
    REQUIRE(reused.x == fresh.x);
    REQUIRE(reused.energy.back() < reused.energy.front());
    x = reused.x;
  }
  // A problem whose triangles use other variables is refused.
  DistortionProblem other = g.problem;
  auto free_corner = std::find_if(other.corners.begin(), other.corners.end(), [](const auto& c) { return c[0].variable >= 0; });
  REQUIRE(free_corner != other.corners.end());
  (*free_corner)[0].variable = ((*free_corner)[0].variable + 1) % other.num_variables;
  REQUIRE_THROWS_AS(solver.minimize(other, x, settings), std::invalid_argument);
}
