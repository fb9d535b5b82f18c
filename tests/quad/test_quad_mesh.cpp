// libquad: the quad mesh's structure and geometry, checked from the mesh
// itself (not from the builder's own bookkeeping) wherever possible.
#include "embed/greedy.hpp"
#include "embed/layout.hpp"
#include "embed/patches.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"
#include "quad/smoothing.hpp"
#include "invariants.hpp"
#include "quad/patch_parametrization.hpp"
#include "quad/quad_mesh.hpp"
#include "quad/seamless_parametrization.hpp"
#include "test_util.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

using namespace embed;
using namespace embed::testing;
using quad::DiskMap;
using quad::smooth_paths;
using quad::SmoothingResult;

namespace {

using K = CGAL::Simple_cartesian<double>;

long long edge_key(int a, int b) { return (static_cast<long long>(std::min(a, b)) << 32) | std::max(a, b); }

/// Properties every quad mesh must have, derived from the quads alone.
void check_structure(const quad::QuadMeshResult& r, const LayoutMesh& layout, bool disk) {
  const auto& m = r.mesh;
  REQUIRE(!m.quads.empty());
  // Conforming 2-manifold: each directed edge once, each undirected edge by
  // one or two quads, in opposite directions when two.
  std::set<std::pair<int, int>> directed;
  std::map<long long, int> uses;
  std::vector<int> valence(m.points.size(), 0);
  for (const auto& q : m.quads) {
    REQUIRE(std::set<int>(q.begin(), q.end()).size() == 4);
    for (int k = 0; k < 4; ++k) {
      REQUIRE(directed.insert({q[k], q[(k + 1) % 4]}).second);
      ++uses[edge_key(q[k], q[(k + 1) % 4])];
      ++valence[q[k]];
    }
  }
  int boundary_edges = 0;
  for (const auto& [k, n] : uses) {
    REQUIRE(n <= 2);
    boundary_edges += n == 1;
  }
  for (int v : valence) REQUIRE(v > 0);  // no unused points
  const long long euler = static_cast<long long>(m.points.size()) - static_cast<long long>(uses.size()) +
                          static_cast<long long>(m.quads.size());
  REQUIRE(euler == (disk ? 1 : 2));
  REQUIRE((boundary_edges == 0) == !disk);

  // Patches: one per quad-layout patch, each a disk whose four corners
  // (vertices in exactly one of its quads, on its boundary) are the layout nodes.
  const auto& ql = r.layout;
  const int num_patches = static_cast<int>(ql.patches.size());
  int expected_patches = 0;
  // A face is split into one patch per corner (its non-quads, or all when the counts ask for it).
  int split = 0;
  for (auto f : layout.faces()) {
    const bool is_split = ql.face_centres[f.idx()] >= 0;
    split += is_split;
    expected_patches += is_split ? static_cast<int>(layout.valence(f)) : 1;
  }
  REQUIRE(split == ql.split_faces);
  REQUIRE(num_patches == expected_patches);
  std::vector<std::vector<int>> quads_of(num_patches);
  for (size_t i = 0; i < m.quads.size(); ++i) quads_of[m.quad_patch[i]].push_back(static_cast<int>(i));
  std::map<std::pair<int, int>, int> patch_of_directed;
  for (int p = 0; p < num_patches; ++p) {
    REQUIRE(!quads_of[p].empty());
    std::map<int, int> in_patch;
    std::map<long long, int> patch_uses;
    for (int i : quads_of[p])
      for (int k = 0; k < 4; ++k) {
        ++in_patch[m.quads[i][k]];
        ++patch_uses[edge_key(m.quads[i][k], m.quads[i][(k + 1) % 4])];
        patch_of_directed[{m.quads[i][k], m.quads[i][(k + 1) % 4]}] = p;
      }
    REQUIRE(static_cast<long long>(in_patch.size()) - static_cast<long long>(patch_uses.size()) +
                static_cast<long long>(quads_of[p].size()) == 1);
    // Boundary of the patch: edges used once; corners: boundary vertices in one quad.
    std::set<int> corners;
    for (const auto& [v, n] : in_patch) {
      bool on_boundary = false;
      for (int i : quads_of[p])
        for (int k = 0; k < 4; ++k) {
          const int a = m.quads[i][k], b = m.quads[i][(k + 1) % 4];
          if ((a == v || b == v) && patch_uses[edge_key(a, b)] == 1) on_boundary = true;
        }
      if (on_boundary && n == 1) corners.insert(v);
    }
    std::set<int> expected;
    for (int node : ql.patches[p]) expected.insert(m.node_points[node]);
    REQUIRE(corners == expected);
    // Opposite sides carry equal counts: a regular a x b grid has
    // (a+1)(b+1) points and a*b quads; check both with the builder's counts.
    const auto [a, b] = r.patch_counts[p];
    REQUIRE(static_cast<long long>(quads_of[p].size()) == static_cast<long long>(a) * b);
    REQUIRE(static_cast<long long>(in_patch.size()) == static_cast<long long>(a + 1) * (b + 1));
  }

  // Patch adjacency: in the unsplit case it must be the layout's face adjacency.
  if (ql.split_faces == 0) {
    std::set<std::pair<int, int>> adjacent, expected;
    for (const auto& [e, p] : patch_of_directed) {
      auto it = patch_of_directed.find({e.second, e.first});
      if (it != patch_of_directed.end() && it->second != p) adjacent.insert({std::min(p, it->second), std::max(p, it->second)});
    }
    for (auto l_e : layout.edges()) {
      if (layout.is_boundary(l_e)) continue;
      const int f0 = layout.face_handle(layout.halfedge_handle(l_e, 0)).idx();
      const int f1 = layout.face_handle(layout.halfedge_handle(l_e, 1)).idx();
      expected.insert({std::min(f0, f1), std::max(f0, f1)});
    }
    REQUIRE(adjacent == expected);
  }

  // Corner valences: an interior layout vertex keeps its valence.
  for (auto v : layout.vertices()) {
    if (layout.is_boundary(v) || layout.valence(v) == 2) continue;  // valence 2: not a corner
    REQUIRE(valence[m.node_points[v.idx()]] == static_cast<int>(layout.valence(v)));
  }
  if (ql.split_faces > 0) {
    // Split points on the sides are regular (two quads of a split face, two
    // of its neighbour), centres have the face's valence; quads kept whole
    // stay whole: their patch's corners are the face's own.
    for (int node : ql.side_points) REQUIRE(valence[m.node_points[node]] == 4);
    for (auto f : layout.faces()) {
      if (ql.face_centres[f.idx()] >= 0) {
        REQUIRE(valence[m.node_points[ql.face_centres[f.idx()]]] == static_cast<int>(layout.valence(f)));
      } else {
        const auto p = std::find(ql.patch_face.begin(), ql.patch_face.end(), f.idx()) - ql.patch_face.begin();
        std::set<int> own, corners(ql.patches[p].begin(), ql.patches[p].end());
        for (auto v : layout.fv_range(f))
          if (layout.is_boundary(v) || layout.valence(v) != 2) own.insert(v.idx());
        REQUIRE(corners == own);
      }
    }
  }
}

/// Largest distance of a quad mesh point from the target's triangles, by brute force.
double max_distance_to_target(const quad::QuadMesh& m, const RefinableMesh& target) {
  std::vector<K::Triangle_3> triangles;
  for (int f = 0; f < target.num_faces(); ++f) {
    const auto v = target.face_vertices(f);
    auto p = [&](int i) { const auto& x = target.position(v[i]); return K::Point_3(x.x(), x.y(), x.z()); };
    triangles.emplace_back(p(0), p(1), p(2));
  }
  double worst = 0;
  for (const auto& x : m.points) {
    double best = std::numeric_limits<double>::infinity();
    const K::Point_3 q(x.x(), x.y(), x.z());
    for (const auto& t : triangles) best = std::min(best, CGAL::squared_distance(q, t));
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

/// Quads with a corner turning against the target: the corner's edges'
/// cross product against the target's smooth normal at the corner's nearest
/// point, interpolated from the unrefined target's vertex normals weighted
/// by corner angles, as ../shared/tools/quadcheck.py measures it (its own
/// code, none of the library's; the library's relaxation takes the same
/// kind of normal, so both judge a corner alike; CGAL's AABB tree finds the
/// nearest triangle). Not the nearest triangle's own normal: on the vulcan
/// hand one steep triangle's turns 46 degrees from the smooth normal, under
/// a corner of scaled Jacobian 0.57 by the smooth one. Given the target
/// file's normals (PolygonSoup::corner_normals), those are interpolated
/// instead, as quadcheck does with a file's normals.
int count_inverted_against_target(const quad::QuadMesh& m, const RefinableMesh& refined_target,
                                  const std::vector<Eigen::Vector3d>& file_normals = {}) {
  RefinableMesh target = refined_target;
  while (target.num_splits() > 0) target.undo_split();
  std::vector<Eigen::Vector3d> vertex_normals(target.num_vertices(), Eigen::Vector3d::Zero());
  using Triangles = std::vector<K::Triangle_3>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;
  Triangles triangles;
  for (int f = 0; f < target.num_faces(); ++f) {
    const auto v = target.face_vertices(f);
    const Eigen::Vector3d a = target.position(v[0]), b = target.position(v[1]), c = target.position(v[2]);
    triangles.emplace_back(K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()), K::Point_3(c.x(), c.y(), c.z()));
    const Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = target.position(v[k]);
      const Eigen::Vector3d u = target.position(v[(k + 1) % 3]) - p, w = target.position(v[(k + 2) % 3]) - p;
      vertex_normals[v[k]] += std::acos(std::clamp(u.normalized().dot(w.normalized()), -1.0, 1.0)) * normal;
    }
  }
  for (auto& n : vertex_normals) n.normalize();
  // The normal at corner k of face f: the file's (a soup's corner_normals)
  // or the angle-weighted vertex normal.
  auto corner_normal = [&](int f, int k) {
    return file_normals.empty() ? vertex_normals[target.face_vertices(f)[k]]
                                : Eigen::Vector3d(file_normals[3 * f + k].normalized());
  };
  const Tree tree(triangles.begin(), triangles.end());
  int inverted = 0;
  for (const auto& q : m.quads) {
    bool bad = false;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& x = m.points[q[k]];
      const auto [nearest, primitive] = tree.closest_point_and_primitive(K::Point_3(x.x(), x.y(), x.z()));
      const int f = static_cast<int>(primitive - triangles.begin());
      const auto v = target.face_vertices(f);
      const Eigen::Vector3d a = target.position(v[0]), b = target.position(v[1]), c = target.position(v[2]);
      const Eigen::Vector3d y(nearest.x(), nearest.y(), nearest.z());
      const double area = (b - a).cross(c - a).norm();
      const double wa = area > 0 ? (b - y).cross(c - y).norm() / area : 1.0 / 3,
                   wb = area > 0 ? (c - y).cross(a - y).norm() / area : 1.0 / 3;
      const Eigen::Vector3d n = wa * corner_normal(f, 0) + wb * corner_normal(f, 1) + (1 - wa - wb) * corner_normal(f, 2);
      const Eigen::Vector3d e_next = m.points[q[(k + 1) % 4]] - x, e_prev = m.points[q[(k + 3) % 4]] - x;
      if (!(e_next.cross(e_prev).dot(n) > 0)) bad = true;
    }
    inverted += bad;
  }
  return inverted;
}

struct Embedded {
  LayoutMesh layout;
  std::unique_ptr<Embedding> embedding;
  PathNetwork network;
};

Embedded embed_greedy_on(const PolygonSoup& target, const PolygonSoup& layout_soup,
                         GreedyAlgorithm algorithm = GreedyAlgorithm::Praun) {
  Embedded e;
  e.layout = make_layout_mesh(layout_soup);
  e.embedding = std::make_unique<Embedding>(e.layout, RefinableMesh(target), nearest_vertices(target, layout_soup));
  const GreedyResult r = embed_greedy(*e.embedding, {algorithm});
  REQUIRE(r.complete);
  REQUIRE(check_patches(*e.embedding, compute_patches(*e.embedding)).empty());
  e.network = make_path_network(*e.embedding);
  return e;
}

}  // namespace

TEST_CASE("make_quad_mesh: cube layout on a sphere", "[quad]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const Embedded e = embed_greedy_on(sphere, shapes::cube_layout());
  quad::QuadMeshOptions options;
  options.edge_length = 0.2;
  const auto r = quad::make_quad_mesh(e.network, options);
  check_structure(r, e.layout, false);
  REQUIRE(r.layout.split_faces == 0);
  REQUIRE(r.num_chords == 3);  // a cube has three belts of parallel edges
  // Cube edges on the unit sphere are about acos(1/3) = 1.23 long: 6 quads each.
  for (const auto& c : r.patch_counts) REQUIRE(c == std::array<int, 2>{6, 6});
  REQUIRE(r.mesh.quads.size() == 6 * 36);
  // Orientation against the sphere's outward normal, independently of the library's normals.
  for (const auto& q : r.mesh.quads) {
    const auto& p = r.mesh.points;
    const Eigen::Vector3d n = (p[q[2]] - p[q[0]]).cross(p[q[3]] - p[q[1]]);
    REQUIRE(n.dot(p[q[0]] + p[q[1]] + p[q[2]] + p[q[3]]) > 0);
  }
  REQUIRE(max_distance_to_target(r.mesh, e.embedding->mesh()) < 1e-6 * 2 * std::sqrt(3.0));
  const auto quality = quad::measure_quality(r.mesh, 6, e.network.mesh, e.network.face_patch);
  REQUIRE(quality.flipped_quads == 0);
  REQUIRE(quality.degenerate_quads == 0);
  REQUIRE(quality.min_scaled_jacobian > 0.3);
  REQUIRE(quality.irregular_valences == std::vector<std::pair<int, int>>{{3, 8}});
  REQUIRE(quality.hausdorff_relative < 0.05);
}

TEST_CASE("make_quad_mesh: --faces picks counts close to the request", "[quad]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const Embedded e = embed_greedy_on(sphere, shapes::cube_layout());
  for (int request : {6, 100, 600, 2400}) {
    INFO(request);
    quad::QuadMeshOptions options;
    options.faces = request;
    const auto r = quad::make_quad_mesh(e.network, options);
    check_structure(r, e.layout, false);
    // Three chords with counts n1, n2, n3 give 2(n1 n2 + n2 n3 + n3 n1) quads;
    // equal counts n give 6 n^2, so the nearest such count is within a step.
    const double n = std::sqrt(request / 6.0);
    const double step = 6 * (2 * n + 1);
    REQUIRE(std::abs(static_cast<double>(r.mesh.quads.size()) - request) <= step);
  }
}

TEST_CASE("make_quad_mesh: cube layout on a non-convex genus-0 shape", "[quad]") {
  PolygonSoup blob = shapes::icosphere(10);
  for (auto& p : blob.points) p *= 1 + 0.35 * std::sin(3 * p.x()) * std::cos(2 * p.y() + 1);
  const Embedded e = embed_greedy_on(blob, shapes::cube_layout());
  quad::QuadMeshOptions options;
  options.edge_length = 0.1;
  const auto r = quad::make_quad_mesh(e.network, options);
  check_structure(r, e.layout, false);
  const auto quality = quad::measure_quality(r.mesh, 6, e.network.mesh, e.network.face_patch);
  REQUIRE(quality.flipped_quads == 0);
  REQUIRE(quality.degenerate_quads == 0);
  REQUIRE(max_distance_to_target(r.mesh, e.embedding->mesh()) < 1e-6 * 3);
}

TEST_CASE("make_quad_mesh: triangle layout through the n-gon split", "[quad]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const Embedded e = embed_greedy_on(sphere, shapes::tetrahedron_layout());
  quad::QuadMeshOptions options;
  options.edge_length = 0.15;
  const auto r = quad::make_quad_mesh(e.network, options);
  REQUIRE(r.layout.split_faces == static_cast<int>(e.layout.n_faces()));
  REQUIRE(r.moved_split_nodes == 6);  // a split point per edge of the tetrahedron; the centres are cones
  check_structure(r, e.layout, false);
  REQUIRE(r.layout.patches.size() == 12);
  const auto quality = quad::measure_quality(r.mesh, 12, e.network.mesh, e.network.face_patch);
  REQUIRE(quality.flipped_quads == 0);
  // Valence 3 at the 4 landmarks and the 4 face centres, 4 elsewhere.
  REQUIRE(quality.irregular_valences == std::vector<std::pair<int, int>>{{3, 8}});
}

TEST_CASE("make_quad_mesh: a split face's centre keeps off a crease through its middle", "[quad]") {
  // An octahedron layout on a sphere with a sharp ridge along the plane
  // x = y over the upper half: the Tutte centre of the face between +x, +y
  // and +z lies on the ridge, where the centre's three quads would fold
  // over it. The centre is the flattest vertex near there instead: off
  // the ridge by more than an edge, so that its faces all lie on one side.
  PolygonSoup target = shapes::icosphere(20);
  for (auto& p : target.points)
    if (p.z() > 0) p *= 1 + 0.3 * p.z() * std::max(0.0, 0.35 - std::abs(p.x() - p.y()));
  const PolygonSoup layout_soup = shapes::octahedron_layout();
  const Embedded e = embed_greedy_on(target, layout_soup);
  double edge = 0;
  for (int k = 0; k < e.embedding->mesh().num_edges(); ++k)
    edge += e.embedding->mesh().edge_length(k) / e.embedding->mesh().num_edges();
  quad::QuadMeshOptions options;
  options.edge_length = 0.1;
  options.relax = false;  // the centre stays on its vertex
  const auto r = quad::make_quad_mesh(e.network, options);
  check_structure(r, e.layout, false);
  int face = -1;
  for (auto f : e.layout.faces()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : e.layout.fv_range(f)) c += layout_soup.points[v.idx()];
    if (c.x() > 0 && c.y() > 0 && c.z() > 0) face = f.idx();
  }
  REQUIRE(face >= 0);
  const Eigen::Vector3d centre = r.mesh.points[r.mesh.node_points[r.layout.face_centres[face]]];
  INFO("centre " << centre.transpose() << ", edge " << edge);
  REQUIRE(std::abs(centre.x() - centre.y()) / std::sqrt(2.0) > edge);
  REQUIRE(centre.x() > 0.4);  // still near the face's middle, (0.58, 0.58, 0.58) before the ridge
  REQUIRE(centre.y() > 0.4);
  REQUIRE(centre.z() > 0.4);
}

TEST_CASE("make_quad_mesh: a mixed layout keeps its quads whole and splits only its triangles", "[quad]") {
  // The cube with one face cut into two triangles: 5 quads kept, 2 x 3 quads
  // from the split, T-junctions on the 4 sides the triangles share with quads.
  PolygonSoup layout = shapes::cube_layout();
  const std::vector<int> quad = layout.faces.back();
  layout.faces.pop_back();
  layout.faces.push_back({quad[0], quad[1], quad[2]});
  layout.faces.push_back({quad[0], quad[2], quad[3]});
  const PolygonSoup sphere = shapes::icosphere(10);
  const Embedded e = embed_greedy_on(sphere, layout);
  for (int faces : {300, 1200}) {
    INFO(faces << " quads asked");
    quad::QuadMeshOptions options;
    options.faces = faces;
    const auto r = quad::make_quad_mesh(e.network, options);
    REQUIRE(r.layout.split_faces == 2);
    REQUIRE(r.layout.patches.size() == 5 + 6);
    REQUIRE(r.layout.side_points.size() == 5);  // the diagonal and the four sides
    REQUIRE(r.moved_split_nodes == 1);            // the diagonal's split point: the others are T-junctions
    check_structure(r, e.layout, false);
    REQUIRE(count_inverted_against_target(r.mesh, e.embedding->mesh()) == 0);
    const auto quality = quad::measure_quality(r.mesh, 11, e.network.mesh, e.network.face_patch);
    REQUIRE(quality.degenerate_quads == 0);
    // Irregular vertices: the 6 cube corners off the diagonal (valence 3)
    // and the two triangle centres (3); the diagonal's ends have 4 layout
    // edges, the T-junctions and split points are regular.
    REQUIRE(quality.irregular_valences == std::vector<std::pair<int, int>>{{3, 8}});
  }
}

TEST_CASE("make_quad_mesh: valence-2 vertices are not corners", "[quad]") {
  // The cube with every edge subdivided: octagons with four real corners.
  const PolygonSoup cube = shapes::cube_layout();
  PolygonSoup subdivided = cube;
  std::map<std::pair<int, int>, int> midpoint;
  for (auto& f : subdivided.faces) {
    std::vector<int> g;
    for (size_t k = 0; k < f.size(); ++k) {
      const int a = f[k], b = f[(k + 1) % f.size()];
      auto [it, fresh] = midpoint.emplace(std::make_pair(std::min(a, b), std::max(a, b)), 0);
      if (fresh) {
        it->second = static_cast<int>(subdivided.points.size());
        subdivided.points.push_back((cube.points[a] + cube.points[b]).normalized());
      }
      g.push_back(a);
      g.push_back(it->second);
    }
    f = g;
  }
  const PolygonSoup sphere = shapes::icosphere(8);
  const Embedded e = embed_greedy_on(sphere, subdivided);
  quad::QuadMeshOptions options;
  options.edge_length = 0.2;
  const auto r = quad::make_quad_mesh(e.network, options);
  REQUIRE(r.layout.split_faces == 0);
  check_structure(r, e.layout, false);
  REQUIRE(r.num_chords == 3);
  REQUIRE(r.layout.patches.size() == 6);
  // Each side is two layout edges through a landmark near the arc's
  // midpoint, a little longer than the arc (acos(1/3) = 1.23): 6 or 7 quads.
  for (const auto& c : r.patch_counts)
    for (int n : c) REQUIRE((n == 6 || n == 7));
  const auto quality = quad::measure_quality(r.mesh, 6, e.network.mesh, e.network.face_patch);
  REQUIRE(quality.flipped_quads == 0);
  REQUIRE(quality.irregular_valences == std::vector<std::pair<int, int>>{{3, 8}});
}

TEST_CASE("make_quad_mesh: disk layout on a disk mesh is the grid itself", "[quad]") {
  const PolygonSoup layout_soup = grid_disk_layout();
  const PolygonSoup grid = shapes::grid_disk(12, 12);
  const Embedded e = embed_greedy_on(grid, layout_soup, GreedyAlgorithm::ShortestFirst);
  quad::QuadMeshOptions options;
  options.edge_length = 1;
  const auto r = quad::make_quad_mesh(e.network, options);
  check_structure(r, e.layout, true);
  // Every layout edge is 4 long: 4 x 4 quads per patch, each a unit square
  // of the region [2, 10]^2.
  REQUIRE(r.mesh.quads.size() == 64);
  for (const auto& p : r.mesh.points) {
    REQUIRE(p.z() == 0);
    REQUIRE(p.x() == Approx(std::round(p.x())).margin(1e-9));
    REQUIRE(p.y() == Approx(std::round(p.y())).margin(1e-9));
    REQUIRE(p.x() >= 2 - 1e-9);
    REQUIRE(p.x() <= 10 + 1e-9);
  }
  const auto quality = quad::measure_quality(r.mesh, 4, e.network.mesh, e.network.face_patch);
  REQUIRE(quality.min_scaled_jacobian == Approx(1).margin(1e-9));
  REQUIRE(quality.max_angle_deviation_deg == Approx(0).margin(1e-6));
  REQUIRE(quality.median_aspect_ratio == Approx(1).margin(1e-9));
  REQUIRE(quality.p90_aspect_ratio == Approx(1).margin(1e-9));
}

TEST_CASE("aspect_ratios: longer over shorter pair of opposite edges, blind to shear", "[quad]") {
  quad::QuadMesh m;
  // A 3 x 1 rectangle, a rhombus of side 1 (60 degrees), a trapezoid with
  // bottom 4, top 2 and slanted sides sqrt(1 + 1) = sqrt(2), and a quad
  // with a collapsed pair.
  m.points = {{0, 0, 0}, {3, 0, 0}, {3, 1, 0}, {0, 1, 0},
              {0, 0, 0}, {1, 0, 0}, {1.5, std::sqrt(0.75), 0}, {0.5, std::sqrt(0.75), 0},
              {0, 0, 0}, {4, 0, 0}, {3, 1, 0}, {1, 1, 0},
              {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 0, 0}};
  m.quads = {{0, 1, 2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11}, {12, 13, 14, 15}};
  const auto r = quad::aspect_ratios(m);
  REQUIRE(r.size() == 4);
  REQUIRE(r[0] == Approx(3));
  REQUIRE(r[1] == Approx(1));
  REQUIRE(r[2] == Approx(6 / (2 * std::sqrt(2.0))));
  REQUIRE(std::isinf(r[3]));
}

TEST_CASE("make_quad_mesh: no inverted quads with cube, octahedron and icosahedron layouts on three shapes", "[quad]") {
  const PolygonSoup sphere = shapes::icosphere(10);
  PolygonSoup ellipsoid = sphere, bumpy = sphere;
  for (auto& p : ellipsoid.points) p = p.cwiseProduct(Eigen::Vector3d(1.7, 1.0, 0.7));
  for (auto& p : bumpy.points) p *= 1 + 0.08 * std::sin(5 * p.x()) * std::sin(4 * p.y() + 0.5) * std::cos(3 * p.z());
  // Each layout with its split faces (a triangle layout has all its faces
  // split into three quads) and its quad patches.
  double largest_shift = 0;
  for (const auto& [layout_name, layout, split, patches] :
       {std::tuple{"cube", shapes::cube_layout(), 0, 6}, {"octahedron", shapes::octahedron_layout(), 8, 24},
        {"icosahedron", shapes::icosahedron_layout(), 20, 60}}) {
    for (const auto& [name, target] : {std::pair{"sphere", sphere}, {"ellipsoid", ellipsoid}, {"bumpy", bumpy}}) {
      INFO(layout_name << " on " << name);
      const Embedded e = embed_greedy_on(target, layout);
      quad::QuadMeshOptions options;
      options.faces = 600;
      const auto r = quad::make_quad_mesh(e.network, options);
      REQUIRE(r.layout.split_faces == split);
      REQUIRE(static_cast<int>(r.layout.patches.size()) == patches);
      check_structure(r, e.layout, false);
      REQUIRE(count_inverted_against_target(r.mesh, e.embedding->mesh()) == 0);
      const auto quality = quad::measure_quality(r.mesh, patches, e.network.mesh, e.network.face_patch);
      REQUIRE(quality.flipped_quads == 0);
      REQUIRE(quality.degenerate_quads == 0);
      REQUIRE(quality.mean_scaled_jacobian > 0.9);
      // The parametrization's energy only goes down from the Tutte start.
      REQUIRE(r.parametrization_energy[1] <= r.parametrization_energy[0]);
      // The relaxation keeps every layout vertex's point within one of its
      // edges at the start (anchor_reach) of its landmark; measured here
      // against its final edges, which the relaxation changes too, so with
      // room.
      REQUIRE(r.relaxation.max_anchor_shift <= 1.0 + 1e-9);
      largest_shift = std::max(largest_shift, r.relaxation.max_anchor_shift);
      std::vector<std::vector<int>> neighbours(r.mesh.points.size());
      for (const auto& q : r.mesh.quads)
        for (int k = 0; k < 4; ++k) neighbours[q[k]].push_back(q[(k + 1) % 4]);
      for (const auto v : e.layout.vertices()) {
        const int point = r.mesh.node_points[v.idx()];
        double edge = 0;
        for (int w : neighbours[point]) edge += (r.mesh.points[w] - r.mesh.points[point]).norm() / neighbours[point].size();
        REQUIRE((r.mesh.points[point] - e.network.mesh.position(e.network.landmarks[v.idx()])).norm() <= 1.5 * edge);
      }
    }
  }
  // And some do move.
  REQUIRE(largest_shift > 0);
}

namespace {

/// Every face of a quad layout onto the size x size square, its corners in
/// the patch mesh's order.
std::vector<quad::PolygonPatch> square_patches(const LayoutMesh& layout, const quad::PatchMesh& pm, int size) {
  const Eigen::Vector2d corner_uv[4] = {{0, 0}, {double(size), 0}, {double(size), double(size)}, {0, double(size)}};
  std::vector<quad::PolygonPatch> rectangles;
  for (auto f : layout.faces()) {
    quad::PolygonPatch r;
    r.layout_face = f.idx();
    for (int k = 0; k < 4; ++k) {
      r.loop_corner.push_back(pm.corner_index[f.idx()][k]);
      r.corners.push_back(corner_uv[k]);
    }
    rectangles.push_back(r);
  }
  return rectangles;
}

/// The cube layout with every face cut into four quads (one Catmull-Clark
/// step of its connectivity), points on the unit sphere: the 8 cube corners
/// have valence 3, the 12 edge midpoints and 6 face centres valence 4.
PolygonSoup subdivided_cube_layout() {
  const PolygonSoup cube = shapes::cube_layout();
  PolygonSoup soup;
  soup.source = "subdivided_cube_layout()";
  soup.points = cube.points;
  std::map<std::pair<int, int>, int> midpoint;
  auto point_between = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    if (!midpoint.count(key)) {
      midpoint[key] = static_cast<int>(soup.points.size());
      soup.points.push_back((cube.points[a] + cube.points[b]).normalized());
    }
    return midpoint[key];
  };
  for (const auto& f : cube.faces) {
    const int centre = static_cast<int>(soup.points.size());
    soup.points.push_back((cube.points[f[0]] + cube.points[f[1]] + cube.points[f[2]] + cube.points[f[3]]).normalized());
    for (int k = 0; k < 4; ++k)
      soup.faces.push_back({f[k], point_between(f[k], f[(k + 1) % 4]), centre, point_between(f[(k + 3) % 4], f[k])});
  }
  return soup;
}

PolygonSoup ellipsoid() {
  PolygonSoup blob = shapes::icosphere(8);
  for (auto& p : blob.points) p = p.cwiseProduct(Eigen::Vector3d(1.5, 1.0, 0.8));
  return blob;
}

/// The cube layout on a 1.5 x 1 x 0.8 ellipsoid, every side 5 quads
/// (consistent on a cube; the patches are not squares).
struct EllipsoidCube {
  const Embedded e = embed_greedy_on(ellipsoid(), shapes::cube_layout());
  const quad::PatchMesh pm = quad::make_patch_mesh(e.network);
  const std::vector<quad::PolygonPatch> rectangles = square_patches(e.layout, pm, 5);
};

/// Requires every landmark to be at its rectangle's corner in every chart
/// it appears in; returns how many triangle corners were landmarks.
int require_landmarks_at_corners(const quad::SeamlessParametrization& param, const EllipsoidCube& cube) {
  const auto& corner_uv = cube.rectangles.front().corners;  // the same for every patch
  int landmark_corners = 0;
  for (size_t t = 0; t < param.triangle_faces().size(); ++t) {
    const int f = param.triangle_patch()[t];
    const auto fv = cube.pm.mesh.face_vertices(param.triangle_faces()[t]);
    const auto uv = param.triangle_uv(static_cast<int>(t));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 4; ++k)
        if (fv[c] == cube.pm.boundary[f][cube.pm.corner_index[f][k]]) {
          REQUIRE(uv[c] == corner_uv[k]);
          ++landmark_corners;
        }
  }
  return landmark_corners;
}

}  // namespace

TEST_CASE("SeamlessParametrization: injective, corners pinned, charts glued across every layout edge", "[quad]") {
  const EllipsoidCube cube;
  const auto& layout = cube.e.layout;
  const auto& corner_uv = cube.rectangles.front().corners;
  quad::SeamlessSettings settings;
  settings.unit_length = 0.4;
  const quad::SeamlessParametrization param(cube.pm, cube.rectangles, settings);

  REQUIRE(quad::count_inverted(param.problem(), param.variables()) == 0);
  const auto& energy = param.energy();
  REQUIRE(energy.size() >= 2);
  for (size_t i = 1; i < energy.size(); ++i) REQUIRE(energy[i] <= energy[i - 1]);
  REQUIRE(require_landmarks_at_corners(param, cube) > 0);

  // A point of a shared side, lifted from either patch's chart, is one
  // surface point: the transitions glue the charts.
  double worst = 0;
  for (auto f : layout.faces()) {
    int k = 0;
    for (auto h : layout.fh_range(f)) {
      const auto opposite = layout.opposite_halfedge_handle(h);
      const auto g = layout.face_handle(opposite);
      int j = 0;
      for (auto o : layout.fh_range(g)) {
        if (o == opposite) break;
        ++j;
      }
      for (double s : {0.1, 0.37, 0.5, 0.81}) {
        const Eigen::Vector2d in_f = corner_uv[k] + s * (corner_uv[(k + 1) % 4] - corner_uv[k]);
        const Eigen::Vector2d in_g = corner_uv[(j + 1) % 4] + s * (corner_uv[j] - corner_uv[(j + 1) % 4]);
        const auto a = param.lift(f.idx(), in_f), b = param.lift(g.idx(), in_g);
        REQUIRE(a);
        REQUIRE(b);
        worst = std::max(worst, (a->position - b->position).norm());
      }
      ++k;
    }
  }
  REQUIRE(worst < 1e-9);
}

namespace {

/// Area-weighted mean of |cos| of the angle between the grid's axes on the
/// surface: the model vectors per unit of u and of v of each triangle's map,
/// from its 3D corners and its uv.
double mean_grid_shear(const quad::SeamlessParametrization& param) {
  double sum = 0, area = 0;
  for (size_t t = 0; t < param.problem().rest.size(); ++t) {
    const auto& p = param.problem().rest[t];
    const auto uv = param.triangle_uv(static_cast<int>(t));
    Eigen::Matrix<double, 3, 2> model;
    model << p[1] - p[0], p[2] - p[0];
    Eigen::Matrix2d plane;
    plane << uv[1] - uv[0], uv[2] - uv[0];
    const Eigen::Matrix<double, 3, 2> axes = model * plane.inverse();
    const double a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(a > 1e-12)) continue;
    sum += a * std::abs(axes.col(0).normalized().dot(axes.col(1).normalized()));
    area += a;
  }
  return sum / area;
}

}  // namespace

TEST_CASE("SeamlessParametrization: freeing the quads' aspect lowers the grid's shear, nothing inverts", "[quad]") {
  // The counts do not fit the ellipsoid's patches, so squares must shear.
  const EllipsoidCube cube;
  quad::SeamlessSettings squares;
  squares.unit_length = 0.4;
  quad::SeamlessSettings free = squares;
  free.max_aspect = 2;
  const quad::SeamlessParametrization square_param(cube.pm, cube.rectangles, squares);
  const quad::SeamlessParametrization param(cube.pm, cube.rectangles, free);

  REQUIRE(square_param.aspect_iterations() == 0);
  REQUIRE(square_param.problem().plane_metric.empty());
  REQUIRE(param.aspect_iterations() > 0);
  // The first solve is the same; the rounds come after it.
  REQUIRE(param.energy() == square_param.energy());
  REQUIRE(quad::count_inverted(param.problem(), param.variables()) == 0);
  // Each metric stretches along the axes only, keeps areas, and stays within the bound.
  const auto& metrics = param.problem().plane_metric;
  REQUIRE(metrics.size() == param.problem().rest.size());
  int stretched = 0;
  for (const auto& m : metrics) {
    REQUIRE(m.at(0, 1) == 0);
    REQUIRE(m.at(1, 0) == 0);
    REQUIRE(m.at.determinant() == Approx(1).epsilon(1e-12));
    const double ratio = m.at(0, 0) / m.at(1, 1);
    REQUIRE(ratio <= 2 * (1 + 1e-12));
    REQUIRE(ratio >= 0.5 * (1 - 1e-12));
    stretched += std::abs(ratio - 1) > 0.05;
  }
  REQUIRE(stretched > 0);
  const double before = mean_grid_shear(square_param), after = mean_grid_shear(param);
  INFO("mean |cos| between the grid's axes: squares " << before << ", aspect free " << after);
  REQUIRE(after < 0.9 * before);
  REQUIRE(require_landmarks_at_corners(param, cube) > 0);
}

TEST_CASE("SeamlessParametrization: regular corners given as movable leave their vertices, cones stay", "[quad]") {
  const PolygonSoup blob = ellipsoid();
  PolygonSoup layout_soup = subdivided_cube_layout();
  for (auto& p : layout_soup.points) p = p.cwiseProduct(Eigen::Vector3d(1.5, 1.0, 0.8));
  const Embedded e = embed_greedy_on(blob, layout_soup);
  const quad::PatchMesh pm = quad::make_patch_mesh(e.network);
  // Every side 3 quads: consistent.
  const std::vector<quad::PolygonPatch> rectangles = square_patches(e.layout, pm, 3);
  const auto& corner_uv = rectangles.front().corners;  // the same for every patch
  quad::SeamlessSettings pinned;
  pinned.unit_length = 0.25;
  quad::SeamlessSettings movable = pinned;
  for (int v = 0; v < static_cast<int>(e.layout.n_vertices()); ++v) movable.movable_nodes.push_back(e.network.landmarks[v]);
  const quad::SeamlessParametrization held(pm, rectangles, pinned);
  const quad::SeamlessParametrization param(pm, rectangles, movable);

  REQUIRE(held.moved_nodes() == 0);
  REQUIRE(param.moved_nodes() == 12 + 6);  // the valence-3 cube corners are cones
  REQUIRE(param.problem().num_variables == held.problem().num_variables + 18);
  REQUIRE(quad::count_inverted(param.problem(), param.variables()) == 0);
  const auto& energy = param.energy();
  for (size_t i = 1; i < energy.size(); ++i) REQUIRE(energy[i] <= energy[i - 1]);
  // The same start with more freedom: a lower optimum.
  REQUIRE(energy.front() == Approx(held.energy().front()).epsilon(1e-12));
  REQUIRE(energy.back() < held.energy().back());

  // Per layout vertex, the corners of its patches lifted from each chart:
  // one surface point (the charts agree round a moved node), the cube's
  // corners exactly on their landmarks, the moved nodes off theirs.
  std::vector<std::vector<Eigen::Vector3d>> lifted(e.layout.n_vertices());
  for (auto f : e.layout.faces())
    for (int k = 0; k < 4; ++k) {
      const int mesh_vertex = pm.boundary[f.idx()][pm.corner_index[f.idx()][k]];
      const int layout_vertex = static_cast<int>(
          std::find(e.network.landmarks.begin(), e.network.landmarks.end(), mesh_vertex) - e.network.landmarks.begin());
      const auto p = param.lift(f.idx(), corner_uv[k]);
      REQUIRE(p);
      lifted[layout_vertex].push_back(p->position);
    }
  int moved_off = 0;
  for (auto v : e.layout.vertices()) {
    const auto& points = lifted[v.idx()];
    REQUIRE(points.size() == e.layout.valence(v));
    for (const auto& p : points) REQUIRE((p - points.front()).norm() < 1e-9);
    const double off = (points.front() - e.network.mesh.position(e.network.landmarks[v.idx()])).norm();
    if (e.layout.valence(v) == 3) REQUIRE(off < 1e-12);
    else moved_off += off > 1e-6;
  }
  REQUIRE(moved_off > 0);
}

TEST_CASE("map_disk: every patch is mapped injectively onto its polygon", "[quad]") {
  PolygonSoup blob = shapes::icosphere(10);
  for (auto& p : blob.points) p *= 1 + 0.35 * std::sin(3 * p.x()) * std::cos(2 * p.y() + 1);
  const Embedded e = embed_greedy_on(blob, shapes::cube_layout());
  const quad::PatchMesh pm = quad::make_patch_mesh(e.network);
  for (int f = 0; f < 6; ++f) {
    const auto& loop = pm.boundary[f];
    const DiskMap map = quad::map_disk(pm.mesh, pm.faces[f], loop,
                                       quad::place_on_polygon(pm.mesh, loop, pm.corner_index[f], quad::regular_polygon(4)));
    REQUIRE(count_folded(map) == 0);
    // Total domain area equals the square's: no overlaps and no gaps.
    double area = 0;
    for (const auto& t : map.triangles) {
      const Eigen::Vector2d a = map.uv[t[1]] - map.uv[t[0]], b = map.uv[t[2]] - map.uv[t[0]];
      area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    REQUIRE(area == Approx(2.0).epsilon(1e-9));  // square with circumradius 1
  }
}

namespace {

/// Paths valid (invariants.hpp), patches = disks, one per layout face, and
/// the network's face labels agree with the regions between the paths.
void check_network(const PathNetwork& net) {
  const auto problems = check_paths(net);
  for (const auto& p : problems) INFO(p);
  REQUIRE(problems.empty());
  const Regions regions = face_regions(net);
  REQUIRE(regions.count == static_cast<int>(net.layout_mesh().n_faces()));
  for (int e : regions.euler) REQUIRE(e == 1);
  REQUIRE(net.face_patch.size() == static_cast<size_t>(net.mesh.num_faces()));
  for (int p : net.face_patch) REQUIRE(p >= 0);
  // Faces on both sides of a non-path edge carry the same label.
  const auto on_path = net.edges_on_paths();
  for (int e = 0; e < net.mesh.num_edges(); ++e) {
    if (on_path[e] || net.mesh.is_boundary_edge(e)) continue;
    REQUIRE(net.face_patch[net.mesh.face(2 * e)] == net.face_patch[net.mesh.face(2 * e + 1)]);
  }
}

}  // namespace

TEST_CASE("smooth_paths: paths stay valid and homotopic, patches stay disks", "[quad][smooth]") {
  PolygonSoup blob = shapes::icosphere(10);
  for (auto& p : blob.points) p *= 1 + 0.35 * std::sin(3 * p.x()) * std::cos(2 * p.y() + 1);
  for (auto layout : {shapes::cube_layout(), shapes::tetrahedron_layout()}) {
    Embedded e = embed_greedy_on(blob, layout);
    const std::vector<int> faces_before = e.network.face_patch;
    const SmoothingResult r = smooth_paths(e.network, {3});
    check_network(e.network);
    REQUIRE(r.retraced == 3 * static_cast<int>(e.layout.n_edges()));
    REQUIRE(r.length_before == Approx(recomputed_cost(*e.embedding)));
    REQUIRE(r.length_after == Approx(recomputed_cost(e.network)));
    // Original faces that no new path crossed keep their patch: the paths
    // moved inside the union of their two patches only. Faces far from all
    // paths are such faces; check them.
    const auto& mesh = e.embedding->mesh();
    int checked = 0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const auto v = mesh.face_vertices(f);
      bool near_path = false;
      for (int x : v)
        for (const auto& path : e.network.paths)
          for (int y : path) near_path |= (mesh.position(x) - e.network.mesh.position(y)).norm() < 0.6;
      if (near_path) continue;
      ++checked;
      REQUIRE(e.network.face_patch[f] == faces_before[f]);
    }
    REQUIRE(checked > 0);
  }
}

TEST_CASE("smooth_paths: a straight layout on a flat grid stays straight", "[quad][smooth]") {
  // The disk layout of 2 x 2 quads on a grid: the two interior edges are
  // straight already; re-tracing the middle of symmetric patches keeps them.
  const PolygonSoup layout_soup = grid_disk_layout();
  const PolygonSoup grid = shapes::grid_disk(12, 12);
  Embedded e = embed_greedy_on(grid, layout_soup, GreedyAlgorithm::ShortestFirst);
  const SmoothingResult r = smooth_paths(e.network);
  REQUIRE(r.kept == 3 * 8);  // the 8 boundary edges of the disk layout, every round
  REQUIRE(r.length_after == Approx(48).epsilon(1e-9));
  for (const auto& path : e.network.paths)
    for (int v : path) {
      const auto& p = e.network.mesh.position(v);
      // On one of the lines x = 2, 6, 10 or y = 2, 6, 10.
      const bool on_line = std::abs(std::fmod(p.x() - 2, 4.0)) < 1e-9 || std::abs(std::fmod(p.y() - 2, 4.0)) < 1e-9;
      REQUIRE(on_line);
    }
}

TEST_CASE("smooth_paths then make_quad_mesh: no flipped quads on a bumpy shape", "[quad][smooth]") {
  PolygonSoup blob = shapes::icosphere(10);
  for (auto& p : blob.points) p *= 1 + 0.35 * std::sin(3 * p.x()) * std::cos(2 * p.y() + 1);
  Embedded e = embed_greedy_on(blob, shapes::tetrahedron_layout());
  smooth_paths(e.network);
  quad::QuadMeshOptions options;
  options.edge_length = 0.08;
  const auto r = quad::make_quad_mesh(e.network, options);
  check_structure(r, e.layout, false);
  const auto quality = quad::measure_quality(r.mesh, 12, e.network.mesh, e.network.face_patch);
  // Degenerate quads are not counted as flipped; both are failures here, and
  // the independent normal check below does not rely on measure_quality.
  REQUIRE(quality.flipped_quads == 0);
  REQUIRE(quality.degenerate_quads == 0);
  REQUIRE(count_inverted_against_target(r.mesh, e.embedding->mesh()) == 0);
  REQUIRE(r.mesh.quads.size() > 7);
  quad::QuadMesh one_reversed = r.mesh;  // the check sees an inverted quad
  std::reverse(one_reversed.quads[7].begin(), one_reversed.quads[7].end());
  REQUIRE(count_inverted_against_target(one_reversed, e.embedding->mesh()) == 1);
  REQUIRE(max_distance_to_target(r.mesh, e.embedding->mesh()) < 1e-6 * 3);
}

TEST_CASE("make_quad_mesh: the bundled hands, one quad patch per layout face and no inverted quads", "[quad][example]") {
  const std::string dir = std::string(LE_SOURCE_DIR) + "/examples/hand/";
  for (const auto& [mesh, landmarks] : {std::pair<std::string, std::string>{"hand.obj", ""},
                                        {"hand_vulcan.obj", "hand_vulcan_landmarks.txt"}}) {
    INFO(mesh);
    ProblemOptions options;
    options.target_path = dir + mesh;
    options.layout_path = dir + "hand_layout.obj";
    if (!landmarks.empty()) options.landmarks_path = dir + landmarks;
    Problem problem = load_problem(options);
    REQUIRE(!problem.layout_flipped);  // the script orients the layout outwards
    REQUIRE(problem.layout.n_faces() == 78);
    Embedding embedding(problem.layout, std::move(problem.target), problem.landmarks);
    REQUIRE(embed_greedy(embedding, {GreedyAlgorithm::Kraevoy}).complete);
    REQUIRE(check_patches(embedding, compute_patches(embedding)).empty());
    const PathNetwork network = make_path_network(embedding);
    const auto r = quad::make_quad_mesh(network);
    REQUIRE(r.layout.split_faces == 0);
    check_structure(r, problem.layout, false);
    REQUIRE(count_inverted_against_target(r.mesh, embedding.mesh()) == 0);
    const auto quality = quad::measure_quality(r.mesh, 78, network.mesh, network.face_patch);
    REQUIRE(quality.flipped_quads == 0);
    REQUIRE(quality.degenerate_quads == 0);
    REQUIRE(quality.mean_scaled_jacobian > 0.9);
  }
}

TEST_CASE("make_quad_mesh: the bundled fish, no quad inverted against its file's flat normals", "[quad][example]") {
  // The fish's file gives one normal per face: its surface is those facets,
  // which turn by tens of degrees from one to the next at its 844 quads.
  ProblemOptions options;
  options.target_path = std::string(LE_SOURCE_DIR) + "/examples/fish/fish.obj";
  options.layout_path = std::string(LE_SOURCE_DIR) + "/examples/fish/fish_layout.obj";
  Problem problem = load_problem(options);
  const std::vector<Eigen::Vector3d> file_normals = problem.target_soup.corner_normals;
  REQUIRE(file_normals.size() == 3 * problem.target_soup.faces.size());
  Embedding embedding(problem.layout, std::move(problem.target), problem.landmarks);
  REQUIRE(embed_greedy(embedding, {GreedyAlgorithm::Kraevoy}).complete);
  PathNetwork network = make_path_network(embedding);
  smooth_paths(network);  // as quadmesh does; with the smooth normals, 6 quads invert by this check
  const auto r = quad::make_quad_mesh(network);
  check_structure(r, problem.layout, false);
  REQUIRE(count_inverted_against_target(r.mesh, embedding.mesh(), file_normals) == 0);
  const auto quality = quad::measure_quality(r.mesh, static_cast<int>(r.layout.patches.size()), network.mesh,
                                             network.face_patch);
  REQUIRE(quality.flipped_quads == 0);
  REQUIRE(quality.mean_scaled_jacobian > 0.85);  // of each quad's least corner
}
