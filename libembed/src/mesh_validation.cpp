#include "embed/mesh_validation.hpp"

#include "embed/errors.hpp"
#include "disjoint_sets.hpp"
#include "embed/polygon_soup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace embed {

namespace {

std::uint64_t key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

[[noreturn]] void refuse(const PolygonSoup& soup, const std::string& what,
                         const std::string& problem) {
  throw InputError(soup.source + ": " + what + ": " + problem);
}

using detail::DisjointSets;

}  // namespace

SurfaceTopology check_surface(const PolygonSoup& soup, const std::string& what) {
  const int nv = static_cast<int>(soup.points.size());
  const int nf = static_cast<int>(soup.faces.size());
  if (nv == 0 || nf == 0) refuse(soup, what, "contains no faces");
  for (int v = 0; v < nv; ++v) {
    if (!soup.points[v].allFinite())
      refuse(soup, what, "vertex " + std::to_string(v) + " has a non-finite coordinate");
    // Beyond this, squared lengths overflow and areas cannot be judged.
    if (soup.points[v].cwiseAbs().maxCoeff() > 1e100)
      refuse(soup, what, "vertex " + std::to_string(v) + " has a coordinate larger than 1e100 in magnitude");
  }

  // Undirected edge use first: a third face on an edge is non-manifold,
  // whatever the orientations of the faces.
  {
    std::unordered_map<std::uint64_t, int> uses;
    uses.reserve(static_cast<size_t>(nf) * 4);
    for (int f = 0; f < nf; ++f) {
      const auto& face = soup.faces[f];
      const int n = static_cast<int>(face.size());
      for (int k = 0; k < n; ++k) {
        const int a = face[k], b = face[(k + 1) % n];
        if (a < 0 || a >= nv || b < 0 || b >= nv) continue;  // reported below
        if (++uses[key(std::min(a, b), std::max(a, b))] == 3)
          refuse(soup, what, "non-manifold edge (" + std::to_string(std::min(a, b)) + ", " +
                                 std::to_string(std::max(a, b)) + "): used by three or more faces (e.g. face " +
                                 std::to_string(f) + ")");
      }
    }
  }
  // Two faces on the same corners (in any order) form a pillow or a duplicate.
  {
    std::unordered_map<std::string, int> face_of_corners;
    for (int f = 0; f < nf; ++f) {
      std::vector<int> corners = soup.faces[f];
      std::sort(corners.begin(), corners.end());
      std::string k(reinterpret_cast<const char*>(corners.data()), corners.size() * sizeof(int));
      auto [it, inserted] = face_of_corners.emplace(std::move(k), f);
      if (!inserted)
        refuse(soup, what, "faces " + std::to_string(it->second) + " and " + std::to_string(f) +
                               " have the same corners");
    }
  }
  // Directed edge -> face. A second face on the same directed edge now means
  // a flipped neighbour.
  std::unordered_map<std::uint64_t, int> face_of_directed;
  face_of_directed.reserve(static_cast<size_t>(nf) * 4);
  std::vector<int> valence(nv, 0);
  for (int f = 0; f < nf; ++f) {
    const auto& face = soup.faces[f];
    const int n = static_cast<int>(face.size());
    if (n < 3) refuse(soup, what, "face " + std::to_string(f) + " has fewer than 3 corners");
    for (int k = 0; k < n; ++k) {
      const int a = face[k];
      if (a < 0 || a >= nv)
        refuse(soup, what, "face " + std::to_string(f) + " refers to missing vertex " + std::to_string(a));
      for (int l = k + 1; l < n; ++l)
        if (face[l] == a)
          refuse(soup, what, "face " + std::to_string(f) + " uses vertex " + std::to_string(a) + " twice");
      ++valence[a];
    }
    for (int k = 0; k < n; ++k) {
      const int a = face[k], b = face[(k + 1) % n];
      auto [it, inserted] = face_of_directed.emplace(key(a, b), f);
      if (!inserted) {
        std::ostringstream msg;
        msg << "faces " << it->second << " and " << f << " are oriented inconsistently across edge (" << a
            << ", " << b << ") (or the surface is non-orientable)";
        refuse(soup, what, msg.str());
      }
    }
  }
  for (int v = 0; v < nv; ++v)
    if (valence[v] == 0)
      refuse(soup, what, "vertex " + std::to_string(v) + " is not used by any face");

  // Vertex manifoldness: the faces around each vertex must form one fan.
  // Link of v: for each corner (prev, v, next) the link edge next -> prev
  // (counter-clockwise around v). One fan = one chain or one cycle.
  std::vector<std::vector<std::pair<int, int>>> link(nv);
  SurfaceTopology topo;
  topo.num_vertices = nv;
  topo.num_faces = nf;
  int directed = 0;
  for (const auto& face : soup.faces) {
    const int n = static_cast<int>(face.size());
    directed += n;
    for (int k = 0; k < n; ++k)
      link[face[k]].push_back({face[(k + 1) % n], face[(k + n - 1) % n]});
  }
  int boundary_halfedges = 0;
  for (const auto& [k, f] : face_of_directed) {
    (void)f;
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
    if (!face_of_directed.count(key(b, a))) ++boundary_halfedges;
  }
  topo.num_edges = (directed + boundary_halfedges) / 2;
  for (int v = 0; v < nv; ++v) {
    const auto& l = link[v];
    std::unordered_map<int, int> succ;
    std::unordered_map<int, int> has_pred;
    for (auto [x, y] : l) {
      succ[x] = y;
      has_pred[y] = 1;
    }
    int start = l.front().first;
    int open_starts = 0;
    for (auto [x, y] : l)
      if (!has_pred.count(x)) {
        start = x;
        ++open_starts;
      }
    size_t walked = 0;
    int x = start;
    while (walked < l.size()) {
      auto it = succ.find(x);
      if (it == succ.end()) break;
      x = it->second;
      ++walked;
      if (x == start) break;
    }
    if (open_starts > 1 || walked != l.size())
      refuse(soup, what, "non-manifold vertex " + std::to_string(v) +
                             ": its faces form more than one fan (pinched surface)");
  }

  // Boundary loops: boundary halfedges b->a (twins missing), chained head to tail.
  {
    std::unordered_map<int, int> boundary_next;
    for (const auto& [k, f] : face_of_directed) {
      (void)f;
      const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
      if (!face_of_directed.count(key(b, a))) boundary_next[b] = a;
    }
    std::unordered_map<int, bool> seen;
    for (const auto& [start, unused] : boundary_next) {
      (void)unused;
      if (seen[start]) continue;
      ++topo.num_boundary_loops;
      int x = start;
      while (!seen[x]) {
        seen[x] = true;
        x = boundary_next.at(x);
      }
    }
  }

  DisjointSets sets(nv);
  for (const auto& face : soup.faces)
    for (size_t k = 1; k < face.size(); ++k) sets.unite(face[0], face[k]);
  int components = 0;
  for (int v = 0; v < nv; ++v) components += sets.find(v) == v;
  if (components > 1)
    refuse(soup, what, "has " + std::to_string(components) +
                           " connected components; exactly one is required");
  return topo;
}

namespace {
void require_simply_connected(const PolygonSoup& soup, const std::string& what,
                              const SurfaceTopology& topo) {
  if (topo.num_boundary_loops > 1)
    refuse(soup, what, "has " + std::to_string(topo.num_boundary_loops) +
                           " boundary loops; only closed genus-0 surfaces and disks are supported");
  if (topo.genus() != 0)
    refuse(soup, what, "has genus " + std::to_string(topo.genus()) + " (Euler characteristic " +
                           std::to_string(topo.euler_characteristic()) +
                           "); only genus 0 (sphere or disk) is supported");
}
}  // namespace

SurfaceTopology validate_target(const PolygonSoup& soup) {
  for (size_t f = 0; f < soup.faces.size(); ++f)
    if (soup.faces[f].size() != 3)
      refuse(soup, "target", "face " + std::to_string(f) + " has " +
                                 std::to_string(soup.faces[f].size()) +
                                 " corners; the target must be a triangle mesh");
  const SurfaceTopology topo = check_surface(soup, "target");
  require_simply_connected(soup, "target", topo);

  Eigen::Vector3d lo = soup.points[0], hi = soup.points[0];
  for (const auto& p : soup.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Judge areas in coordinates scaled to a unit bounding box, so that the
  // test does not depend on the model's units (nor under- or overflow).
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) refuse(soup, "target", "all vertices coincide");
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  auto unit = [&](int v) -> Eigen::Vector3d { return (soup.points[v] - center) / extent; };
  double volume6 = 0;
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    const Eigen::Vector3d a = unit(soup.faces[f][0]), b = unit(soup.faces[f][1]), c = unit(soup.faces[f][2]);
    // Exact zeros and areas lost in rounding alike.
    if ((b - a).cross(c - a).norm() <= 1e-14)
      refuse(soup, "target", "face " + std::to_string(f) + " is degenerate (zero area)");
    volume6 += a.dot(b.cross(c));
  }
  if (topo.is_closed() && volume6 < 0)
    refuse(soup, "target", "faces are oriented inward (negative enclosed volume); "
                           "reverse the face orientation so that normals point outward");
  return topo;
}

SurfaceTopology validate_layout(const PolygonSoup& soup) {
  const SurfaceTopology topo = check_surface(soup, "layout");
  require_simply_connected(soup, "layout", topo);
  return topo;
}

}  // namespace embed
