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

/// Puts the point at arc fraction `fraction` of a side chain on its path (a
/// new vertex unless a path vertex that is no landmark lies within a
/// twentieth of an edge); returns the vertex and the layout edge whose path
/// holds it.
std::pair<int, int> insert_split_point(embed::PathNetwork& net, const std::vector<OpenMesh::HalfedgeHandle>& chain,
                                       double fraction, const std::vector<char>& is_landmark) {
  const auto& layout = net.layout_mesh();
  double total = 0;
  for (auto h : chain) total += net.path_length(layout.edge_handle(h).idx());
  const double goal = fraction * total;
  double walked = 0;
  for (size_t j = 0; j < chain.size(); ++j) {
    const int edge = layout.edge_handle(chain[j]).idx();
    const std::vector<int> path = net.oriented_path(chain[j]);
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const double length = (net.mesh.position(path[i + 1]) - net.mesh.position(path[i])).norm();
      const bool last = j + 1 == chain.size() && i + 2 == path.size();
      if (walked + length < goal && !last) {
        walked += length;
        continue;
      }
      const double t = std::clamp((goal - walked) / length, 0.0, 1.0);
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
  throw std::logic_error("insert_split_point: empty chain");
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// How far from the mesh vertex nearest a split face's centre (in the
/// regular polygon's circumradii) its centre point may go for a flatter
/// vertex. At 0.1 the inverted quads of compare-quads' 25 cases went
/// 51 -> 38, all on make-layout templates; at 0.25 the centres' quads
/// sheared more (docs/BENCHMARKS.md).
constexpr double kCentreReach = 0.1;

/// The least cosine between vertex v's normal and the normals of its faces:
/// 1 where the surface is flat round it, low on a crease or a tip.
double flatness(const RefinableMesh& mesh, int v) {
  const Eigen::Vector3d normal = mesh.vertex_normal(v).normalized();
  double least = 1;
  const int first = mesh.out_halfedge(v);
  int h = first;
  do {
    if (mesh.face(h) != RefinableMesh::kInvalid)
      least = std::min(least, normal.dot(mesh.face_area_normal(mesh.face(h)).normalized()));
    h = mesh.ccw_rotated(h);
  } while (h != first);
  return least;
}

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

RefinedLayout refine_to_quads(const embed::PathNetwork& input, const std::vector<char>& split_face,
                              const std::vector<double>& chain_fraction) {
  const auto& layout = input.layout_mesh();
  const int num_v = static_cast<int>(layout.n_vertices());
  const int num_f = static_cast<int>(layout.n_faces());
  const detail::SideChains sides = detail::side_chains(layout);
  const int num_c = static_cast<int>(sides.halfedges.size());
  const detail::PieceIds pieces(layout, sides);

  // Split points first, so that the patches' boundaries hold them.
  embed::PathNetwork net = input;
  std::vector<char> is_landmark(net.mesh.num_vertices(), 0);
  for (int v : net.landmarks) is_landmark[v] = 1;
  RefinedLayout refined;
  refined.split_point.assign(num_c, -1);
  refined.centre.assign(num_f, -1);
  std::vector<int> split_vertex(num_c, -1), split_edge(num_c, -1);  // mesh vertex, input layout edge
  embed::PolygonSoup soup;
  for (int v = 0; v < num_v; ++v) soup.points.push_back(net.mesh.position(net.landmarks[v]));
  std::vector<int> landmarks = net.landmarks;
  for (int c = 0; c < num_c; ++c) {
    if (!(chain_fraction[c] > 0 && chain_fraction[c] < 1)) continue;
    std::tie(split_vertex[c], split_edge[c]) = insert_split_point(net, sides.halfedges[c], chain_fraction[c], is_landmark);
    is_landmark.resize(net.mesh.num_vertices(), 0);
    is_landmark[split_vertex[c]] = 1;
    refined.split_point[c] = static_cast<int>(soup.points.size());
    soup.points.push_back(net.mesh.position(split_vertex[c]));
    landmarks.push_back(split_vertex[c]);
  }
  {
    // Floater's condition for the face maps (no edge inside a face between two of its boundary vertices).
    PatchMesh pm = make_patch_mesh(net);
    net.mesh = std::move(pm.mesh);
    net.face_patch = std::move(pm.face_patch);
  }

  // Per split face: its map onto the regular polygon of its corners, a
  // centre and the spokes to its sides' split points. Per face, the quads.
  std::map<std::pair<int, int>, std::vector<int>> spoke_path;  // (face, chain) -> centre .. split point
  std::vector<int> face_quad(net.mesh.num_faces(), -1);       // refined face of each mesh face
  std::vector<std::vector<int>> quads;
  for (int f = 0; f < num_f; ++f) {
    std::vector<OpenMesh::HalfedgeHandle> hs;
    for (auto h : layout.fh_range(layout.face_handle(f))) hs.push_back(h);
    std::vector<int> corners;  // positions in hs of the corners
    for (size_t k = 0; k < hs.size(); ++k)
      if (detail::is_corner(layout, layout.from_vertex_handle(hs[k]))) corners.push_back(static_cast<int>(k));
    const int m = static_cast<int>(corners.size());
    auto chain_of_side = [&](int k) { return sides.chain_of_halfedge[hs[corners[k]].idx()]; };
    if (!split_face[f]) {
      // The face itself, its sides' split points (made by split neighbours) in its loop.
      std::vector<int> quad;
      std::array<int, 4> corner_ids{};
      int next_corner = 0;
      std::rotate(hs.begin(), hs.begin() + corners[0], hs.end());
      for (auto h : hs) {
        const int v = layout.from_vertex_handle(h).idx();
        if (detail::is_corner(layout, layout.from_vertex_handle(h))) corner_ids.at(next_corner++) = v;
        quad.push_back(v);
        const int chain = sides.chain_of_halfedge[h.idx()];
        if (split_edge[chain] == layout.edge_handle(h).idx()) quad.push_back(refined.split_point[chain]);
      }
      for (int t = 0; t < net.mesh.num_faces(); ++t)
        if (net.face_patch[t] == f) face_quad[t] = static_cast<int>(quads.size());
      quads.push_back(quad);
      refined.corners.push_back(corner_ids);
      refined.input_face.push_back(f);
      continue;
    }
    std::vector<int> corner_index;
    const std::vector<int> loop = net.patch_boundary(f, &corner_index);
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
    int nearest = -1;
    for (size_t i = 0; i < map.vertices.size(); ++i) {
      uv[map.vertices[i]] = map.uv[i];
      if (static_cast<int>(i) >= map.num_boundary && (nearest < 0 || map.uv[i].norm() < map.uv[nearest].norm()))
        nearest = static_cast<int>(i);
    }
    // The centre becomes a valence-m corner of the quad mesh; on a crease
    // its quads fold however the relaxation moves them (the penguin
    // template's inverted quads sat round two such centres). So of the
    // vertices near the polygon's centre, the flattest.
    int best = nearest;
    double best_flatness = flatness(net.mesh, map.vertices[nearest]);
    for (size_t i = map.num_boundary; i < map.vertices.size(); ++i) {
      if (map.uv[i].norm() > map.uv[nearest].norm() + kCentreReach) continue;
      const double f = flatness(net.mesh, map.vertices[i]);
      if (f > best_flatness) best = static_cast<int>(i), best_flatness = f;
    }
    const int centre_vertex = map.vertices[best];
    refined.centre[f] = static_cast<int>(soup.points.size());
    soup.points.push_back(net.mesh.position(centre_vertex));
    landmarks.push_back(centre_vertex);
    std::vector<double> angle(m);
    for (int k = 0; k < m; ++k) {
      const int chain = chain_of_side(k);
      spoke_path[{f, chain}] = cut_segment(net, f, centre_vertex, split_vertex[chain], uv);
      const Eigen::Vector2d d = uv.at(split_vertex[chain]) - uv.at(centre_vertex);
      angle[k] = std::atan2(d.y(), d.x());
    }
    // Mesh faces to the quad of the corner whose sector (between the
    // spokes to the previous side's split point and to its own) holds them.
    const int first_quad = static_cast<int>(quads.size());
    face_quad.resize(net.mesh.num_faces(), -1);
    for (int t = 0; t < net.mesh.num_faces(); ++t) {
      if (net.face_patch[t] != f) continue;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (int v : net.mesh.face_vertices(t)) c += uv.at(v) / 3;
      const double a = std::atan2(c.y() - uv.at(centre_vertex).y(), c.x() - uv.at(centre_vertex).x());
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
    // The quads: corner k, its side's vertices up to the split point, the
    // split point, the centre, the previous side's split point and its vertices on.
    for (int k = 0; k < m; ++k) {
      std::vector<int> quad;
      auto walk_side = [&](int side, bool first_half) {
        const int chain = chain_of_side(side);
        const int end = side + 1 < m ? corners[side + 1] : static_cast<int>(hs.size());
        bool past_split = false;
        for (int i = corners[side]; i < end; ++i) {
          const int v = layout.from_vertex_handle(hs[i]).idx();
          if (i > corners[side] && (first_half != past_split)) quad.push_back(v);
          if (layout.edge_handle(hs[i]).idx() == split_edge[chain]) {
            past_split = true;
            if (first_half) return;
          }
        }
      };
      const int prev = (k + m - 1) % m;
      const int corner = layout.from_vertex_handle(hs[corners[k]]).idx();
      quad.push_back(corner);
      walk_side(k, true);
      quad.push_back(refined.split_point[chain_of_side(k)]);
      quad.push_back(refined.centre[f]);
      quad.push_back(refined.split_point[chain_of_side(prev)]);
      walk_side(prev, false);
      quads.push_back(quad);
      refined.corners.push_back(
          {corner, refined.split_point[chain_of_side(k)], refined.centre[f], refined.split_point[chain_of_side(prev)]});
      refined.input_face.push_back(f);
    }
  }
  soup.faces = quads;
  refined.layout = std::make_unique<embed::LayoutMesh>(embed::make_layout_mesh(soup));
  const embed::LayoutMesh& out = *refined.layout;

  // The refined network: every new edge's path, oriented along halfedge 0,
  // and the piece of the input's sides (or spokes) it belongs to.
  embed::PathNetwork& result = refined.network;
  result.layout = refined.layout.get();
  result.landmarks = landmarks;
  struct Piece {
    std::vector<int> path;
    int id;
  };
  std::map<std::pair<int, int>, Piece> piece;  // (from node, to node) -> mesh path and piece
  std::vector<int> index_in_chain(layout.n_edges());  // position of each input edge along its chain
  for (const auto& chain : sides.halfedges)
    for (size_t i = 0; i < chain.size(); ++i) index_in_chain[layout.edge_handle(chain[i]).idx()] = static_cast<int>(i);
  for (auto l_e : layout.edges()) {
    const auto h = layout.halfedge_handle(l_e, 0);
    const int a = layout.from_vertex_handle(h).idx(), b = layout.to_vertex_handle(h).idx();
    const std::vector<int>& path = net.paths[l_e.idx()];
    const int chain = sides.chain_of_halfedge[h.idx()];
    if (split_vertex[chain] < 0) {
      piece[{a, b}] = {path, pieces.whole(chain)};
      continue;
    }
    // Halves in the chain's direction: before and after its split edge.
    const bool along = sides.forward[h.idx()];  // halfedge 0 runs along the chain
    if (split_edge[chain] != l_e.idx()) {
      const int half = index_in_chain[l_e.idx()] < index_in_chain[split_edge[chain]] ? 0 : 1;
      piece[{a, b}] = {path, pieces.half(chain, half)};
      continue;
    }
    const auto at = std::find(path.begin(), path.end(), split_vertex[chain]);
    const int s = refined.split_point[chain];
    piece[{a, s}] = {std::vector<int>(path.begin(), at + 1), pieces.half(chain, along ? 0 : 1)};
    piece[{s, b}] = {std::vector<int>(at, path.end()), pieces.half(chain, along ? 1 : 0)};
  }
  for (const auto& [key, path] : spoke_path) {
    const auto [f, chain] = key;
    int k = 0;  // the side of face f on this chain
    for (auto h : layout.fh_range(layout.face_handle(f))) {
      if (!detail::is_corner(layout, layout.from_vertex_handle(h))) continue;
      if (sides.chain_of_halfedge[h.idx()] == chain) break;
      ++k;
    }
    piece[{refined.centre[f], refined.split_point[chain]}] = {path, pieces.spoke(f, k)};
  }
  result.paths.assign(out.n_edges(), {});
  refined.edge_piece.assign(out.n_edges(), -1);
  for (auto l_e : out.edges()) {
    const auto h = out.halfedge_handle(l_e, 0);
    const int a = out.from_vertex_handle(h).idx(), b = out.to_vertex_handle(h).idx();
    if (auto it = piece.find({a, b}); it != piece.end()) {
      result.paths[l_e.idx()] = it->second.path;
      refined.edge_piece[l_e.idx()] = it->second.id;
    } else if (auto back = piece.find({b, a}); back != piece.end()) {
      result.paths[l_e.idx()].assign(back->second.path.rbegin(), back->second.path.rend());
      refined.edge_piece[l_e.idx()] = back->second.id;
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
