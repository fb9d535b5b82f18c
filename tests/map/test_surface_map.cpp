// libmap: the inter-surface map checked against geometry the test knows:
// the identity, an affine stretch, areas, landmarks and round trips.
#include "embed/errors.hpp"
#include "embed/greedy.hpp"
#include "embed/layout.hpp"
#include "embed/shapes.hpp"
#include "quad/smoothing.hpp"
#include "map/surface_map.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

using namespace embed;
using namespace embed::testing;
using quad::smooth_paths;

namespace {

struct Model {
  RefinableMesh mesh;
  std::unique_ptr<Embedding> embedding;
  PathNetwork network;
};

Model embed_model(const PolygonSoup& soup, const LayoutMesh& layout, const std::vector<int>& landmarks,
                  bool smooth = true) {
  Model m;
  m.mesh = RefinableMesh(soup);
  m.embedding = std::make_unique<Embedding>(layout, m.mesh, landmarks);
  REQUIRE(embed_greedy(*m.embedding, {GreedyAlgorithm::Praun}).complete);
  m.network = make_path_network(*m.embedding);
  if (smooth) smooth_paths(m.network);
  return m;
}

double total_area(const RefinableMesh& mesh) {
  double a = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) a += 0.5 * mesh.face_area_normal(f).norm();
  return a;
}

/// Sum of the areas of the image triangles: with no flips, equal to the
/// target's area exactly when the images cover it once.
double image_area(const RefinableMesh& source, const map::VertexMap& m, const RefinableMesh& target) {
  double a = 0;
  for (int f = 0; f < source.num_faces(); ++f) {
    const auto v = source.face_vertices(f);
    const Eigen::Vector3d p0 = map::position(target, m.image[v[0]]), p1 = map::position(target, m.image[v[1]]),
                          p2 = map::position(target, m.image[v[2]]);
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

/// A point of A through A -> B and back: the B face's vertices' images on A,
/// interpolated with the barycentric coordinates.
Eigen::Vector3d round_trip(const map::CrossParameterization& m, const RefinableMesh& a, const RefinableMesh& b, int v) {
  const map::SurfacePoint& p = m.a_to_b.image[v];
  const auto fv = b.face_vertices(p.face);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) x += p.barycentric[k] * map::position(a, m.b_to_a.image[fv[k]]);
  return x;
}

/// The identity map of a mesh onto itself.
map::VertexMap identity_map(const RefinableMesh& mesh, const map::SurfaceLocator& locator) {
  map::VertexMap identity;
  for (int v = 0; v < mesh.num_vertices(); ++v) identity.image.push_back(locator.locate(mesh.position(v)));
  return identity;
}

/// Triangles whose images turn against a sphere centred at the origin: its
/// own normal, not the library's judgement.
int reversed_on_sphere(const RefinableMesh& sphere, const map::VertexMap& m) {
  int count = 0;
  for (int f = 0; f < sphere.num_faces(); ++f) {
    const auto v = sphere.face_vertices(f);
    const Eigen::Vector3d p0 = map::position(sphere, m.image[v[0]]), p1 = map::position(sphere, m.image[v[1]]),
                          p2 = map::position(sphere, m.image[v[2]]);
    count += !((p1 - p0).cross(p2 - p0).dot(p0 + p1 + p2) > 0);
  }
  return count;
}

/// The overlay checked against both surfaces: areas, points on the
/// surfaces, and orientation of every face on both.
void check_overlay(const map::Overlay& overlay, const RefinableMesh& a, const RefinableMesh& b) {
  REQUIRE(!overlay.faces.empty());
  REQUIRE(overlay.on_a.size() == overlay.on_b.size());
  double area_a = 0, area_b = 0;
  int against = 0;
  const map::SurfaceLocator on_a(a), on_b(b);
  for (const auto& face : overlay.faces) {
    REQUIRE(face.size() >= 3);
    Eigen::Vector3d na = Eigen::Vector3d::Zero(), nb = Eigen::Vector3d::Zero();
    for (size_t i = 1; i + 1 < face.size(); ++i) {
      na += (overlay.on_a[face[i]] - overlay.on_a[face[0]]).cross(overlay.on_a[face[i + 1]] - overlay.on_a[face[0]]);
      nb += (overlay.on_b[face[i]] - overlay.on_b[face[0]]).cross(overlay.on_b[face[i + 1]] - overlay.on_b[face[0]]);
    }
    area_a += 0.5 * na.norm();
    area_b += 0.5 * nb.norm();
    // Each piece lies in one triangle of each surface: its normal is that
    // triangle's, so a piece against it would be a fold.
    const auto pa = on_a.locate(overlay.on_a[face[0]]), pb = on_b.locate(overlay.on_b[face[0]]);
    if (na.norm() > 1e-14 && na.dot(a.face_area_normal(pa.face)) < 0) ++against;
    if (nb.norm() > 1e-14 && nb.dot(b.face_area_normal(pb.face)) < 0) ++against;
  }
  REQUIRE(against == 0);
  REQUIRE(area_a == Approx(total_area(a)).epsilon(1e-9));
  REQUIRE(area_b == Approx(total_area(b)).epsilon(1e-9));
  for (size_t v = 0; v < overlay.on_a.size(); ++v) {
    REQUIRE((map::position(a, on_a.locate(overlay.on_a[v])) - overlay.on_a[v]).norm() < 1e-9);
    REQUIRE((map::position(b, on_b.locate(overlay.on_b[v])) - overlay.on_b[v]).norm() < 1e-9);
  }
}

}  // namespace

TEST_CASE("cross_parameterize: a mesh onto itself is close to the identity", "[map]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const PolygonSoup cube = shapes::cube_layout();
  const LayoutMesh layout = make_layout_mesh(cube);
  const auto landmarks = nearest_vertices(sphere, cube);
  const Model a = embed_model(sphere, layout, landmarks), b = embed_model(sphere, layout, landmarks);
  map::MapSettings without_optimization;
  without_optimization.max_rounds = 0;
  SECTION("the two charts alone: the identity") {
    const auto m = map::cross_parameterize(a.network, a.mesh, b.network, b.mesh, without_optimization);
    for (int v = 0; v < a.mesh.num_vertices(); ++v) {
      REQUIRE((map::position(b.mesh, m.a_to_b.image[v]) - a.mesh.position(v)).norm() < 1e-9);
      REQUIRE((map::position(a.mesh, m.b_to_a.image[v]) - b.mesh.position(v)).norm() < 1e-9);
    }
    REQUIRE(m.distortion_a_to_b.max_conformal_ratio == Approx(1).margin(1e-6));
    REQUIRE(m.distortion_a_to_b.max_area_ratio == Approx(1).margin(1e-6));
  }
  SECTION("with the optimization: the exact identity is the map kept") {
    // Both candidates are free of flips; the optimized one drifts from the
    // identity (up to 0.0135 measured: the conformal energy barely changes as
    // vertices slide, and B's metric is read smoothed), so the Tutte charts'
    // identity, conformal exactly, must win.
    const auto m = map::cross_parameterize(a.network, a.mesh, b.network, b.mesh);
    INFO("energy " << m.energy_start << " -> " << m.energy_final << " in " << m.rounds << " rounds");
    REQUIRE(m.energy_final <= m.energy_start);
    REQUIRE(m.energy_start < 4.01);  // 4: a similarity everywhere
    REQUIRE_FALSE(m.optimized);
    for (int v = 0; v < a.mesh.num_vertices(); ++v)
      REQUIRE((map::position(b.mesh, m.a_to_b.image[v]) - a.mesh.position(v)).norm() < 1e-9);
    REQUIRE(m.distortion_a_to_b.flipped_count == 0);
    REQUIRE(m.distortion_a_to_b.max_conformal_ratio == Approx(1).margin(1e-6));
  }
}

TEST_CASE("cross_parameterize: a sphere onto its affine stretch", "[map]") {
  const PolygonSoup sphere = shapes::icosphere(10);
  PolygonSoup stretched = sphere;
  const Eigen::Vector3d scale(1.4, 1.0, 0.7);
  for (auto& p : stretched.points) p = p.cwiseProduct(scale);
  const PolygonSoup cube = shapes::cube_layout();
  const LayoutMesh layout = make_layout_mesh(cube);
  const auto landmarks = nearest_vertices(sphere, cube);  // the same vertices on both
  const Model a = embed_model(sphere, layout, landmarks), b = embed_model(stretched, layout, landmarks);
  map::MapSettings settings;
  settings.overlay = true;
  const auto m = map::cross_parameterize(a.network, a.mesh, b.network, b.mesh, settings);

  SECTION("bijective") {
    REQUIRE(m.flipped_before_untangling == 0);  // the charts' map itself
    REQUIRE(m.distortion_a_to_b.flipped_count == 0);
    REQUIRE(m.distortion_b_to_a.flipped_count == 0);
    // The images tile the other surface once (up to the chords' shortfall).
    REQUIRE(image_area(a.mesh, m.a_to_b, b.mesh) == Approx(total_area(b.mesh)).epsilon(0.01));
    REQUIRE(image_area(b.mesh, m.b_to_a, a.mesh) == Approx(total_area(a.mesh)).epsilon(0.01));
  }
  SECTION("the overlay is exact") { check_overlay(m.overlay, a.mesh, b.mesh); }
  SECTION("landmarks go to landmarks") {
    for (size_t i = 0; i < landmarks.size(); ++i)
      REQUIRE((map::position(b.mesh, m.a_to_b.image[landmarks[i]]) - b.mesh.position(landmarks[i])).norm() < 1e-12);
  }
  SECTION("close to the affine map") {
    // Shortest and smoothed paths are not affine-invariant, and the map is
    // optimized for conformality, which the affine map x -> scale * x is
    // not; the map stays close to it.
    double worst = 0, sum = 0;
    for (int v = 0; v < a.mesh.num_vertices(); ++v) {
      const double d = (map::position(b.mesh, m.a_to_b.image[v]) - a.mesh.position(v).cwiseProduct(scale)).norm();
      worst = std::max(worst, d);
      sum += d;
    }
    const double diagonal = 2 * scale.norm();
    INFO("max " << worst / diagonal << " mean " << sum / a.mesh.num_vertices() / diagonal);
    // Measured: max 7.2%, mean 3.9% of the diagonal (Tutte maps onto
    // squares before this map optimization: 4.7% and 2.3%).
    REQUIRE(worst < 0.09 * diagonal);
    REQUIRE(sum / a.mesh.num_vertices() < 0.05 * diagonal);
  }
  SECTION("A -> B -> A comes back") {
    double worst = 0;
    for (int v = 0; v < a.mesh.num_vertices(); ++v)
      worst = std::max(worst, (round_trip(m, a.mesh, b.mesh, v) - a.mesh.position(v)).norm());
    // Within the size of a triangle of the finer mesh (edge length ~0.1).
    REQUIRE(worst < 0.05);
  }
}

TEST_CASE("cross_parameterize: a sphere onto a bumpy sphere, optimized and overlaid", "[map]") {
  const PolygonSoup sphere = shapes::icosphere(10);
  PolygonSoup bumpy = sphere;
  for (auto& p : bumpy.points) p *= 1 + 0.25 * std::sin(3 * p.x()) * std::sin(2 * p.y() + 1) * std::cos(3 * p.z());
  const PolygonSoup tetrahedron = shapes::tetrahedron_layout();
  const LayoutMesh layout = make_layout_mesh(tetrahedron);
  const auto landmarks = nearest_vertices(sphere, tetrahedron);
  const Model a = embed_model(sphere, layout, landmarks), b = embed_model(bumpy, layout, landmarks);
  map::MapSettings settings;
  settings.overlay = true;
  const auto m = map::cross_parameterize(a.network, a.mesh, b.network, b.mesh, settings);
  REQUIRE(m.flipped_before_untangling == 0);  // the charts' map itself
  REQUIRE(m.distortion_a_to_b.flipped_count == 0);
  REQUIRE(m.distortion_b_to_a.flipped_count == 0);
  // The optimization never ends above its start, and here it has work to do.
  REQUIRE(m.energy_final <= m.energy_start);
  REQUIRE(m.rounds >= 1);
  REQUIRE(m.energy_final < m.energy_start);
  // The optimized map is the one kept (and overlaid) here, so it did not
  // stop behind the Tutte charts' map.
  REQUIRE(m.optimized);
  REQUIRE(!m.optimization_stopped);
  // Its vertex maps relaxed, they still tile the other surface once.
  for (const auto* r : {&m.relaxation_a_to_b, &m.relaxation_b_to_a}) {
    REQUIRE(r->moves > 0);
    REQUIRE(r->energy_after < r->energy_before);
  }
  REQUIRE(image_area(a.mesh, m.a_to_b, b.mesh) == Approx(total_area(b.mesh)).epsilon(0.01));
  REQUIRE(image_area(b.mesh, m.b_to_a, a.mesh) == Approx(total_area(a.mesh)).epsilon(0.01));
  check_overlay(m.overlay, a.mesh, b.mesh);
  // Landmarks are overlay vertices on both surfaces at once.
  for (int l : landmarks) {
    bool found = false;
    for (size_t v = 0; v < m.overlay.on_a.size() && !found; ++v)
      found = (m.overlay.on_a[v] - a.mesh.position(l)).norm() < 1e-9 &&
              (m.overlay.on_b[v] - b.mesh.position(l)).norm() < 1e-9;
    REQUIRE(found);
  }
}

TEST_CASE("untangle_vertex_map: an image pushed past its neighbour is brought back", "[map]") {
  const RefinableMesh sphere(shapes::icosphere(8));
  const map::SurfaceLocator locator(sphere);
  map::VertexMap identity = identity_map(sphere, locator);
  auto reversed = [&](const map::VertexMap& m) { return reversed_on_sphere(sphere, m); };
  REQUIRE(reversed(identity) == 0);
  // Vertex 0's image half an edge beyond its neighbour w.
  const int w = sphere.to_vertex(sphere.out_halfedge(0));
  map::VertexMap tangled = identity;
  tangled.image[0] = locator.locate(sphere.position(w) + 0.5 * (sphere.position(w) - sphere.position(0)));
  const int tangled_count = reversed(tangled);
  REQUIRE(tangled_count > 0);
  REQUIRE(map::measure_distortion(sphere, tangled, sphere).flipped_count == tangled_count);

  SECTION("free: no triangle stays reversed") {
    const double worst_before = map::measure_distortion(sphere, tangled, sphere).max_conformal_ratio;
    const int moves = map::untangle_vertex_map(sphere, tangled, sphere, locator, {}, 10);
    REQUIRE(moves >= 1);
    REQUIRE(reversed(tangled) == 0);
    REQUIRE(map::measure_distortion(sphere, tangled, sphere).flipped_count == 0);
    REQUIRE(map::measure_distortion(sphere, tangled, sphere).max_conformal_ratio <= std::max(10.0, worst_before));
  }
  SECTION("a fixed vertex keeps its image, and nothing gets worse") {
    const map::SurfacePoint kept = tangled.image[0];
    map::untangle_vertex_map(sphere, tangled, sphere, locator, {0}, 10);
    REQUIRE(tangled.image[0].face == kept.face);
    REQUIRE(tangled.image[0].barycentric == kept.barycentric);
    REQUIRE(reversed(tangled) <= tangled_count);
  }
  SECTION("an untangled map is left as it is") {
    REQUIRE(map::untangle_vertex_map(sphere, identity, sphere, locator, {}, 10) == 0);
    for (int v = 0; v < sphere.num_vertices(); ++v)
      REQUIRE((map::position(sphere, identity.image[v]) - sphere.position(v)).norm() < 1e-12);
  }
}

TEST_CASE("relax_vertex_map: a jittered identity relaxes back towards the identity", "[map]") {
  const RefinableMesh sphere(shapes::icosphere(8));
  const map::SurfaceLocator locator(sphere);
  map::VertexMap identity = identity_map(sphere, locator);
  // Every image moved in its tangent plane by a fifth of an edge in a
  // direction of its own (deterministic), which flips nothing: the identity
  // is the exact minimum of the energy (every triangle maps isometrically),
  // so the relaxation must head back to it.
  const double edge = (sphere.position(sphere.to_vertex(sphere.out_halfedge(0))) - sphere.position(0)).norm();
  map::VertexMap jittered = identity;
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    const Eigen::Vector3d n = sphere.position(v).normalized(), t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const double angle = 2.399963 * v;  // the golden angle: directions spread round
    jittered.image[v] =
        locator.locate(sphere.position(v) + 0.2 * edge * (std::cos(angle) * t1 + std::sin(angle) * t2));
  }
  auto distance_to_identity = [&](const map::VertexMap& m) {
    double sum = 0;
    for (int v = 0; v < sphere.num_vertices(); ++v) sum += (map::position(sphere, m.image[v]) - sphere.position(v)).norm();
    return sum / sphere.num_vertices();
  };
  auto reversed = [&](const map::VertexMap& m) { return reversed_on_sphere(sphere, m); };
  REQUIRE(reversed(jittered) == 0);
  const double jitter = distance_to_identity(jittered);
  // Compared with a relative 1e-12: measure_distortion divides by the map's
  // overall scale, so even a triangle that did not move drifts by round-off.
  const double worst_before = map::measure_distortion(sphere, jittered, sphere).max_conformal_ratio;
  const std::vector<int> fixed = {0, 5, 17, 40, 71};
  // Every triangle's least energy.
  const double isometric = std::pow(2 + 2 * map::VertexMapRelaxSettings{}.area_weight, 2);

  SECTION("the energy falls and the images come back, the fixed ones staying") {
    const map::VertexMap start = jittered;
    const map::VertexMapRelaxation r = map::relax_vertex_map(sphere, jittered, sphere, locator, fixed);
    INFO("energy " << r.energy_before << " -> " << r.energy_after << " in " << r.sweeps << " sweeps; distance "
                   << jitter << " -> " << distance_to_identity(jittered));
    REQUIRE(r.moves > 0);
    REQUIRE(r.energy_after < r.energy_before);
    // Most of the excess over the isometric energy goes.
    REQUIRE(r.energy_after >= isometric - 1e-9);
    REQUIRE(r.energy_after - isometric < 0.1 * (r.energy_before - isometric));
    REQUIRE(distance_to_identity(jittered) < jitter);
    REQUIRE(reversed(jittered) == 0);
    REQUIRE(map::measure_distortion(sphere, jittered, sphere).max_conformal_ratio <= worst_before * (1 + 1e-12));
    for (int v : fixed) {
      REQUIRE(jittered.image[v].face == start.image[v].face);
      REQUIRE(jittered.image[v].barycentric == start.image[v].barycentric);
    }
    REQUIRE(r.max_shift > 0);
  }
  SECTION("Newton's steps go below what the sweeps alone reach") {
    const map::VertexMap start = jittered;
    map::VertexMap swept = jittered;
    map::VertexMapRelaxSettings sweeps_only;
    sweeps_only.newton_steps = 0;
    const map::VertexMapRelaxation s = map::relax_vertex_map(sphere, swept, sphere, locator, fixed, sweeps_only);
    REQUIRE(s.newton_steps == 0);
    // Newton alone (it holds the worst triangles, which the sweeps settle),
    // then both (the default).
    map::VertexMap stepped = jittered;
    map::VertexMapRelaxSettings newton_only;
    newton_only.max_sweeps = 0;
    const map::VertexMapRelaxation n = map::relax_vertex_map(sphere, stepped, sphere, locator, fixed, newton_only);
    const map::VertexMapRelaxation both = map::relax_vertex_map(sphere, jittered, sphere, locator, fixed);
    INFO("excess over the isometric energy: " << s.energy_before - isometric << " -> sweeps " << s.energy_after - isometric
                                              << ", Newton " << n.energy_after - isometric << ", both "
                                              << both.energy_after - isometric);
    REQUIRE(n.sweeps == 0);
    REQUIRE(n.newton_steps > 0);
    REQUIRE(n.energy_after < n.energy_before);
    for (const map::VertexMap* m : {&stepped, &jittered}) {
      REQUIRE(reversed(*m) == 0);
      REQUIRE(map::measure_distortion(sphere, *m, sphere).max_conformal_ratio <= worst_before * (1 + 1e-12));
      for (int v : fixed) {
        REQUIRE(m->image[v].face == start.image[v].face);
        REQUIRE(m->image[v].barycentric == start.image[v].barycentric);
      }
    }
    // The sweeps leave a smooth slide of the images, which Newton's steps
    // on all of them together take out.
    REQUIRE(both.newton_steps > 0);
    REQUIRE(both.energy_after >= isometric - 1e-9);
    REQUIRE(both.energy_after - isometric < 0.5 * (s.energy_after - isometric));
  }
  SECTION("the identity itself is left as it is") {
    const map::VertexMapRelaxation r = map::relax_vertex_map(sphere, identity, sphere, locator, fixed);
    REQUIRE(r.moves == 0);
    REQUIRE(r.energy_before == Approx(isometric).epsilon(1e-9));
    REQUIRE(distance_to_identity(identity) < 1e-12);
  }
}

TEST_CASE("check_compatible: different layouts and incomplete embeddings are refused", "[map]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const LayoutMesh cube = make_layout_mesh(shapes::cube_layout());
  const LayoutMesh tet = make_layout_mesh(shapes::tetrahedron_layout());
  const Model a = embed_model(sphere, cube, nearest_vertices(sphere, shapes::cube_layout()));
  const Model b = embed_model(sphere, tet, nearest_vertices(sphere, shapes::tetrahedron_layout()));
  auto problems = map::check_compatible(a.network, b.network);
  REQUIRE(!problems.empty());
  REQUIRE(problems.front().find("layouts differ") != std::string::npos);
  REQUIRE_THROWS_AS(map::cross_parameterize(a.network, a.mesh, b.network, b.mesh), InputError);

  PathNetwork incomplete = a.network;
  incomplete.paths[3].clear();
  problems = map::check_compatible(a.network, incomplete);
  REQUIRE(problems == std::vector<std::string>{"the embedding on B is incomplete"});
}

TEST_CASE("check_compatible: the same paths on a mirrored mesh have the wrong cyclic order", "[map]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const PolygonSoup cube = shapes::cube_layout();
  const LayoutMesh layout = make_layout_mesh(cube);
  const Model a = embed_model(sphere, layout, nearest_vertices(sphere, cube), false);
  // The refined mesh with every face reversed: the same vertices and edges,
  // so the paths are still chains of edges, but every rotation is reversed.
  PolygonSoup mirrored;
  for (int v = 0; v < a.network.mesh.num_vertices(); ++v) mirrored.points.push_back(a.network.mesh.position(v));
  for (int f = 0; f < a.network.mesh.num_faces(); ++f) {
    const auto fv = a.network.mesh.face_vertices(f);
    mirrored.faces.push_back({fv[0], fv[2], fv[1]});
  }
  PathNetwork b = a.network;
  b.mesh = RefinableMesh(mirrored);
  const auto problems = map::check_compatible(a.network, b);
  REQUIRE(problems.size() == 8);  // every cube corner
  for (const auto& p : problems) REQUIRE(p.find("on B") != std::string::npos);
  REQUIRE(problems.front().find("cyclic order") != std::string::npos);
}

TEST_CASE("map file: round trip and refusals", "[map]") {
  const PolygonSoup sphere = shapes::icosphere(6);
  const PolygonSoup cube = shapes::cube_layout();
  const LayoutMesh layout = make_layout_mesh(cube);
  const auto landmarks = nearest_vertices(sphere, cube);
  const Model a = embed_model(sphere, layout, landmarks), b = embed_model(sphere, layout, landmarks);
  const auto m = map::cross_parameterize(a.network, a.mesh, b.network, b.mesh);
  TempDir dir;
  const std::string path = dir.file("map.txt");
  map::write_map(path, m, a.mesh.num_faces(), b.mesh.num_faces());
  const auto back = map::read_map(path);
  REQUIRE(back.a_to_b.image.size() == m.a_to_b.image.size());
  for (size_t i = 0; i < m.a_to_b.image.size(); ++i) {
    REQUIRE(back.a_to_b.image[i].face == m.a_to_b.image[i].face);
    REQUIRE(back.a_to_b.image[i].barycentric == m.a_to_b.image[i].barycentric);
  }
  REQUIRE(back.b_to_a.image.size() == m.b_to_a.image.size());

  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_text(dir.file("truncated.txt"), text.substr(0, text.size() / 2));
  REQUIRE_THROWS_WITH(map::read_map(dir.file("truncated.txt")), Catch::Contains("truncated"));
  write_text(dir.file("bad.txt"), "crossparam-map 1\na 1 1\nb 1 1\na_to_b\n5 1 0 0\nb_to_a\n0 1 0 0\n");
  REQUIRE_THROWS_WITH(map::read_map(dir.file("bad.txt")), Catch::Contains("line 5") && Catch::Contains("out of range"));
  REQUIRE_THROWS_AS(map::read_map(dir.file("missing.txt")), InputError);
  // Face -1 (a vertex outside a disk layout's patches) reads back as written.
  write_text(dir.file("outside.txt"), "crossparam-map 1\na 2 1\nb 1 1\na_to_b\n0 1 0 0\n-1 0 0 0\nb_to_a\n0 0.5 0.5 0\n");
  const auto outside = map::read_map(dir.file("outside.txt"));
  REQUIRE(outside.a_to_b.image[1].face == -1);
  REQUIRE(outside.b_to_a.image[0].barycentric == Eigen::Vector3d(0.5, 0.5, 0));
}

TEST_CASE("unfold_vertex_map: a star pushed over its ring unfolds, landmarks staying", "[map]") {
  const RefinableMesh sphere(shapes::icosphere(8));
  const map::SurfaceLocator locator(sphere);
  std::vector<std::vector<int>> faces_at(sphere.num_vertices());
  for (int f = 0; f < sphere.num_faces(); ++f)
    for (int v : sphere.face_vertices(f)) faces_at[v].push_back(f);
  // Stars whose image triangles do not all face the way of their sum,
  // computed here from the image positions alone.
  auto folded_stars = [&](const map::VertexMap& m) {
    int count = 0;
    for (int v = 0; v < sphere.num_vertices(); ++v) {
      std::vector<Eigen::Vector3d> normals;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int f : faces_at[v]) {
        const auto fv = sphere.face_vertices(f);
        const Eigen::Vector3d a = map::position(sphere, m.image[fv[0]]), b = map::position(sphere, m.image[fv[1]]),
                              c = map::position(sphere, m.image[fv[2]]);
        normals.push_back((b - a).cross(c - a));
        sum += normals.back();
      }
      count += std::any_of(normals.begin(), normals.end(), [&](const Eigen::Vector3d& n) { return !(n.dot(sum) > 0); });
    }
    return count;
  };
  const map::VertexMap identity = identity_map(sphere, locator);
  map::VertexMap identity_copy = identity;
  REQUIRE(folded_stars(identity) == 0);
  REQUIRE(map::unfold_vertex_map(sphere, identity_copy, sphere, locator, {}, 10) == 0);

  // One image pushed past a neighbour's: its star and the stars round it fold.
  const int v = 100, w = sphere.to_vertex(sphere.out_halfedge(v));
  map::VertexMap pushed = identity;
  pushed.image[v] = locator.locate(sphere.position(v) + 1.6 * (sphere.position(w) - sphere.position(v)));
  REQUIRE(folded_stars(pushed) > 0);
  const std::vector<int> fixed = {w, 0};
  const int moves = map::unfold_vertex_map(sphere, pushed, sphere, locator, fixed, 10);
  REQUIRE(moves > 0);
  REQUIRE(folded_stars(pushed) == 0);
  REQUIRE(map::measure_distortion(sphere, pushed, sphere).flipped_count == 0);
  for (int f : fixed) {
    REQUIRE(pushed.image[f].face == identity.image[f].face);
    REQUIRE(pushed.image[f].barycentric == identity.image[f].barycentric);
  }
}
