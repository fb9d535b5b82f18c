#include "embed/layout_decimation.hpp"

#include "embed/errors.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <tuple>

namespace embed {

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using DecimationMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

/// Fewest vertices a triangulation of a closed surface can have: 4 for a
/// sphere, Heawood's bound ceil((7 + sqrt(1 + 48 g)) / 2) for genus g, which
/// is exact except for genus 2 (10; Jungerman and Ringel 1980). With
/// boundary, 3 (a disk; other bordered surfaces are left to the decimation).
/// Passes over all edges for the Delaunay flips: the triangles are straight
/// in space, not on one fixed surface, so flips might cycle; this bounds them.
constexpr int kMaxDelaunayPasses = 100;

int minimum_vertices(const SurfaceTopology& t) {
  if (!t.is_closed()) return 3;
  const int g = t.genus();
  if (g <= 0) return 4;
  if (g == 2) return 10;
  return static_cast<int>(std::ceil((7 + std::sqrt(1.0 + 48.0 * g)) / 2 - 1e-9));
}

/// Edge-path distance to the nearest landmark and which landmark that is.
void nearest_landmarks(const DecimationMesh& mesh, const std::vector<int>& landmarks, std::vector<double>& distance,
                       std::vector<int>& region) {
  distance.assign(mesh.n_vertices(), std::numeric_limits<double>::infinity());
  region.assign(mesh.n_vertices(), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (int i = 0; i < static_cast<int>(landmarks.size()); ++i) {
    distance[landmarks[i]] = 0;
    region[landmarks[i]] = i;
    queue.push({0.0, landmarks[i]});
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    const auto vh = mesh.vertex_handle(v);
    for (auto wh : mesh.vv_range(vh)) {
      const double dw = d + (mesh.point(wh) - mesh.point(vh)).norm();
      if (dw < distance[wh.idx()]) {
        distance[wh.idx()] = dw;
        region[wh.idx()] = region[v];
        queue.push({dw, wh.idx()});
      }
    }
  }
}

/// Moving the start of `h` onto its end leaves every changed triangle
/// facing the way the surface faces at its corners (`normals`: the input
/// mesh's vertex normals) and none (nearly) flat. Judged against the surface
/// rather than the triangle before the move, because late collapses change
/// large triangles whose earlier shape says little about the surface.
bool keeps_orientation(const DecimationMesh& mesh, const std::vector<OpenMesh::Vec3d>& normals,
                       DecimationMesh::HalfedgeHandle h) {
  const auto from = mesh.from_vertex_handle(h), to = mesh.to_vertex_handle(h);
  for (auto f : mesh.vf_range(from)) {
    std::array<OpenMesh::Vec3d, 3> corner;
    OpenMesh::Vec3d surface_normal(0, 0, 0);
    int k = 0;
    bool removed = false;
    for (auto v : mesh.fv_range(f)) {
      if (v == to) removed = true;
      const auto moved = v == from ? to : v;
      corner[k++] = mesh.point(moved);
      surface_normal += normals[moved.idx()];
    }
    if (removed) continue;  // the two triangles on the collapsed edge disappear
    const auto n = OpenMesh::cross(corner[1] - corner[0], corner[2] - corner[0]);
    double longest = 0;
    for (int i = 0; i < 3; ++i) longest = std::max(longest, (corner[(i + 1) % 3] - corner[i]).sqrnorm());
    if (OpenMesh::dot(n, surface_normal) <= 0 || n.norm() <= 1e-9 * longest) return false;
  }
  return true;
}

}  // namespace

SurfaceTopology check_decimation_input(const PolygonSoup& soup) {
  const SurfaceTopology topology = check_surface(soup, "mesh");
  for (std::size_t f = 0; f < soup.faces.size(); ++f)
    if (soup.faces[f].size() != 3)
      throw InputError(soup.source + ": face " + std::to_string(f) + " has " + std::to_string(soup.faces[f].size()) +
                       " corners; a layout is decimated from a triangle mesh");
  return topology;
}

LayoutDecimationResult decimate_to_landmarks(const PolygonSoup& soup, const std::vector<int>& landmarks) {
  const SurfaceTopology topology = check_decimation_input(soup);
  const int needed = minimum_vertices(topology);
  if (static_cast<int>(landmarks.size()) < needed)
    throw InputError(soup.source + ": " + std::to_string(landmarks.size()) + " landmarks are too few: a " +
                     (topology.is_closed() ? "closed surface of genus " + std::to_string(topology.genus())
                                           : std::string("surface with boundary")) +
                     " needs at least " + std::to_string(needed) + " vertices");

  DecimationMesh mesh;
  for (const auto& p : soup.points) mesh.add_vertex({p.x(), p.y(), p.z()});
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& c = soup.faces[f];
    if (!mesh.add_face(mesh.vertex_handle(c[0]), mesh.vertex_handle(c[1]), mesh.vertex_handle(c[2])).is_valid())
      throw InputError(soup.source + ": face " + std::to_string(f) + " cannot be added to a manifold mesh");
  }
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_halfedge_status();
  mesh.request_face_status();

  // Unit area-weighted vertex normals of the input surface.
  std::vector<OpenMesh::Vec3d> normals(mesh.n_vertices(), OpenMesh::Vec3d(0, 0, 0));
  for (auto f : mesh.faces()) {
    std::vector<OpenMesh::Vec3d> p;
    for (auto v : mesh.fv_range(f)) p.push_back(mesh.point(v));
    const auto n = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
    for (auto v : mesh.fv_range(f)) normals[v.idx()] += n;
  }
  for (auto& n : normals) n.normalize_cond();

  std::vector<double> distance;
  std::vector<int> region;
  nearest_landmarks(mesh, landmarks, distance, region);
  std::vector<char> is_landmark(mesh.n_vertices(), 0);
  for (int v : landmarks) is_landmark[v] = 1;

  // Farthest first, so that each landmark's region shrinks onto it from its
  // rim and the regions' adjacency becomes the layout's connectivity.
  std::vector<int> pending;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
    if (!is_landmark[v]) pending.push_back(v);
  std::sort(pending.begin(), pending.end(), [&](int a, int b) {
    return std::tie(distance[b], a) < std::tie(distance[a], b);
  });

  LayoutDecimationResult result;
  // Candidate targets of collapsing v: its own region first, nearest to
  // the landmark first.
  auto candidates = [&](int v) {
    std::vector<DecimationMesh::HalfedgeHandle> out;
    for (auto h : mesh.voh_range(mesh.vertex_handle(v))) out.push_back(h);
    auto key = [&](DecimationMesh::HalfedgeHandle h) {
      const int w = mesh.to_vertex_handle(h).idx();
      return std::make_tuple(region[w] != region[v], distance[w], w);
    };
    std::sort(out.begin(), out.end(), [&](auto a, auto b) { return key(a) < key(b); });
    return out;
  };
  auto collapse_checked = [&](int v) {
    for (auto h : candidates(v))
      if (mesh.is_collapse_ok(h) && keeps_orientation(mesh, normals, h)) {
        mesh.collapse(h);
        ++result.collapses;
        return true;
      }
    return false;
  };
  // When every checked collapse is refused (coarse triangles spanning
  // fingers or ears rarely face the way the surface does at all three
  // corners), the orientation test is only preferred, and edge flips in v's
  // star lower its valence until the link condition allows a collapse (a
  // valence-3 vertex always can, unless the mesh is a tetrahedron).
  auto collapse_forced = [&](int v) {
    for (;;) {
      DecimationMesh::HalfedgeHandle chosen;
      bool chosen_oriented = false;
      for (auto h : candidates(v)) {
        if (!mesh.is_collapse_ok(h)) continue;
        const bool oriented = keeps_orientation(mesh, normals, h);
        if (!chosen.is_valid() || (oriented && !chosen_oriented)) chosen = h, chosen_oriented = oriented;
        if (oriented) break;
      }
      if (chosen.is_valid()) {
        mesh.collapse(chosen);
        ++result.collapses;
        if (!chosen_oriented) ++result.unoriented_collapses;
        return true;
      }
      DecimationMesh::EdgeHandle flip;
      double shortest = std::numeric_limits<double>::infinity();
      for (auto h : mesh.voh_range(mesh.vertex_handle(v))) {
        const auto e = mesh.edge_handle(h);
        if (!mesh.is_flip_ok(e)) continue;
        const auto a = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
        const auto b = mesh.to_vertex_handle(mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h)));
        const double length = (mesh.point(a) - mesh.point(b)).norm();
        if (length < shortest) shortest = length, flip = e;
      }
      if (!flip.is_valid()) return false;
      mesh.flip(flip);
      ++result.flips;
    }
  };
  // A refused vertex may become collapsible once its neighbours are gone,
  // so retry until a whole pass makes no progress; only then force.
  while (!pending.empty()) {
    std::vector<int> stuck;
    for (int v : pending)
      if (!collapse_checked(v)) stuck.push_back(v);
    if (stuck.size() == pending.size()) {
      const int v = stuck.front();
      if (!collapse_forced(v))
        throw InputError(soup.source + ": cannot decimate to the " + std::to_string(landmarks.size()) +
                         " landmarks: " + std::to_string(stuck.size()) + " other vertices are left (e.g. vertex " +
                         std::to_string(v) + ", nearest to landmark " + std::to_string(region[v]) +
                         ") and neither a collapse nor an edge flip keeps the link condition; add landmarks "
                         "there or spread them more evenly");
      stuck.erase(stuck.begin());
    }
    pending = std::move(stuck);
  }

  // Forced collapses leave landmarks of high valence (13 on homer with 24
  // farthest points), whose quads and paths crowd round them. Flipping each
  // edge whose opposite angles sum to more than pi (towards the Delaunay
  // triangulation of the landmarks) spreads the valences, where the two new
  // triangles face the surface as the collapses' do.
  auto angle_at = [&](DecimationMesh::VertexHandle apex, DecimationMesh::VertexHandle a,
                      DecimationMesh::VertexHandle b) {
    const auto u = mesh.point(a) - mesh.point(apex), w = mesh.point(b) - mesh.point(apex);
    return std::atan2(OpenMesh::cross(u, w).norm(), OpenMesh::dot(u, w));
  };
  auto faces_surface = [&](DecimationMesh::VertexHandle a, DecimationMesh::VertexHandle b,
                           DecimationMesh::VertexHandle c) {
    const auto n = OpenMesh::cross(mesh.point(b) - mesh.point(a), mesh.point(c) - mesh.point(a));
    const auto surface_normal = normals[a.idx()] + normals[b.idx()] + normals[c.idx()];
    double longest = 0;
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}})
      longest = std::max(longest, (mesh.point(q) - mesh.point(p)).sqrnorm());
    return OpenMesh::dot(n, surface_normal) > 0 && n.norm() > 1e-9 * longest;
  };
  for (int pass = 0; pass < kMaxDelaunayPasses; ++pass) {
    int flipped = 0;
    for (auto e : mesh.edges()) {
      if (mesh.status(e).deleted() || mesh.is_boundary(e) || !mesh.is_flip_ok(e)) continue;
      const auto h = mesh.halfedge_handle(e, 0);
      const auto a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
      const auto c = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
      const auto d = mesh.to_vertex_handle(mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h)));
      if (angle_at(c, a, b) + angle_at(d, b, a) <= M_PI + 1e-9) continue;
      if (!faces_surface(a, d, c) || !faces_surface(d, b, c)) continue;
      mesh.flip(e);
      ++flipped;
      ++result.delaunay_flips;
    }
    if (flipped == 0) break;
  }

  std::vector<int> layout_index(mesh.n_vertices(), -1);
  for (int i = 0; i < static_cast<int>(landmarks.size()); ++i) {
    layout_index[landmarks[i]] = i;
    result.layout.points.push_back(soup.points[landmarks[i]]);
  }
  for (auto f : mesh.all_faces()) {
    if (mesh.status(f).deleted()) continue;
    std::vector<int> corners;
    for (auto v : mesh.fv_range(f)) corners.push_back(layout_index[v.idx()]);
    result.layout.faces.push_back(corners);
  }
  for (const auto& face : result.layout.faces) {
    const auto& p = result.layout.points;
    const Eigen::Vector3d n = (p[face[1]] - p[face[0]]).cross(p[face[2]] - p[face[0]]);
    OpenMesh::Vec3d surface_normal(0, 0, 0);
    for (int i : face) surface_normal += normals[landmarks[i]];
    if (n.dot(Eigen::Vector3d(surface_normal[0], surface_normal[1], surface_normal[2])) <= 0)
      ++result.opposed_triangles;
  }
  result.layout.source = soup.source + " (decimated to its landmarks)";
  // The collapses keep a manifold of the same topology by construction; a
  // failure here is a bug, not bad input.
  try {
    result.topology = check_surface(result.layout, "layout");
  } catch (const InputError& e) {
    throw std::logic_error(std::string("decimation produced an invalid layout: ") + e.what());
  }
  if (result.topology.euler_characteristic() != topology.euler_characteristic() ||
      result.topology.num_boundary_loops != topology.num_boundary_loops)
    throw std::logic_error("decimation changed the topology");
  return result;
}

}  // namespace embed
