#include "quad/quad_mesh.hpp"

#include "quad/quad_layout_refinement.hpp"
#include "quad/quad_relaxation.hpp"
#include "quad/seamless_parametrization.hpp"
#include "piece_counts.hpp"
#include "side_chains.hpp"

#include "embed/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace quad {

namespace {

double mean_original_edge_length(const embed::RefinableMesh& mesh) {
  double sum = 0, all = 0;
  int count = 0;
  for (int e = 0; e < mesh.num_edges(); ++e) {
    const int h = embed::RefinableMesh::halfedge_of(e);
    all += mesh.edge_length(e);
    if (mesh.from_vertex(h) < mesh.num_original_vertices() && mesh.to_vertex(h) < mesh.num_original_vertices()) {
      sum += mesh.edge_length(e);
      ++count;
    }
  }
  return count > 0 ? sum / count : all / mesh.num_edges();
}

/// A patch's sides, from its first corner: the chains along each (with their
/// direction relative to the face), and its corners' layout vertices.
struct PatchSides {
  std::array<std::vector<int>, 4> chain;
  std::array<std::vector<char>, 4> forward;
  std::array<int, 4> corner_vertex{};
};

/// The sides of every face of a quad layout whose corners are given (a
/// vertex of valence 3 on a side is a T-junction, not a corner).
std::vector<PatchSides> patch_sides(const embed::LayoutMesh& layout, const detail::SideChains& sides,
                                    const std::vector<std::array<int, 4>>& face_corners) {
  std::vector<PatchSides> result(layout.n_faces());
  for (auto l_f : layout.faces()) {
    PatchSides& ps = result[l_f.idx()];
    ps.corner_vertex = face_corners[l_f.idx()];
    std::vector<OpenMesh::HalfedgeHandle> hs;
    for (auto h : layout.fh_range(l_f)) hs.push_back(h);
    const auto start = std::find_if(hs.begin(), hs.end(),
                                    [&](auto h) { return layout.from_vertex_handle(h).idx() == ps.corner_vertex[0]; });
    std::rotate(hs.begin(), start, hs.end());
    int side = -1;
    for (auto h : hs) {
      const auto v = layout.from_vertex_handle(h);
      if (side < 3 && v.idx() == ps.corner_vertex[side + 1]) ++side;
      if (!detail::is_corner(layout, v)) continue;  // the chain goes on
      ps.chain[side].push_back(sides.chain_of_halfedge[h.idx()]);
      ps.forward[side].push_back(sides.forward[h.idx()]);
    }
    if (side != 3) throw std::logic_error("patch_sides: the corners are not in the face's order");
  }
  return result;
}

/// The quad mesh of a quad layout with its corners and the quads along each
/// of its chains (fills all of `result` but the layout's split figures).
/// Its nodes below `num_input_vertices` are the input layout's vertices;
/// the others were made by the split.
void mesh_quad_layout(const embed::PathNetwork& network, const std::vector<std::array<int, 4>>& face_corners,
                      const std::vector<int>& chain_count, int num_input_vertices, const QuadMeshOptions& options,
                      QuadMeshResult& result);

}  // namespace

QuadMeshResult make_quad_mesh(const embed::PathNetwork& network, const QuadMeshOptions& options) {
  const auto& layout = network.layout_mesh();
  const int num_f = static_cast<int>(layout.n_faces());

  // Per face: its sides (chain, along the chain?) from its first corner on.
  const detail::SideChains sides = detail::side_chains(layout);
  const int num_c = static_cast<int>(sides.halfedges.size());
  const detail::PieceIds ids(layout, sides);
  std::vector<double> chain_length(num_c, 0);
  for (int c = 0; c < num_c; ++c)
    for (auto h : sides.halfedges[c]) chain_length[c] += network.path_length(layout.edge_handle(h).idx());
  std::vector<detail::FaceSideChains> faces(num_f);
  std::vector<std::array<int, 4>> quad_corners(num_f);
  std::vector<char> non_quad(num_f, 0);
  for (auto l_f : layout.faces()) {
    detail::FaceSideChains& fs = faces[l_f.idx()];
    std::vector<int> corners;
    for (auto h : layout.fh_range(l_f)) {
      if (!detail::is_corner(layout, layout.from_vertex_handle(h))) continue;
      fs.chain.push_back(sides.chain_of_halfedge[h.idx()]);
      fs.forward.push_back(sides.forward[h.idx()]);
      corners.push_back(layout.from_vertex_handle(h).idx());
    }
    const int m = static_cast<int>(corners.size());
    if (m < 3)
      throw embed::InputError("layout face " + std::to_string(l_f.idx()) + " has " + std::to_string(m) +
                              " corners (vertices of valence other than 2); at least 3 are needed");
    non_quad[l_f.idx()] = m != 4;
    if (m == 4) std::copy(corners.begin(), corners.end(), quad_corners[l_f.idx()].begin());
  }

  // Counts: with the non-quad faces split; if their sums cannot be met, with
  // every face split (then there are no sums).
  const bool mixed = std::find(non_quad.begin(), non_quad.end(), 1) != non_quad.end();
  std::vector<char> split_face = non_quad;
  auto system = std::make_unique<detail::PieceCounts>(faces, chain_length, split_face, ids);
  constexpr double kMaxQuads = 20'000'000;
  QuadMeshResult result;
  auto counts_at = [&](double edge_length) {
    if (auto counts = system->solve(edge_length)) return *counts;
    split_face.assign(num_f, 1);
    system = std::make_unique<detail::PieceCounts>(faces, chain_length, split_face, ids);
    result.notices.push_back("the counts of the layout's quads could not be fitted to the split of its other faces: "
                             "every face is split");
    return *system->solve(edge_length);
  };
  double edge_length = options.edge_length > 0 ? options.edge_length : mean_original_edge_length(network.mesh);
  const double longest = *std::max_element(chain_length.begin(), chain_length.end());
  if (options.faces > 0) {
    // The count falls as the edge length grows: bisect (in log space) for the
    // step where it crosses the request, then take the closer side.
    double lo = 1e-6 * longest, hi = 2 * longest;
    for (int it = 0; it < 100; ++it) {
      const double mid = std::sqrt(lo * hi);
      (system->quad_count(counts_at(mid)) >= options.faces ? lo : hi) = mid;
    }
    const double n_lo = system->quad_count(counts_at(lo)), n_hi = system->quad_count(counts_at(hi));
    edge_length = std::abs(n_lo - options.faces) <= std::abs(n_hi - options.faces) ? lo : hi;
  }
  result.edge_length = edge_length;
  if (longest / edge_length > kMaxQuads) {
    char message[200];
    std::snprintf(message, sizeof(message), "edge length %g would give more than %.3g quads", edge_length, kMaxQuads);
    throw embed::InputError(message);
  }
  const std::vector<int> counts = counts_at(edge_length);
  if (system->quad_count(counts) > kMaxQuads) {
    char message[200];
    std::snprintf(message, sizeof(message), "edge length %g would give %.3g quads (limit %.3g)", edge_length,
                  system->quad_count(counts), kMaxQuads);
    throw embed::InputError(message);
  }
  result.num_chords = system->num_classes();

  if (!mixed) {
    std::vector<int> chain_count(num_c);
    for (int c = 0; c < num_c; ++c) chain_count[c] = counts[ids.whole(c)];
    mesh_quad_layout(network, quad_corners, chain_count, static_cast<int>(layout.n_vertices()), options, result);
    result.layout.patch_face.resize(num_f);
    std::iota(result.layout.patch_face.begin(), result.layout.patch_face.end(), 0);
    result.layout.face_centres.assign(num_f, -1);
    return result;
  }
  // Split points: where the counts put them along a side of a quad kept
  // whole (its grid needs them there), else halfway.
  std::vector<char> borders_whole_quad(num_c, 0);
  for (int f = 0; f < num_f; ++f)
    if (!split_face[f])
      for (int c : faces[f].chain) borders_whole_quad[c] = 1;
  std::vector<double> fraction(num_c, -1);
  for (int c = 0; c < num_c; ++c)
    if (system->chain_split()[c]) {
      const double first = counts[ids.half(c, 0)], second = counts[ids.half(c, 1)];
      fraction[c] = borders_whole_quad[c] ? first / (first + second) : 0.5;
    }
  const RefinedLayout refined = refine_to_quads(network, split_face, fraction);
  const detail::SideChains refined_sides = detail::side_chains(*refined.layout);
  std::vector<int> chain_count(refined_sides.halfedges.size());
  for (size_t c = 0; c < chain_count.size(); ++c)
    chain_count[c] = counts[refined.edge_piece[refined.layout->edge_handle(refined_sides.halfedges[c][0]).idx()]];
  mesh_quad_layout(refined.network, refined.corners, chain_count, static_cast<int>(layout.n_vertices()), options,
                   result);
  QuadLayout& ql = result.layout;
  ql.patch_face = refined.input_face;
  ql.split_faces = static_cast<int>(std::count(split_face.begin(), split_face.end(), 1));
  for (int p : refined.split_point)
    if (p >= 0) ql.side_points.push_back(p);
  ql.face_centres = refined.centre;
  return result;
}

namespace {

void mesh_quad_layout(const embed::PathNetwork& network, const std::vector<std::array<int, 4>>& face_corners,
                      const std::vector<int>& chain_count, int num_input_vertices, const QuadMeshOptions& options,
                      QuadMeshResult& result) {
  const auto& layout = network.layout_mesh();
  const int num_v = static_cast<int>(layout.n_vertices());
  const int num_f = static_cast<int>(layout.n_faces());
  const embed::RefinableMesh& mesh = network.mesh;
  const detail::SideChains sides = detail::side_chains(layout);
  const int num_c = static_cast<int>(sides.halfedges.size());
  const std::vector<PatchSides> face_sides = patch_sides(layout, sides, face_corners);
  auto side_count = [&](int f, int k) {
    int n = 0;
    for (int c : face_sides[f].chain[k]) n += chain_count[c];
    return n;
  };

  QuadLayout& quad_layout = result.layout;
  quad_layout.num_nodes = num_v;
  quad_layout.patches = face_corners;
  for (int f = 0; f < num_f; ++f) {
    if (side_count(f, 0) != side_count(f, 2) || side_count(f, 1) != side_count(f, 3))
      throw std::logic_error("quad mesh: the counts of layout face " + std::to_string(f) + " differ on opposite sides");
    result.patch_counts.push_back({side_count(f, 0), side_count(f, 1)});
  }

  // Along each side, where its chains begin (offsets in quads) and the
  // layout vertex that ends each chain in the face's direction.
  auto chain_end_vertex = [&](int c, bool forward) {
    return forward ? layout.to_vertex_handle(sides.halfedges[c].back()).idx()
                   : layout.from_vertex_handle(sides.halfedges[c].front()).idx();
  };
  auto side_offsets = [&](int f, int k) {
    std::vector<int> offsets{0};
    for (int c : face_sides[f].chain[k]) offsets.push_back(offsets.back() + chain_count[c]);
    return offsets;
  };

  // The seamless parametrization: patch f onto its a x b rectangle.
  const PatchMesh patch_mesh = make_patch_mesh(network);
  result.dividing_edges_split = patch_mesh.dividing_edges_split;
  std::vector<PolygonPatch> rectangles(num_f);
  // The point `offset` quads along side k of patch f.
  auto on_side = [&](int f, int k, int offset) -> Eigen::Vector2d {  // exact: integers
    const double a = result.patch_counts[f][0], b = result.patch_counts[f][1], o = offset;
    const Eigen::Vector2d point[4] = {{o, 0}, {a, o}, {a - o, b}, {0, b - o}};
    return point[k % 4];
  };
  struct ChainHome {
    int face = -1, side = -1, first = 0;  ///< a patch with the chain, its side, the chain's start offset there
    bool forward = true;
  };
  std::vector<ChainHome> chain_home(num_c);
  double rectangle_area = 0, surface_area = 0;
  for (int f = 0; f < num_f; ++f) {
    const PatchSides& ps = face_sides[f];
    PolygonPatch& r = rectangles[f];
    r.layout_face = f;
    r.loop_corner.resize(4);
    for (int k = 0; k < 4; ++k) r.corners.push_back(on_side(f, k, 0));
    const auto& loop = patch_mesh.boundary[f];
    auto loop_position = [&](int v) {
      return static_cast<int>(std::find(loop.begin(), loop.end(), network.landmarks[v]) - loop.begin());
    };
    for (int k = 0; k < 4; ++k) {
      r.loop_corner[k] = loop_position(ps.corner_vertex[k]);
      const std::vector<int> offsets = side_offsets(f, k);
      for (size_t i = 0; i < ps.chain[k].size(); ++i) {
        const int c = ps.chain[k][i];
        if (chain_home[c].face < 0) chain_home[c] = {f, k, offsets[i], ps.forward[k][i] != 0};
        if (i + 1 < ps.chain[k].size())
          r.side_nodes.push_back({loop_position(chain_end_vertex(c, ps.forward[k][i])), on_side(f, k, offsets[i + 1])});
      }
    }
    rectangle_area += double(result.patch_counts[f][0]) * result.patch_counts[f][1];
    for (int t : patch_mesh.faces[f]) surface_area += 0.5 * patch_mesh.mesh.face_area_normal(t).norm();
  }
  SeamlessSettings settings;
  settings.max_aspect = options.max_aspect;
  // One plane unit per quad edge, scaled so that the rectangles' total area is the surface's.
  settings.unit_length = std::sqrt(surface_area / rectangle_area);
  // The split's points are not landmarks: the regular ones (split points
  // between two split faces, centres of split quads) move where the counts
  // want them; the parametrization keeps the other centres, cones, and the
  // T-junctions where they are.
  for (int v = num_input_vertices; v < num_v; ++v) settings.movable_nodes.push_back(network.landmarks[v]);
  const SeamlessParametrization seamless(patch_mesh, rectangles, settings);
  result.parametrization_energy = {seamless.energy().front(), seamless.energy().back()};
  result.parametrization_iterations = static_cast<int>(seamless.energy().size()) - 1;
  result.aspect_iterations = seamless.aspect_iterations();
  result.uniform_weight_patches = seamless.uniform_weight_patches();
  result.moved_split_nodes = seamless.moved_nodes();
  if (!seamless.optimized())
    result.notices.push_back("the parametrization was not optimized: " + std::to_string(seamless.problem().num_variables) +
                             " variables, more than " + std::to_string(settings.max_variables) +
                             " (the refined target has " + std::to_string(patch_mesh.mesh.num_faces()) +
                             " triangles); the quads come from the Tutte maps onto the rectangles");
  auto lift = [&](int f, const Eigen::Vector2d& uv, int* hint) {
    const auto p = seamless.lift(f, uv, hint);
    if (!p)
      throw std::runtime_error("quad mesh: the point (" + std::to_string(uv.x()) + ", " + std::to_string(uv.y()) +
                               ") of layout face " + std::to_string(f) + " is on no triangle of the parametrization");
    return *p;
  };

  // Points: nodes (corners and T-junctions), then the inner samples of every
  // chain (lifted once, in one of its patches, and shared), then the grids'
  // interiors.
  QuadMesh& qm = result.mesh;
  auto add_point = [&](const SurfacePoint& p) {
    qm.points.push_back(p.position);
    qm.point_normals.push_back(p.normal);
    return static_cast<int>(qm.points.size()) - 1;
  };
  qm.node_points.assign(num_v, -1);
  std::vector<std::pair<int, int>> first_corner(num_v, {-1, -1});  // (patch, corner) of each node
  for (int f = num_f - 1; f >= 0; --f)
    for (int k = 3; k >= 0; --k) first_corner[face_corners[f][k]] = {f, k};
  for (int v = 0; v < num_v; ++v) {
    if (!detail::is_corner(layout, layout.vertex_handle(v))) continue;  // a point on its side, like any other
    if (const auto [f, k] = first_corner[v]; v >= num_input_vertices && f >= 0) {
      // The split's: where its corner of a patch is now, moved or not.
      qm.node_points[v] = add_point(lift(f, on_side(f, k, 0), nullptr));
      continue;
    }
    SurfacePoint p;
    const int t_v = network.landmarks[v];
    p.position = mesh.position(t_v);
    p.normal = mesh.vertex_normal(t_v).normalized();
    qm.node_points[v] = add_point(p);
  }
  std::vector<std::vector<int>> chain_points(num_c);  // inner samples, along the chain
  for (int c = 0; c < num_c; ++c) {
    const int n = chain_count[c];
    const ChainHome& home = chain_home[c];
    const Eigen::Vector2d start = on_side(home.face, home.side, home.first);
    const Eigen::Vector2d end = on_side(home.face, home.side, home.first + n);
    const Eigen::Vector2d from = home.forward ? start : end, to = home.forward ? end : start;
    int hint = -1;
    for (int k = 1; k < n; ++k)
      chain_points[c].push_back(add_point(lift(home.face, from + (double(k) / n) * (to - from), &hint)));
  }
  for (int f = 0; f < num_f; ++f) {
    const PatchSides& ps = face_sides[f];
    const int a = result.patch_counts[f][0], b = result.patch_counts[f][1];
    std::array<std::vector<int>, 4> offsets;
    for (int k = 0; k < 4; ++k) offsets[k] = side_offsets(f, k);
    // The point k quads along side `side` from its start in the face's order.
    auto side_point = [&](int side, int k) {
      const auto& o = offsets[side];
      const size_t i = static_cast<size_t>(std::upper_bound(o.begin(), o.end(), k) - o.begin()) - 1;
      const int c = ps.chain[side][i];
      if (k == o[i]) return qm.node_points[chain_end_vertex(ps.chain[side][i - 1], ps.forward[side][i - 1])];
      const int local = k - o[i], n = chain_count[c];
      return chain_points[c][(ps.forward[side][i] ? local : n - local) - 1];
    };
    std::vector<int> grid(static_cast<size_t>(a + 1) * (b + 1));
    auto at = [&](int i, int j) -> int& { return grid[static_cast<size_t>(j) * (a + 1) + i]; };
    int hint = -1;
    for (int j = 0; j <= b; ++j) {
      for (int i = 0; i <= a; ++i) {
        const bool bottom = j == 0, top = j == b, left = i == 0, right = i == a;
        if (bottom && left) at(i, j) = qm.node_points[ps.corner_vertex[0]];
        else if (bottom && right) at(i, j) = qm.node_points[ps.corner_vertex[1]];
        else if (top && right) at(i, j) = qm.node_points[ps.corner_vertex[2]];
        else if (top && left) at(i, j) = qm.node_points[ps.corner_vertex[3]];
        else if (bottom) at(i, j) = side_point(0, i);
        else if (right) at(i, j) = side_point(1, j);
        else if (top) at(i, j) = side_point(2, a - i);
        else if (left) at(i, j) = side_point(3, b - j);
        else at(i, j) = add_point(lift(f, Eigen::Vector2d(i, j), &hint));
      }
    }
    for (int j = 0; j < b; ++j)
      for (int i = 0; i < a; ++i) {
        qm.quads.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        qm.quad_patch.push_back(f);
      }
  }

  const QuadSurface surface = quad_surface(mesh, network.face_patch);
  std::vector<char> in_surface(surface.mesh.num_faces());
  for (int f = 0; f < surface.mesh.num_faces(); ++f) in_surface[f] = surface.face_patch[f] >= 0;
  const SurfaceProjection projection(surface.mesh, in_surface);
  assign_surface_normals(qm, projection);
  if (options.relax) {
    // Only the input layout's vertices are landmarks; the split's points
    // and centres move like any other.
    std::vector<Hold> hold(qm.points.size(), Hold::Free);
    for (int v = 0; v < num_input_vertices; ++v)
      if (qm.node_points[v] >= 0) hold[qm.node_points[v]] = Hold::Anchored;
    std::map<std::pair<int, int>, int> edge_uses;
    for (const auto& q : qm.quads)
      for (int k = 0; k < 4; ++k) ++edge_uses[std::minmax(q[k], q[(k + 1) % 4])];
    for (const auto& [edge, uses] : edge_uses)
      if (uses == 1) hold[edge.first] = hold[edge.second] = Hold::Pinned;
    result.relaxation = relax_quads(qm, projection, hold);
  }
}

}  // namespace

}  // namespace quad
