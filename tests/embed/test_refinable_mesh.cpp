#include "embed/polygon_soup.hpp"
#include "embed/refinable_mesh.hpp"
#include "embed/shapes.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace embed;

namespace {
// Full connectivity as comparable arrays.
struct Snapshot {
  std::vector<int> to, next, prev, face, out, face_halfedge;
  bool operator==(const Snapshot& o) const {
    return to == o.to && next == o.next && prev == o.prev && face == o.face && out == o.out &&
           face_halfedge == o.face_halfedge;
  }
};
Snapshot snapshot(const RefinableMesh& m) {
  Snapshot s;
  for (int h = 0; h < m.num_halfedges(); ++h) {
    s.to.push_back(m.to_vertex(h));
    s.next.push_back(m.next(h));
    s.prev.push_back(m.prev(h));
    s.face.push_back(m.face(h));
  }
  for (int v = 0; v < m.num_vertices(); ++v) s.out.push_back(m.out_halfedge(v));
  for (int f = 0; f < m.num_faces(); ++f) s.face_halfedge.push_back(m.face_halfedge(f));
  return s;
}

void require_consistent(const RefinableMesh& m) {
  for (int h = 0; h < m.num_halfedges(); ++h) {
    REQUIRE(m.prev(m.next(h)) == h);
    REQUIRE(m.from_vertex(m.next(h)) == m.to_vertex(h));
    if (!m.is_boundary_halfedge(h)) {
      REQUIRE(m.next(m.next(m.next(h))) == h);
      REQUIRE(m.face(m.next(h)) == m.face(h));
    }
  }
  for (int v = 0; v < m.num_vertices(); ++v) REQUIRE(m.from_vertex(m.out_halfedge(v)) == v);
  for (int f = 0; f < m.num_faces(); ++f) REQUIRE(m.face(m.face_halfedge(f)) == f);
  // Euler characteristic of a closed sphere stays 2 under splits.
}
}  // namespace

TEST_CASE("RefinableMesh: built from a soup is consistent and closed", "[mesh]") {
  const RefinableMesh m(shapes::icosphere(3));
  require_consistent(m);
  REQUIRE(m.num_vertices() - m.num_edges() + m.num_faces() == 2);
  for (int v = 0; v < m.num_vertices(); ++v) REQUIRE_FALSE(m.is_boundary_vertex(v));
}

TEST_CASE("RefinableMesh: split keeps a valid triangulation at the midpoint", "[mesh]") {
  RefinableMesh m(shapes::icosphere(2));
  const int e = 7;
  const int a = m.from_vertex(2 * e), b = m.to_vertex(2 * e);
  const Eigen::Vector3d mid = 0.5 * (m.position(a) + m.position(b));
  const int v = m.split_edge(e);
  require_consistent(m);
  REQUIRE(m.num_vertices() - m.num_edges() + m.num_faces() == 2);
  REQUIRE((m.position(v) - mid).norm() < 1e-15);
  REQUIRE(m.find_halfedge(a, v) != RefinableMesh::kInvalid);
  REQUIRE(m.find_halfedge(v, b) != RefinableMesh::kInvalid);
  REQUIRE(m.find_halfedge(a, b) == RefinableMesh::kInvalid);
  int valence = 0;
  int h = m.out_halfedge(v);
  do {
    ++valence;
    h = m.ccw_rotated(h);
  } while (h != m.out_halfedge(v));
  REQUIRE(valence == 4);
  REQUIRE(m.split_endpoints(v) == std::array<int, 2>{a, b});
}

TEST_CASE("RefinableMesh: undoing splits restores the exact connectivity", "[mesh]") {
  RefinableMesh m(shapes::icosphere(2));
  const Snapshot before = snapshot(m);
  std::vector<Snapshot> history;
  // Split a chain of edges, including edges created by earlier splits.
  for (int k = 0; k < 25; ++k) {
    history.push_back(snapshot(m));
    m.split_edge((k * 37) % m.num_edges());
    require_consistent(m);
  }
  for (int k = 24; k >= 0; --k) {
    m.undo_split();
    REQUIRE(snapshot(m) == history[k]);
  }
  REQUIRE(snapshot(m) == before);
}

TEST_CASE("RefinableMesh: disk boundary is linked", "[mesh]") {
  const RefinableMesh m(shapes::grid_disk(3, 2));
  require_consistent(m);
  int boundary = 0;
  for (int h = 0; h < m.num_halfedges(); ++h) boundary += m.is_boundary_halfedge(h);
  REQUIRE(boundary == 2 * (3 + 2));
  REQUIRE(m.is_boundary_vertex(0));
  REQUIRE_FALSE(m.is_boundary_vertex(1 * 4 + 1));
}

TEST_CASE("RefinableMesh: every face after splits lies in the original face it names", "[mesh]") {
  PolygonSoup soup = shapes::icosphere(2);
  for (std::size_t f = 0; f < soup.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) soup.corner_normals.push_back(Eigen::Vector3d(0, k, 2.0 * f + 1));
  RefinableMesh m(soup);
  REQUIRE(m.file_normals());
  REQUIRE((m.file_normals()->normals[5][2] - Eigen::Vector3d(0, 2, 11).normalized()).norm() < 1e-15);
  const RefinableMesh copy = m;
  REQUIRE(copy.file_normals() == m.file_normals());  // shared, not copied

  auto check_containment = [&] {
    REQUIRE(m.num_original_faces() == static_cast<int>(soup.faces.size()));
    std::set<int> originals;
    for (int f = 0; f < m.num_faces(); ++f) {
      const int o = m.original_face(f);
      originals.insert(o);
      const auto& c = m.file_normals()->corners[o];
      REQUIRE(std::vector<int>(c.begin(), c.end()) == soup.faces[o]);
      const Eigen::Vector3d a = soup.points[c[0]], b = soup.points[c[1]], d = soup.points[c[2]];
      const Eigen::Vector3d n = (b - a).cross(d - a);
      for (int v : m.face_vertices(f)) {
        const Eigen::Vector3d p = m.position(v);
        // In the original triangle's plane, and inside it: the three
        // triangles towards p have the original's orientation.
        REQUIRE(std::abs((p - a).dot(n.normalized())) < 1e-12);
        REQUIRE((b - p).cross(d - p).dot(n) > -1e-12);
        REQUIRE((d - p).cross(a - p).dot(n) > -1e-12);
        REQUIRE((a - p).cross(b - p).dot(n) > -1e-12);
      }
    }
    REQUIRE(originals.size() == soup.faces.size());  // every original face is still covered
  };
  for (int k = 0; k < 40; ++k) m.split_edge((k * 37) % m.num_edges(), k % 2 ? 0.5 : 0.3);
  check_containment();
  // Undo some, split others (the faces' numbers are reused).
  for (int k = 0; k < 25; ++k) m.undo_split();
  for (int k = 0; k < 30; ++k) m.split_edge((k * 53 + 11) % m.num_edges(), 0.6);
  check_containment();
  while (m.num_splits() > 0) m.undo_split();
  for (int f = 0; f < m.num_faces(); ++f) REQUIRE(m.original_face(f) == f);
}

TEST_CASE("RefinableMesh: corner normals that do not match the triangles are refused", "[mesh]") {
  PolygonSoup soup = shapes::icosphere(1);
  soup.corner_normals.assign(3 * soup.faces.size() - 1, Eigen::Vector3d(0, 0, 1));
  REQUIRE_THROWS_AS(RefinableMesh(soup), std::invalid_argument);
}
