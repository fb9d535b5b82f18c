#include "quad/quad_mesh.hpp"

#include "quad/quad_layout_refinement.hpp"
#include "quad/quad_relaxation.hpp"
#include "quad/seamless_parametrization.hpp"
#include "side_chains.hpp"

#include "embed/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <stdexcept>

namespace quad {

namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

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

}  // namespace

QuadMeshResult make_quad_mesh(const embed::PathNetwork& network, const QuadMeshOptions& options) {
  const auto& layout = network.layout_mesh();
  const int num_v = static_cast<int>(layout.n_vertices());
  const int num_f = static_cast<int>(layout.n_faces());
  const embed::RefinableMesh& mesh = network.mesh;

  // Per face: its sides (chain, along the chain?) from its first corner on.
  const detail::SideChains sides = detail::side_chains(layout);
  const int num_c = static_cast<int>(sides.halfedges.size());
  std::vector<double> chain_length(num_c, 0);
  for (int c = 0; c < num_c; ++c)
    for (auto h : sides.halfedges[c]) chain_length[c] += network.path_length(layout.edge_handle(h).idx());
  struct FaceSides {
    std::array<int, 4> chain{}, corner_vertex{};
    std::array<char, 4> forward{};
  };
  std::vector<FaceSides> face_sides(num_f);
  bool all_quads = true;
  for (auto l_f : layout.faces()) {
    std::vector<OpenMesh::HalfedgeHandle> corners;
    for (auto h : layout.fh_range(l_f))
      if (detail::is_corner(layout, layout.from_vertex_handle(h))) corners.push_back(h);
    const int m = static_cast<int>(corners.size());
    if (m < 3)
      throw embed::InputError("layout face " + std::to_string(l_f.idx()) + " has " + std::to_string(m) +
                              " corners (vertices of valence other than 2); at least 3 are needed");
    if (m != 4) {
      all_quads = false;
      continue;
    }
    FaceSides& fs = face_sides[l_f.idx()];
    for (int k = 0; k < 4; ++k) {
      fs.chain[k] = sides.chain_of_halfedge[corners[k].idx()];
      fs.forward[k] = sides.forward[corners[k].idx()];
      fs.corner_vertex[k] = layout.from_vertex_handle(corners[k]).idx();
    }
  }
  if (!all_quads) {
    // Made into a quad layout on the surface, then meshed as one.
    const RefinedLayout refined = refine_to_quads(network);
    QuadMeshResult r = make_quad_mesh(refined.network, options);
    r.layout.split = true;
    for (int& f : r.layout.patch_face) f = refined.input_face[f];
    return r;
  }

  QuadMeshResult result;
  QuadLayout& quad_layout = result.layout;
  quad_layout.num_nodes = num_v;
  for (int f = 0; f < num_f; ++f) {
    quad_layout.patches.push_back(face_sides[f].corner_vertex);
    quad_layout.patch_face.push_back(f);
  }

  // Chords: opposite sides of every patch carry the same count.
  std::vector<int> parent(num_c);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& fs : face_sides) {
    parent[find_root(parent, fs.chain[0])] = find_root(parent, fs.chain[2]);
    parent[find_root(parent, fs.chain[1])] = find_root(parent, fs.chain[3]);
  }
  std::vector<int> chord(num_c), root_chord(num_c, -1);
  std::vector<double> chord_length;
  std::vector<int> chord_members;
  for (int c = 0; c < num_c; ++c) {
    const int r = find_root(parent, c);
    if (root_chord[r] == -1) {
      root_chord[r] = static_cast<int>(chord_length.size());
      chord_length.push_back(0);
      chord_members.push_back(0);
    }
    chord[c] = root_chord[r];
    chord_length[chord[c]] += chain_length[c];
    ++chord_members[chord[c]];
  }
  result.num_chords = static_cast<int>(chord_length.size());
  for (size_t c = 0; c < chord_length.size(); ++c) chord_length[c] /= chord_members[c];

  // Counts in double first: a tiny edge length must be refused, not overflow an int.
  constexpr double kMaxQuads = 20'000'000;
  auto counts_for = [&](double edge_length) {
    std::vector<int> counts(chord_length.size());
    for (size_t c = 0; c < counts.size(); ++c)
      counts[c] = static_cast<int>(std::clamp(std::round(chord_length[c] / edge_length), 1.0, kMaxQuads + 1));
    return counts;
  };
  auto quad_count = [&](const std::vector<int>& counts) {
    double total = 0;
    for (const auto& fs : face_sides) total += static_cast<double>(counts[chord[fs.chain[0]]]) * counts[chord[fs.chain[1]]];
    return total;
  };
  double edge_length = options.edge_length > 0 ? options.edge_length : mean_original_edge_length(network.mesh);
  if (options.faces > 0) {
    // The count falls as the edge length grows: bisect (in log space) for the
    // step where it crosses the request, then take the closer side.
    double lo = 1e-6 * *std::max_element(chord_length.begin(), chord_length.end());
    double hi = 2 * *std::max_element(chord_length.begin(), chord_length.end());
    for (int it = 0; it < 100; ++it) {
      const double mid = std::sqrt(lo * hi);
      (quad_count(counts_for(mid)) >= options.faces ? lo : hi) = mid;
    }
    const double n_lo = quad_count(counts_for(lo)), n_hi = quad_count(counts_for(hi));
    edge_length = std::abs(n_lo - options.faces) <= std::abs(n_hi - options.faces) ? lo : hi;
  }
  result.edge_length = edge_length;
  const std::vector<int> counts = counts_for(edge_length);
  if (quad_count(counts) > kMaxQuads) {
    char message[200];
    std::snprintf(message, sizeof(message), "edge length %g would give %.3g quads (limit %.3g)", edge_length,
                  quad_count(counts), kMaxQuads);
    throw embed::InputError(message);
  }
  for (const auto& fs : face_sides) result.patch_counts.push_back({counts[chord[fs.chain[0]]], counts[chord[fs.chain[1]]]});

  // The seamless parametrization: patch f onto its a x b rectangle.
  const PatchMesh patch_mesh = make_patch_mesh(network);
  result.dividing_edges_split = patch_mesh.dividing_edges_split;
  std::vector<RectanglePatch> rectangles(num_f);
  std::vector<std::array<int, 3>> chain_face_side(num_c, {-1, -1, 0});  // a face with the chain, its side, along?
  double rectangle_area = 0, surface_area = 0;
  for (int f = 0; f < num_f; ++f) {
    const FaceSides& fs = face_sides[f];
    RectanglePatch& r = rectangles[f];
    r.layout_face = f;
    r.width = result.patch_counts[f][0];
    r.height = result.patch_counts[f][1];
    const auto& loop = patch_mesh.boundary[f];
    for (int k = 0; k < 4; ++k) {
      r.loop_corner[k] =
          static_cast<int>(std::find(loop.begin(), loop.end(), network.landmarks[fs.corner_vertex[k]]) - loop.begin());
      if (chain_face_side[fs.chain[k]][0] < 0) chain_face_side[fs.chain[k]] = {f, k, fs.forward[k]};
    }
    rectangle_area += double(r.width) * r.height;
    for (int t : patch_mesh.faces[f]) surface_area += 0.5 * patch_mesh.mesh.face_area_normal(t).norm();
  }
  SeamlessSettings settings;
  // One plane unit per quad edge, scaled so that the rectangles' total area is the surface's.
  settings.unit_length = std::sqrt(surface_area / rectangle_area);
  const SeamlessParametrization seamless(patch_mesh, rectangles, settings);
  result.parametrization_energy = {seamless.energy().front(), seamless.energy().back()};
  result.parametrization_iterations = static_cast<int>(seamless.energy().size()) - 1;
  result.uniform_weight_patches = seamless.uniform_weight_patches();
  if (!seamless.optimized())
    result.notices.push_back("the parametrization was not optimized: " + std::to_string(seamless.problem().num_variables) +
                             " variables, more than " + std::to_string(settings.max_variables) +
                             " (the refined target has " + std::to_string(patch_mesh.mesh.num_faces()) +
                             " triangles); the quads come from the Tutte maps onto the rectangles");
  auto rectangle_corner = [&](int f, int k) -> Eigen::Vector2d {
    const double a = result.patch_counts[f][0], b = result.patch_counts[f][1];
    const Eigen::Vector2d corner[4] = {{0, 0}, {a, 0}, {a, b}, {0, b}};
    return corner[k % 4];
  };
  auto lift = [&](int f, const Eigen::Vector2d& uv, int* hint) {
    const auto p = seamless.lift(f, uv, hint);
    if (!p)
      throw std::runtime_error("quad mesh: the point (" + std::to_string(uv.x()) + ", " + std::to_string(uv.y()) +
                               ") of layout face " + std::to_string(f) + " is on no triangle of the parametrization");
    return *p;
  };

  // Points: corners, then the inner samples of every side (lifted once, in
  // one of its patches, and shared), then the grids' interiors.
  QuadMesh& qm = result.mesh;
  auto add_point = [&](const SurfacePoint& p) {
    qm.points.push_back(p.position);
    qm.point_normals.push_back(p.normal);
    return static_cast<int>(qm.points.size()) - 1;
  };
  qm.node_points.assign(num_v, -1);
  for (int v = 0; v < num_v; ++v) {
    if (!detail::is_corner(layout, layout.vertex_handle(v))) continue;  // a point on its side, like any other
    SurfacePoint p;
    const int t_v = network.landmarks[v];
    p.position = mesh.position(t_v);
    p.normal = mesh.vertex_normal(t_v).normalized();
    qm.node_points[v] = add_point(p);
  }
  std::vector<std::vector<int>> chain_points(num_c);  // inner samples, along the chain
  for (int c = 0; c < num_c; ++c) {
    const int n = counts[chord[c]];
    const auto [f, side, forward] = chain_face_side[c];
    const Eigen::Vector2d from = rectangle_corner(f, forward ? side : side + 1);
    const Eigen::Vector2d to = rectangle_corner(f, forward ? side + 1 : side);
    int hint = -1;
    for (int k = 1; k < n; ++k) chain_points[c].push_back(add_point(lift(f, from + (double(k) / n) * (to - from), &hint)));
  }
  for (int f = 0; f < num_f; ++f) {
    const FaceSides& fs = face_sides[f];
    const int a = result.patch_counts[f][0], b = result.patch_counts[f][1];
    // Sample k of n of side `side`, counted from the side's start in the face's order.
    auto side_point = [&](int side, int k, int n) {
      return chain_points[fs.chain[side]][(fs.forward[side] ? k : n - k) - 1];
    };
    std::vector<int> grid(static_cast<size_t>(a + 1) * (b + 1));
    auto at = [&](int i, int j) -> int& { return grid[static_cast<size_t>(j) * (a + 1) + i]; };
    int hint = -1;
    for (int j = 0; j <= b; ++j) {
      for (int i = 0; i <= a; ++i) {
        const bool bottom = j == 0, top = j == b, left = i == 0, right = i == a;
        if (bottom && left) at(i, j) = qm.node_points[fs.corner_vertex[0]];
        else if (bottom && right) at(i, j) = qm.node_points[fs.corner_vertex[1]];
        else if (top && right) at(i, j) = qm.node_points[fs.corner_vertex[2]];
        else if (top && left) at(i, j) = qm.node_points[fs.corner_vertex[3]];
        else if (bottom) at(i, j) = side_point(0, i, a);
        else if (right) at(i, j) = side_point(1, j, b);
        else if (top) at(i, j) = side_point(2, a - i, a);
        else if (left) at(i, j) = side_point(3, b - j, b);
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
  assign_surface_normals(qm, surface.mesh, in_surface);
  if (options.relax) {
    std::vector<char> pinned(qm.points.size(), 0);
    for (int p : qm.node_points)
      if (p >= 0) pinned[p] = 1;
    std::map<std::pair<int, int>, int> edge_uses;
    for (const auto& q : qm.quads)
      for (int k = 0; k < 4; ++k) ++edge_uses[std::minmax(q[k], q[(k + 1) % 4])];
    for (const auto& [edge, uses] : edge_uses)
      if (uses == 1) pinned[edge.first] = pinned[edge.second] = 1;
    result.relaxation = relax_quads(qm, surface.mesh, in_surface, pinned);
  }
  return result;
}

}  // namespace quad
