#include "quad/quad_layout_refinement.hpp"

#include "embed/polygon_soup.hpp"
#include "quad/patch_parametrization.hpp"
#include "quad/tutte_map.hpp"
#include "side_chains.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace quad {

namespace {

using embed::RefinableMesh;

/// Splits mesh edge {a, b} at fraction t from a, keeping the faces' patches;
/// returns the new vertex.
int split_between(embed::PathNetwork& net, int a, int b, double t) {
  RefinableMesh& mesh = net.mesh;
  const int h = mesh.find_halfedge(a, b);
  const int e = RefinableMesh::edge_of(h);
  const int along = RefinableMesh::halfedge_of(e);
  const int left = net.face_patch[mesh.face(along)], right = net.face_patch[mesh.face(RefinableMesh::twin(along))];
  const int m = mesh.split_edge(e, mesh.from_vertex(along) == a ? t : 1 - t);
  net.face_patch.push_back(left);   // beside the face of halfedge 2e
  net.face_patch.push_back(right);  // beside the face of halfedge 2e + 1
  return m;
}

/// Puts the point at half the length of a side chain on its path (a new
/// vertex unless a path vertex that is no landmark lies within a twentieth
/// of an edge); returns the vertex and the layout edge whose path holds it.
std::pair<int, int> insert_midpoint(embed::PathNetwork& net, const std::vector<OpenMesh::HalfedgeHandle>& chain,
                                    const std::vector<char>& is_landmark) {
  const auto& layout = net.layout_mesh();
  double total = 0;
  for (auto h : chain) total += net.path_length(layout.edge_handle(h).idx());
  double walked = 0;
  for (size_t j = 0; j < chain.size(); ++j) {
    const int edge = layout.edge_handle(chain[j]).idx();
    const std::vector<int> path = net.oriented_path(chain[j]);
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const double length = (net.mesh.position(path[i + 1]) - net.mesh.position(path[i])).norm();
      const bool last = j + 1 == chain.size() && i + 2 == path.size();
      if (walked + length < total / 2 && !last) {
        walked += length;
        continue;
      }
      const double t = std::clamp((total / 2 - walked) / length, 0.0, 1.0);
      if (t < 0.05 && !is_landmark[path[i]]) return {path[i], edge};
      if (t > 0.95 && !is_landmark[path[i + 1]]) return {path[i + 1], edge};
      const int m = split_between(net, path[i], path[i + 1], t);
      auto& stored = net.paths[edge];
      const auto at = std::find(stored.begin(), stored.end(), path[i]);
      const bool stored_forward = at + 1 != stored.end() && *(at + 1) == path[i + 1];
      stored.insert(stored_forward ? at + 1 : at, m);
      return {m, edge};
    }
  }
  throw std::logic_error("insert_midpoint: empty chain");
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The angle from direction `from` to direction `to`, counter-clockwise, in [0, 2 pi).
double counter_clockwise_angle(double from, double to) {
  const double a = std::fmod(to - from, 2 * M_PI);
  return a < 0 ? a + 2 * M_PI : a;
}

/// Cuts the straight segment from vertex `from` to vertex `to` of the map
/// `uv` into the mesh faces of patch `patch`: vertices on it join the path,
/// edges it crosses are split. Returns the path, from `from` to `to`.
std::vector<int> cut_segment(embed::PathNetwork& net, int patch, int from, int to,
                             std::unordered_map<int, Eigen::Vector2d>& uv) {
  RefinableMesh& mesh = net.mesh;
  const Eigen::Vector2d a = uv.at(from), b = uv.at(to), d = b - a;
  const double length = d.norm();
  struct Point {
    double s;
    int vertex;  // or -1: split edge {u, w} at t
    int u, w;
    double t;
  };
  std::vector<Point> points;
  std::vector<int> edges;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (net.face_patch[f] != patch) continue;
    int h = mesh.face_halfedge(f);
    for (int k = 0; k < 3; ++k, h = mesh.next(h)) edges.push_back(RefinableMesh::edge_of(h));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const double eps = 1e-9 * std::max(1.0, length);
  std::vector<char> on_segment(mesh.num_vertices(), 0);
  for (int e : edges)
    for (int v : {mesh.from_vertex(2 * e), mesh.to_vertex(2 * e)}) {
      if (v == from || v == to || on_segment[v]) continue;
      const Eigen::Vector2d p = uv.at(v) - a;
      const double s = p.dot(d) / (length * length);
      if (s > 0 && s < 1 && std::abs(cross(d, p)) / length < eps) {
        on_segment[v] = 1;
        points.push_back({s, v, -1, -1, 0});
      }
    }
  for (int e : edges) {
    const int u = mesh.from_vertex(2 * e), w = mesh.to_vertex(2 * e);
    if (u == from || u == to || w == from || w == to || on_segment[u] || on_segment[w]) continue;
    const Eigen::Vector2d pu = uv.at(u), pw = uv.at(w);
    const double cu = cross(d, pu - a), cw = cross(d, pw - a);
    if (!((cu < 0 && cw > 0) || (cu > 0 && cw < 0))) continue;
    const double t = cu / (cu - cw);
    const Eigen::Vector2d x = pu + t * (pw - pu);
    const double s = (x - a).dot(d) / (length * length);
    if (s > 0 && s < 1) points.push_back({s, -1, u, w, t});
  }
  std::sort(points.begin(), points.end(), [](const Point& p, const Point& q) { return p.s < q.s; });
  std::vector<int> path{from};
  for (const Point& p : points) {
    int v = p.vertex;
    if (v < 0) {
      v = split_between(net, p.u, p.w, p.t);
      uv[v] = (1 - p.t) * uv.at(p.u) + p.t * uv.at(p.w);
    }
    path.push_back(v);
  }
  path.push_back(to);
  for (size_t i = 0; i + 1 < path.size(); ++i)
    if (mesh.find_halfedge(path[i], path[i + 1]) == RefinableMesh::kInvalid)
      throw std::runtime_error("layout face " + std::to_string(patch) +
                               ": a spoke of its split into quads could not be cut into the mesh");
  return path;
}

}  // namespace

RefinedLayout refine_to_quads(const embed::PathNetwork& input) {
  const auto& layout = input.layout_mesh();
  const int num_v = static_cast<int>(layout.n_vertices());
  const int num_f = static_cast<int>(layout.n_faces());
  const detail::SideChains sides = detail::side_chains(layout);
  const int num_c = static_cast<int>(sides.halfedges.size());

  // Side midpoints first, so that the patches' boundaries hold them.
  embed::PathNetwork net = input;
  std::vector<char> is_landmark(net.mesh.num_vertices(), 0);
  for (int v : net.landmarks) is_landmark[v] = 1;
  std::vector<int> midpoint(num_c), midpoint_edge(num_c);
  for (int c = 0; c < num_c; ++c) {
    std::tie(midpoint[c], midpoint_edge[c]) = insert_midpoint(net, sides.halfedges[c], is_landmark);
    is_landmark.resize(net.mesh.num_vertices(), 0);
    is_landmark[midpoint[c]] = 1;
  }
  {
    // Floater's condition for the face maps (no edge inside a face between two of its boundary vertices).
    PatchMesh pm = make_patch_mesh(net);
    net.mesh = std::move(pm.mesh);
    net.face_patch = std::move(pm.face_patch);
  }

  // Per face: its map onto the regular polygon of its corners, a centre and
  // the spokes to its sides' midpoints.
  RefinedLayout refined;
  embed::PolygonSoup soup;
  for (int v = 0; v < num_v; ++v) soup.points.push_back(net.mesh.position(net.landmarks[v]));
  for (int c = 0; c < num_c; ++c) soup.points.push_back(net.mesh.position(midpoint[c]));
  std::vector<int> centre(num_f);
  std::map<std::pair<int, int>, std::vector<int>> spoke_path;  // (face, chain) -> centre .. midpoint
  std::vector<int> face_quad(net.mesh.num_faces(), -1);       // refined face of each mesh face, filled below
  std::vector<std::vector<int>> quads;
  for (int f = 0; f < num_f; ++f) {
    std::vector<int> corner_index;
    const std::vector<int> loop = net.patch_boundary(f, &corner_index);
    std::vector<OpenMesh::HalfedgeHandle> hs;
    for (auto h : layout.fh_range(layout.face_handle(f))) hs.push_back(h);
    std::vector<int> corners;  // positions in hs of the corners
    for (size_t k = 0; k < hs.size(); ++k)
      if (detail::is_corner(layout, layout.from_vertex_handle(hs[k]))) corners.push_back(static_cast<int>(k));
    const int m = static_cast<int>(corners.size());
    std::vector<int> corner_at;
    for (int k : corners) corner_at.push_back(corner_index[k]);
    const std::vector<Eigen::Vector2d> loop_uv = place_on_polygon(net.mesh, loop, corner_at, regular_polygon(m));
    std::vector<int> faces;
    for (int t = 0; t < net.mesh.num_faces(); ++t)
      if (net.face_patch[t] == f) faces.push_back(t);
    const DiskMap map = map_disk(net.mesh, faces, loop, loop_uv);
    if (map.folded > 0)
      throw std::runtime_error("layout face " + std::to_string(f) + ": its map onto a polygon folds " +
                               std::to_string(map.folded) + " triangles");
    if (static_cast<int>(map.vertices.size()) == map.num_boundary)
      throw std::runtime_error("layout face " + std::to_string(f) + " holds no mesh vertex for its centre");
    std::unordered_map<int, Eigen::Vector2d> uv;
    int best = -1;
    for (size_t i = 0; i < map.vertices.size(); ++i) {
      uv[map.vertices[i]] = map.uv[i];
      if (static_cast<int>(i) >= map.num_boundary && (best < 0 || map.uv[i].norm() < map.uv[best].norm()))
        best = static_cast<int>(i);
    }
    centre[f] = map.vertices[best];
    soup.points.push_back(net.mesh.position(centre[f]));  // V + C + f, in face order
    std::vector<double> angle(m);
    for (int k = 0; k < m; ++k) {
      const int chain = sides.chain_of_halfedge[hs[corners[k]].idx()];
      spoke_path[{f, chain}] = cut_segment(net, f, centre[f], midpoint[chain], uv);
      const Eigen::Vector2d d = uv.at(midpoint[chain]) - uv.at(centre[f]);
      angle[k] = std::atan2(d.y(), d.x());
    }
    // Mesh faces to the quad of the corner whose sector (between the
    // spokes to the previous side's midpoint and to its own) holds them.
    const int first_quad = static_cast<int>(quads.size());
    face_quad.resize(net.mesh.num_faces(), -1);
    for (int t = 0; t < net.mesh.num_faces(); ++t) {
      if (net.face_patch[t] != f) continue;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (int v : net.mesh.face_vertices(t)) c += uv.at(v) / 3;
      const double a = std::atan2(c.y() - uv.at(centre[f]).y(), c.x() - uv.at(centre[f]).x());
      for (int k = 0; k < m; ++k) {
        const double from = angle[(k + m - 1) % m];
        if (counter_clockwise_angle(from, a) < counter_clockwise_angle(from, angle[k])) {
          face_quad[t] = first_quad + k;
          break;
        }
      }
      if (face_quad[t] < 0)
        throw std::runtime_error("layout face " + std::to_string(f) + ": a triangle lies in no quad of its split");
    }
    // The quads: corner k, its side's vertices up to the midpoint, the
    // midpoint, the centre, the previous side's midpoint and its vertices on.
    for (int k = 0; k < m; ++k) {
      std::vector<int> quad;
      auto walk_side = [&](int side, bool first_half) {
        const int chain = sides.chain_of_halfedge[hs[corners[side]].idx()];
        const int end = side + 1 < m ? corners[side + 1] : static_cast<int>(hs.size());
        bool past_midpoint = false;
        for (int i = corners[side]; i < end; ++i) {
          const int v = layout.from_vertex_handle(hs[i]).idx();
          if (i > corners[side] && (first_half != past_midpoint)) quad.push_back(v);
          if (layout.edge_handle(hs[i]).idx() == midpoint_edge[chain]) {
            past_midpoint = true;
            if (first_half) return;
          }
        }
      };
      const int prev = (k + m - 1) % m;
      const int chain = sides.chain_of_halfedge[hs[corners[k]].idx()];
      const int prev_chain = sides.chain_of_halfedge[hs[corners[prev]].idx()];
      quad.push_back(layout.from_vertex_handle(hs[corners[k]]).idx());
      walk_side(k, true);
      quad.push_back(num_v + chain);
      quad.push_back(num_v + num_c + f);
      quad.push_back(num_v + prev_chain);
      walk_side(prev, false);
      quads.push_back(quad);
      refined.input_face.push_back(f);
    }
  }
  soup.faces = quads;
  refined.layout = std::make_unique<embed::LayoutMesh>(embed::make_layout_mesh(soup));
  refined.num_chains = num_c;
  const embed::LayoutMesh& out = *refined.layout;

  // The refined network: every new edge's path, oriented along halfedge 0.
  embed::PathNetwork& result = refined.network;
  result.layout = refined.layout.get();
  result.landmarks = net.landmarks;
  result.landmarks.insert(result.landmarks.end(), midpoint.begin(), midpoint.end());
  result.landmarks.insert(result.landmarks.end(), centre.begin(), centre.end());
  std::map<std::pair<int, int>, std::vector<int>> piece;  // (from node, to node) -> mesh path
  for (auto l_e : layout.edges()) {
    const auto h = layout.halfedge_handle(l_e, 0);
    const int a = layout.from_vertex_handle(h).idx(), b = layout.to_vertex_handle(h).idx();
    const std::vector<int>& path = net.paths[l_e.idx()];
    const int chain = sides.chain_of_halfedge[h.idx()];
    if (midpoint_edge[chain] != l_e.idx()) {
      piece[{a, b}] = path;
      continue;
    }
    const auto at = std::find(path.begin(), path.end(), midpoint[chain]);
    piece[{a, num_v + chain}] = std::vector<int>(path.begin(), at + 1);
    piece[{num_v + chain, b}] = std::vector<int>(at, path.end());
  }
  for (const auto& [key, path] : spoke_path) piece[{num_v + num_c + key.first, num_v + key.second}] = path;
  result.paths.assign(out.n_edges(), {});
  for (auto l_e : out.edges()) {
    const auto h = out.halfedge_handle(l_e, 0);
    const int a = out.from_vertex_handle(h).idx(), b = out.to_vertex_handle(h).idx();
    if (auto it = piece.find({a, b}); it != piece.end()) {
      result.paths[l_e.idx()] = it->second;
    } else if (auto back = piece.find({b, a}); back != piece.end()) {
      result.paths[l_e.idx()].assign(back->second.rbegin(), back->second.rend());
    } else {
      throw std::logic_error("refine_to_quads: no path for a refined edge");
    }
  }
  result.mesh = std::move(net.mesh);
  result.face_patch = std::move(face_quad);
  result.face_patch.resize(result.mesh.num_faces(), -1);
  return refined;
}

}  // namespace quad
