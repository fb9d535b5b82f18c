#include "quad/quad_mesh.hpp"

#include "quad/patch_parametrization.hpp"

#include "embed/errors.hpp"


#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace quad {

namespace {

/// A piece of a quad-layout edge, with one subdivision count per chord.
/// Layout-edge segments run along the path of halfedge 0 between arc
/// fractions t0 and t1; spokes run from a face centre (uv0) to an edge
/// midpoint (uv1) inside that face's domain.
struct Segment {
  int from_node = -1, to_node = -1;
  int layout_edge = -1;
  double t0 = 0, t1 = 1;
  int face = -1;
  Eigen::Vector2d uv0 = Eigen::Vector2d::Zero(), uv1 = Eigen::Vector2d::Zero();
  double length = 0;
};

struct Side {
  int segment;
  bool reversed;  ///< runs from the segment's to_node to its from_node
};

struct SubPatch {
  std::array<int, 4> nodes;
  std::array<Side, 4> sides;  ///< side k runs from nodes[k] to nodes[k+1]
  std::array<Eigen::Vector2d, 4> domain;  ///< corners in the face's domain
  int face;
};

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

/// Point at arc fraction t along the path of layout edge l_e (halfedge 0's direction).
SurfacePoint path_point(const embed::PathNetwork& network, int l_e, double t) {
  const embed::RefinableMesh& mesh = network.mesh;
  const auto& path = network.paths[l_e];
  const double target = t * network.path_length(l_e);
  double walked = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d a = mesh.position(path[i]), b = mesh.position(path[i + 1]);
    const double len = (b - a).norm();
    if (walked + len >= target || i + 2 == path.size()) {
      const double s = std::clamp((target - walked) / len, 0.0, 1.0);
      const int h = mesh.find_halfedge(path[i], path[i + 1]);
      SurfacePoint p;
      p.face = mesh.face(h);
      p.position = (1 - s) * a + s * b;
      // Normal of a point on an edge: mean of its two faces'.
      Eigen::Vector3d n = mesh.face_area_normal(p.face).normalized();
      const int g = mesh.face(embed::RefinableMesh::twin(h));
      if (g != embed::RefinableMesh::kInvalid) n += mesh.face_area_normal(g).normalized();
      p.normal = n.normalized();
      return p;
    }
    walked += len;
  }
  throw std::logic_error("path_point: empty path");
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
  const int num_e = static_cast<int>(layout.n_edges());
  const int num_f = static_cast<int>(layout.n_faces());
  QuadMeshResult result;
  const PatchMesh patch_mesh = make_patch_mesh(network);
  result.dividing_edges_split = patch_mesh.dividing_edges_split;

  std::vector<PatchParametrization> maps;
  maps.reserve(num_f);
  for (auto l_f : layout.faces()) {
    maps.emplace_back(patch_mesh, l_f.idx(), regular_polygon(static_cast<int>(layout.valence(l_f))));
    if (maps.back().map().weights == embed::DiskMapWeights::Uniform) {
      ++result.uniform_weight_patches;
      result.notices.push_back("patch of layout face " + std::to_string(l_f.idx()) +
                               ": mean-value map folded; used uniform weights");
    }
  }

  // The quad layout: sub-patches, their sides and the segments they share.
  const bool split = std::any_of(layout.faces_begin(), layout.faces_end(),
                                 [&](auto f) { return layout.valence(f) != 4; });
  QuadLayout& quad_layout = result.layout;
  quad_layout.split = split;
  quad_layout.num_nodes = split ? num_v + num_e + num_f : num_v;
  std::vector<Segment> segments;
  std::vector<SubPatch> sub_patches;
  auto edge_segment = [](int from, int to, int l_e, double t0, double t1) {
    Segment s;
    s.from_node = from;
    s.to_node = to;
    s.layout_edge = l_e;
    s.t0 = t0;
    s.t1 = t1;
    return s;
  };
  auto spoke = [](int centre, int midpoint, int l_f, const Eigen::Vector2d& uv_midpoint) {
    Segment s;
    s.from_node = centre;
    s.to_node = midpoint;
    s.face = l_f;
    s.uv0 = Eigen::Vector2d::Zero();
    s.uv1 = uv_midpoint;
    return s;
  };
  auto edge_of = [&](OpenMesh::HalfedgeHandle h) { return layout.edge_handle(h).idx(); };
  auto is_first = [](OpenMesh::HalfedgeHandle h) { return h.idx() % 2 == 0; };
  for (auto l_e : layout.edges()) {
    const auto h = layout.halfedge_handle(l_e, 0);
    const int a = layout.from_vertex_handle(h).idx(), b = layout.to_vertex_handle(h).idx();
    if (!split) {
      segments.push_back(edge_segment(a, b, l_e.idx(), 0.0, 1.0));
    } else {
      segments.push_back(edge_segment(a, num_v + l_e.idx(), l_e.idx(), 0.0, 0.5));  // 2e
      segments.push_back(edge_segment(num_v + l_e.idx(), b, l_e.idx(), 0.5, 1.0));  // 2e + 1
    }
  }
  for (auto l_f : layout.faces()) {
    std::vector<OpenMesh::HalfedgeHandle> hs;
    for (auto h : layout.fh_range(l_f)) hs.push_back(h);
    const int n = static_cast<int>(hs.size());
    const auto& c = maps[l_f.idx()].corners();
    if (!split) {
      SubPatch s;
      for (int k = 0; k < 4; ++k) {
        s.nodes[k] = layout.from_vertex_handle(hs[k]).idx();
        s.sides[k] = {edge_of(hs[k]), !is_first(hs[k])};
        s.domain[k] = c[k];
      }
      s.face = l_f.idx();
      sub_patches.push_back(s);
      continue;
    }
    const int centre = num_v + num_e + l_f.idx();
    const int first_spoke = static_cast<int>(segments.size());
    for (int k = 0; k < n; ++k)  // spoke k: centre -> midpoint of side k
      segments.push_back(spoke(centre, num_v + edge_of(hs[k]), l_f.idx(), 0.5 * (c[k] + c[(k + 1) % n])));
    for (int k = 0; k < n; ++k) {
      const int prev = (k + n - 1) % n;
      const auto h = hs[k], hp = hs[prev];
      SubPatch s;
      s.nodes = {static_cast<int>(layout.from_vertex_handle(h).idx()), num_v + edge_of(h), centre,
                 num_v + edge_of(hp)};
      s.sides[0] = {2 * edge_of(h) + (is_first(h) ? 0 : 1), !is_first(h)};
      s.sides[1] = {first_spoke + k, true};
      s.sides[2] = {first_spoke + prev, false};
      s.sides[3] = {2 * edge_of(hp) + (is_first(hp) ? 1 : 0), !is_first(hp)};
      s.domain = {c[k], 0.5 * (c[k] + c[(k + 1) % n]), Eigen::Vector2d::Zero(), 0.5 * (c[prev] + c[k])};
      s.face = l_f.idx();
      sub_patches.push_back(s);
    }
  }
  for (const auto& s : sub_patches) {
    quad_layout.patches.push_back(s.nodes);
    quad_layout.patch_face.push_back(s.face);
  }

  // Segment lengths on the surface; spokes measured by lifting samples.
  for (auto& seg : segments) {
    if (seg.layout_edge >= 0) {
      seg.length = (seg.t1 - seg.t0) * network.path_length(seg.layout_edge);
      continue;
    }
    constexpr int kSamples = 32;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    int hint = 0;
    for (int i = 0; i <= kSamples; ++i) {
      const auto p = maps[seg.face].lift(seg.uv0 + (seg.uv1 - seg.uv0) * (double(i) / kSamples), &hint);
      if (!p) throw std::logic_error("spoke sample outside its patch");
      if (i > 0) seg.length += (p->position - prev).norm();
      prev = p->position;
    }
  }

  // Chords: opposite sides of every sub-patch carry the same count.
  std::vector<int> parent(segments.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& s : sub_patches) {
    parent[find_root(parent, s.sides[0].segment)] = find_root(parent, s.sides[2].segment);
    parent[find_root(parent, s.sides[1].segment)] = find_root(parent, s.sides[3].segment);
  }
  std::vector<int> chord(segments.size());
  std::vector<int> root_chord(segments.size(), -1);
  std::vector<double> chord_length;
  std::vector<int> chord_members;
  for (size_t i = 0; i < segments.size(); ++i) {
    const int r = find_root(parent, static_cast<int>(i));
    if (root_chord[r] == -1) {
      root_chord[r] = static_cast<int>(chord_length.size());
      chord_length.push_back(0);
      chord_members.push_back(0);
    }
    chord[i] = root_chord[r];
    chord_length[chord[i]] += segments[i].length;
    ++chord_members[chord[i]];
  }
  result.num_chords = static_cast<int>(chord_length.size());
  for (size_t c = 0; c < chord_length.size(); ++c) chord_length[c] /= chord_members[c];

  auto counts_for = [&](double edge_length) {
    std::vector<int> counts(chord_length.size());
    for (size_t c = 0; c < counts.size(); ++c)
      counts[c] = std::max(1, static_cast<int>(std::lround(chord_length[c] / edge_length)));
    return counts;
  };
  auto quad_count = [&](const std::vector<int>& counts) {
    long long total = 0;
    for (const auto& s : sub_patches)
      total += static_cast<long long>(counts[chord[s.sides[0].segment]]) * counts[chord[s.sides[1].segment]];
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
    const long long n_lo = quad_count(counts_for(lo)), n_hi = quad_count(counts_for(hi));
    edge_length = std::llabs(n_lo - options.faces) <= std::llabs(n_hi - options.faces) ? lo : hi;
  }
  result.edge_length = edge_length;
  const std::vector<int> counts = counts_for(edge_length);
  constexpr long long kMaxQuads = 20'000'000;
  if (quad_count(counts) > kMaxQuads)
    throw embed::InputError("edge length " + std::to_string(edge_length) + " would give " +
                                std::to_string(quad_count(counts)) + " quads (limit " +
                                std::to_string(kMaxQuads) + ")");

  // Points: nodes, then the interior samples of every segment, then grids.
  QuadMesh& qm = result.mesh;
  auto add_point = [&](const SurfacePoint& p) {
    qm.points.push_back(p.position);
    qm.point_normals.push_back(p.normal);
    return static_cast<int>(qm.points.size()) - 1;
  };
  const embed::RefinableMesh& mesh = network.mesh;
  qm.node_points.assign(quad_layout.num_nodes, -1);
  for (int v = 0; v < num_v; ++v) {
    SurfacePoint p;
    const int t_v = network.landmarks[v];
    p.position = mesh.position(t_v);
    p.normal = mesh.vertex_normal(t_v).normalized();
    qm.node_points[v] = add_point(p);
  }
  if (split) {
    for (int e = 0; e < num_e; ++e) qm.node_points[num_v + e] = add_point(path_point(network, e, 0.5));
    for (int f = 0; f < num_f; ++f) qm.node_points[num_v + num_e + f] = add_point(*maps[f].lift({0, 0}));
  }
  std::vector<std::vector<int>> segment_points(segments.size());
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& seg = segments[i];
    const int n = counts[chord[i]];
    int hint = 0;
    for (int k = 1; k < n; ++k) {
      const double s = double(k) / n;
      if (seg.layout_edge >= 0) {
        segment_points[i].push_back(add_point(path_point(network, seg.layout_edge, seg.t0 + s * (seg.t1 - seg.t0))));
      } else {
        const auto p = maps[seg.face].lift(seg.uv0 + s * (seg.uv1 - seg.uv0), &hint);
        if (!p) throw std::logic_error("spoke sample outside its patch");
        segment_points[i].push_back(add_point(*p));
      }
    }
  }
  for (size_t sp = 0; sp < sub_patches.size(); ++sp) {
    const SubPatch& s = sub_patches[sp];
    const int a = counts[chord[s.sides[0].segment]], b = counts[chord[s.sides[1].segment]];
    result.patch_counts.push_back({a, b});
    // Side sample k of n, counted from the side's start.
    auto side_point = [&](int side, int k, int n) {
      const Side& sd = s.sides[side];
      return segment_points[sd.segment][(sd.reversed ? n - k : k) - 1];
    };
    std::vector<int> grid(static_cast<size_t>(a + 1) * (b + 1));
    int hint = 0;
    auto at = [&](int i, int j) -> int& { return grid[static_cast<size_t>(j) * (a + 1) + i]; };
    for (int j = 0; j <= b; ++j) {
      for (int i = 0; i <= a; ++i) {
        const bool bottom = j == 0, top = j == b, left = i == 0, right = i == a;
        if (bottom && left) at(i, j) = qm.node_points[s.nodes[0]];
        else if (bottom && right) at(i, j) = qm.node_points[s.nodes[1]];
        else if (top && right) at(i, j) = qm.node_points[s.nodes[2]];
        else if (top && left) at(i, j) = qm.node_points[s.nodes[3]];
        else if (bottom) at(i, j) = side_point(0, i, a);
        else if (right) at(i, j) = side_point(1, j, b);
        else if (top) at(i, j) = side_point(2, a - i, a);
        else if (left) at(i, j) = side_point(3, b - j, b);
        else {
          const double u = double(i) / a, v = double(j) / b;
          const Eigen::Vector2d uv = (1 - u) * (1 - v) * s.domain[0] + u * (1 - v) * s.domain[1] +
                                     u * v * s.domain[2] + (1 - u) * v * s.domain[3];
          const auto p = maps[s.face].lift(uv, &hint);
          if (!p) throw std::logic_error("grid sample outside its patch");
          at(i, j) = add_point(*p);
        }
      }
    }
    for (int j = 0; j < b; ++j)
      for (int i = 0; i < a; ++i) {
        qm.quads.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        qm.quad_patch.push_back(static_cast<int>(sp));
      }
  }
  return result;
}

}  // namespace quad
