#include "quad/quad_mesh.hpp"

#include "quad/patch_parametrization.hpp"
#include "quad/quad_relaxation.hpp"
#include "quad/seamless_parametrization.hpp"

#include "embed/errors.hpp"


#include <algorithm>
#include <cstdio>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>

namespace quad {

namespace {

/// A piece of a quad-layout edge, with one subdivision count per chord.
/// Side segments run along the path of a side chain between arc fractions
/// t0 and t1; spokes run from a face centre (uv0) to a side midpoint (uv1)
/// inside that face's domain.
struct Segment {
  int from_node = -1, to_node = -1;
  int chain = -1;
  double t0 = 0, t1 = 1;
  int face = -1;
  Eigen::Vector2d uv0 = Eigen::Vector2d::Zero(), uv1 = Eigen::Vector2d::Zero();
  double length = 0;
};

/// A side of a sub-patch in its face's domain, parametrised by the 3D arc
/// length fraction along the side (so a side sample at fraction s of the
/// surface path sits at at(s) in the domain): piecewise linear through knots.
struct DomainCurve {
  std::vector<double> t;  ///< increasing, from 0 to 1
  std::vector<Eigen::Vector2d> p;
  Eigen::Vector2d at(double s) const {
    const size_t i = std::clamp<size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin(), 1, t.size() - 1);
    const double span = t[i] - t[i - 1];
    const double w = span > 0 ? std::clamp((s - t[i - 1]) / span, 0.0, 1.0) : 0.0;
    return (1 - w) * p[i - 1] + w * p[i];
  }
  /// The part for s in [a, b], reparametrised to [0, 1].
  DomainCurve part(double a, double b) const {
    DomainCurve c;
    c.t.push_back(0);
    c.p.push_back(at(a));
    for (size_t i = 0; i < t.size(); ++i)
      if (t[i] > a && t[i] < b) {
        c.t.push_back((t[i] - a) / (b - a));
        c.p.push_back(p[i]);
      }
    c.t.push_back(1);
    c.p.push_back(at(b));
    return c;
  }
  static DomainCurve line(const Eigen::Vector2d& from, const Eigen::Vector2d& to) { return {{0, 1}, {from, to}}; }
};

struct Side {
  int segment;
  bool reversed;  ///< runs from the segment's to_node to its from_node
};

struct SubPatch {
  std::array<int, 4> nodes;
  std::array<Side, 4> sides;  ///< side k runs from nodes[k] to nodes[k+1]
  /// Side k in the face's domain, from nodes[k] to nodes[k+1]; the grid
  /// inside is their Coons patch (bilinear when all four are straight).
  std::array<DomainCurve, 4> domain;
  int face;

  Eigen::Vector2d coons(double u, double v) const {
    const Eigen::Vector2d q0 = domain[0].at(0), q1 = domain[1].at(0), q2 = domain[2].at(0), q3 = domain[3].at(0);
    return (1 - v) * domain[0].at(u) + v * domain[2].at(1 - u) + (1 - u) * domain[3].at(1 - v) + u * domain[1].at(v) -
           ((1 - u) * (1 - v) * q0 + u * (1 - v) * q1 + u * v * q2 + (1 - u) * v * q3);
  }
};

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

/// A side of the layout's faces: the layout edges between two corners,
/// through vertices of valence 2 (which are not corners: a face whose sides
/// are subdivided, as in the Bunny layout, is still a quad).
struct Chain {
  std::vector<OpenMesh::HalfedgeHandle> halfedges;  ///< in order, from corner to corner
  std::vector<int> path;                            ///< mesh vertices along all of them
  double length = 0;
};

/// Point at arc fraction t along a chain's path.
SurfacePoint chain_point(const embed::RefinableMesh& mesh, const Chain& chain, double t) {
  const auto& path = chain.path;
  const double target = t * chain.length;
  double walked = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d a = mesh.position(path[i]), b = mesh.position(path[i + 1]);
    const double len = (b - a).norm();
    if (walked + len >= target || i + 2 == path.size()) {
      const double s = std::clamp((target - walked) / len, 0.0, 1.0);
      const int h = mesh.find_halfedge(path[i], path[i + 1]);
      SurfacePoint p;
      p.position = (1 - s) * a + s * b;
      // Normal of a point on an edge: mean of its faces' (one on the target boundary).
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int side : {h, embed::RefinableMesh::twin(h)}) {
        const int f = mesh.face(side);
        if (f == embed::RefinableMesh::kInvalid) continue;
        if (p.face < 0) p.face = f;
        n += mesh.face_area_normal(f).normalized();
      }
      p.normal = n.normalized();
      return p;
    }
    walked += len;
  }
  throw std::logic_error("chain_point: empty path");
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
  QuadMeshResult result;
  PatchMesh patch_mesh;

  // Corners: every vertex but interior ones of valence 2. Chains: the sides
  // between corners, numbered in the order of their first edge, so that a
  // layout without valence-2 vertices has chain e = edge e.
  auto is_corner = [&](OpenMesh::VertexHandle v) { return layout.is_boundary(v) || layout.valence(v) != 2; };
  std::vector<Chain> chains;
  std::vector<int> chain_of_halfedge(layout.n_halfedges(), -1);
  std::vector<char> chain_forward(layout.n_halfedges(), 0);  // halfedge runs along its chain's direction
  for (auto l_h : layout.halfedges()) {
    if (chain_of_halfedge[l_h.idx()] != -1 || !is_corner(layout.from_vertex_handle(l_h))) continue;
    Chain c;
    auto h = OpenMesh::HalfedgeHandle(l_h);
    while (true) {
      c.halfedges.push_back(h);
      const auto v = layout.to_vertex_handle(h);
      if (is_corner(v)) break;
      // Valence 2: continue along the other edge.
      OpenMesh::HalfedgeHandle next;
      for (auto g : layout.voh_range(v))
        if (g != layout.opposite_halfedge_handle(h)) next = g;
      h = next;
    }
    const int id = static_cast<int>(chains.size());
    for (auto g : c.halfedges) {
      chain_of_halfedge[g.idx()] = id;
      chain_forward[g.idx()] = 1;
      chain_of_halfedge[layout.opposite_halfedge_handle(g).idx()] = id;
    }
    for (auto g : c.halfedges) {
      const auto part = network.oriented_path(g);
      c.path.insert(c.path.end(), c.path.empty() ? part.begin() : part.begin() + 1, part.end());
    }
    for (size_t k = 0; k + 1 < c.path.size(); ++k)
      c.length += (mesh.position(c.path[k + 1]) - mesh.position(c.path[k])).norm();
    chains.push_back(std::move(c));
  }
  const int num_c = static_cast<int>(chains.size());

  // Per face: its sides (chain, forward?) from its first corner on. The
  // patch is mapped onto the regular polygon with a corner at every
  // halfedge's start, valence-2 vertices included: strictly convex, so
  // regions behind a valence-2 vertex are not squeezed against a straight
  // side (on the Bunny that squeezing went below double precision). Each side
  // is then a convex chain in the domain.
  struct FaceSides {
    std::vector<int> chain;
    std::vector<char> forward;
    std::vector<int> corner_vertex;
    std::vector<DomainCurve> curve;  ///< per side, in face order
  };
  std::vector<FaceSides> face_sides(num_f);
  std::vector<PatchParametrization> maps;
  maps.reserve(num_f);
  for (auto l_f : layout.faces()) {
    std::vector<OpenMesh::HalfedgeHandle> hs;
    for (auto h : layout.fh_range(l_f)) hs.push_back(h);
    const int n = static_cast<int>(hs.size());
    int first = 0;
    while (first < n && !is_corner(layout.from_vertex_handle(hs[first]))) ++first;
    FaceSides& fs = face_sides[l_f.idx()];
    for (int k = 0; k < n; ++k) {
      const auto h = hs[(first + k) % n];
      if (!is_corner(layout.from_vertex_handle(h))) continue;
      fs.chain.push_back(chain_of_halfedge[h.idx()]);
      fs.forward.push_back(chain_forward[h.idx()]);
      fs.corner_vertex.push_back(layout.from_vertex_handle(h).idx());
    }
    const int m = static_cast<int>(fs.chain.size());
    if (m < 3)
      throw embed::InputError("layout face " + std::to_string(l_f.idx()) + " has " + std::to_string(m) +
                              " corners (vertices of valence other than 2); at least 3 are needed");
    const auto corners = regular_polygon(n);
    for (int side = 0, k = 0; side < m; ++side) {
      const Chain& c = chains[fs.chain[side]];
      DomainCurve curve;
      double walked = 0;
      for (size_t j = 0; j < c.halfedges.size(); ++j, ++k) {
        curve.t.push_back(walked / c.length);
        curve.p.push_back(corners[(first + k) % n]);
        walked += network.path_length(layout.edge_handle(hs[(first + k) % n]).idx());
      }
      curve.t.push_back(1);
      curve.p.push_back(corners[(first + k) % n]);
      fs.curve.push_back(std::move(curve));
    }
  }

  // The quad layout: sub-patches, their sides and the segments they share.
  const bool split = std::any_of(face_sides.begin(), face_sides.end(), [](const FaceSides& fs) { return fs.chain.size() != 4; });
  // A split layout's sub-patches are cut out of each face's polygon map; a
  // quad layout is parametrized seamlessly once the counts are known.
  if (split) {
    patch_mesh = make_patch_mesh(network);
    for (int f = 0; f < num_f; ++f) {
      const int n = static_cast<int>(layout.valence(layout.face_handle(f)));
      maps.emplace_back(patch_mesh, f, regular_polygon(n));
      if (maps.back().map().weights == DiskMapWeights::Uniform) {
        ++result.uniform_weight_patches;
        result.notices.push_back("patch of layout face " + std::to_string(f) +
                                 ": mean-value map folded; used uniform weights");
      }
    }
  }
  QuadLayout& quad_layout = result.layout;
  quad_layout.split = split;
  quad_layout.num_nodes = split ? num_v + num_c + num_f : num_v;
  std::vector<Segment> segments;
  std::vector<SubPatch> sub_patches;
  auto chain_segment = [](int from, int to, int chain, double t0, double t1) {
    Segment s;
    s.from_node = from;
    s.to_node = to;
    s.chain = chain;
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
  for (int c = 0; c < num_c; ++c) {
    const int a = layout.from_vertex_handle(chains[c].halfedges.front()).idx();
    const int b = layout.to_vertex_handle(chains[c].halfedges.back()).idx();
    if (!split) {
      segments.push_back(chain_segment(a, b, c, 0.0, 1.0));
    } else {
      segments.push_back(chain_segment(a, num_v + c, c, 0.0, 0.5));  // 2c
      segments.push_back(chain_segment(num_v + c, b, c, 0.5, 1.0));  // 2c + 1
    }
  }
  for (int f = 0; f < num_f; ++f) {
    const FaceSides& fs = face_sides[f];
    const int m = static_cast<int>(fs.chain.size());
    if (!split) {
      SubPatch s;
      for (int k = 0; k < 4; ++k) {
        s.nodes[k] = fs.corner_vertex[k];
        s.sides[k] = {fs.chain[k], !fs.forward[k]};
        s.domain[k] = fs.curve[k];
      }
      s.face = f;
      sub_patches.push_back(s);
      continue;
    }
    const int centre = num_v + num_c + f;
    const int first_spoke = static_cast<int>(segments.size());
    for (int k = 0; k < m; ++k)  // spoke k: centre -> midpoint of side k
      segments.push_back(spoke(centre, num_v + fs.chain[k], f, fs.curve[k].at(0.5)));
    for (int k = 0; k < m; ++k) {
      const int prev = (k + m - 1) % m;
      SubPatch s;
      s.nodes = {fs.corner_vertex[k], num_v + fs.chain[k], centre, num_v + fs.chain[prev]};
      // Side 0: the first half of side k in face order; side 3: the second half of side prev.
      s.sides[0] = {2 * fs.chain[k] + (fs.forward[k] ? 0 : 1), !fs.forward[k]};
      s.sides[1] = {first_spoke + k, true};
      s.sides[2] = {first_spoke + prev, false};
      s.sides[3] = {2 * fs.chain[prev] + (fs.forward[prev] ? 1 : 0), !fs.forward[prev]};
      const Eigen::Vector2d centre_uv = Eigen::Vector2d::Zero();
      s.domain = {fs.curve[k].part(0, 0.5), DomainCurve::line(fs.curve[k].at(0.5), centre_uv),
                  DomainCurve::line(centre_uv, fs.curve[prev].at(0.5)), fs.curve[prev].part(0.5, 1)};
      s.face = f;
      sub_patches.push_back(s);
    }
  }
  for (const auto& s : sub_patches) {
    quad_layout.patches.push_back(s.nodes);
    quad_layout.patch_face.push_back(s.face);
  }

  // Segment lengths on the surface; spokes measured by lifting samples.
  for (auto& seg : segments) {
    if (seg.chain >= 0) {
      seg.length = (seg.t1 - seg.t0) * chains[seg.chain].length;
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
    for (const auto& s : sub_patches)
      total += static_cast<double>(counts[chord[s.sides[0].segment]]) * counts[chord[s.sides[1].segment]];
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

  // Points: nodes, then the interior samples of every segment, then grids.
  QuadMesh& qm = result.mesh;
  auto add_point = [&](const SurfacePoint& p) {
    qm.points.push_back(p.position);
    qm.point_normals.push_back(p.normal);
    return static_cast<int>(qm.points.size()) - 1;
  };
  qm.node_points.assign(quad_layout.num_nodes, -1);
  for (int v = 0; v < num_v; ++v) {
    if (!is_corner(layout.vertex_handle(v))) continue;  // a point on its side, like any other
    SurfacePoint p;
    const int t_v = network.landmarks[v];
    p.position = mesh.position(t_v);
    p.normal = mesh.vertex_normal(t_v).normalized();
    qm.node_points[v] = add_point(p);
  }
  if (split) {
    for (int c = 0; c < num_c; ++c) qm.node_points[num_v + c] = add_point(chain_point(mesh, chains[c], 0.5));
    for (int f = 0; f < num_f; ++f) qm.node_points[num_v + num_c + f] = add_point(*maps[f].lift({0, 0}));
  }
  std::optional<SeamlessParametrization> seamless;
  // Per chain of a quad layout: a face with that side, which side, and whether it runs along the chain.
  std::vector<std::array<int, 3>> chain_face_side(num_c, {-1, -1, 0});
  if (!split) {
    double rectangle_area = 0, surface_area = 0;
    for (const auto& s : sub_patches)
      rectangle_area += double(counts[chord[s.sides[0].segment]]) * counts[chord[s.sides[1].segment]];
    for (int t = 0; t < mesh.num_faces(); ++t)
      if (network.face_patch[t] >= 0) surface_area += 0.5 * mesh.face_area_normal(t).norm();
    SeamlessSettings settings;
    // One plane unit per quad edge, scaled so that the rectangles' total area is the surface's.
    settings.unit_length = std::sqrt(surface_area / rectangle_area);
    patch_mesh = make_patch_mesh(network);
    std::vector<RectanglePatch> rectangles(num_f);
    for (int f = 0; f < num_f; ++f) {
      const FaceSides& fs = face_sides[f];
      const SubPatch& s = sub_patches[f];
      RectanglePatch& r = rectangles[f];
      r.layout_face = f;
      r.width = counts[chord[s.sides[0].segment]];
      r.height = counts[chord[s.sides[1].segment]];
      const auto& loop = patch_mesh.boundary[f];
      for (int k = 0; k < 4; ++k) {
        r.loop_corner[k] = static_cast<int>(std::find(loop.begin(), loop.end(), network.landmarks[fs.corner_vertex[k]]) - loop.begin());
        if (chain_face_side[fs.chain[k]][0] < 0) chain_face_side[fs.chain[k]] = {f, k, fs.forward[k]};
      }
    }
    seamless.emplace(patch_mesh, std::move(rectangles), settings);
    result.parametrization_energy = {seamless->energy().front(), seamless->energy().back()};
    result.parametrization_iterations = static_cast<int>(seamless->energy().size()) - 1;
  }
  auto rectangle_corner = [&](int f, int k) -> Eigen::Vector2d {
    const SubPatch& s = sub_patches[f];
    const double a = counts[chord[s.sides[0].segment]], b = counts[chord[s.sides[1].segment]];
    const Eigen::Vector2d corner[4] = {{0, 0}, {a, 0}, {a, b}, {0, b}};
    return corner[k % 4];
  };
  auto lift_seamless = [&](int f, const Eigen::Vector2d& uv, int* hint) {
    const auto p = seamless->lift(f, uv, hint);
    if (!p)
      throw std::runtime_error("quad mesh: the point (" + std::to_string(uv.x()) + ", " + std::to_string(uv.y()) +
                               ") of layout face " + std::to_string(f) + " is on no triangle of the parametrization");
    return *p;
  };

  result.dividing_edges_split = patch_mesh.dividing_edges_split;
  std::vector<std::vector<int>> segment_points(segments.size());
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& seg = segments[i];
    const int n = counts[chord[i]];
    int hint = -1;
    for (int k = 1; k < n; ++k) {
      const double s = double(k) / n;
      if (seamless) {
        const auto [f, side, forward] = chain_face_side[seg.chain];
        const Eigen::Vector2d from = rectangle_corner(f, forward ? side : side + 1);
        const Eigen::Vector2d to = rectangle_corner(f, forward ? side + 1 : side);
        segment_points[i].push_back(add_point(lift_seamless(f, from + s * (to - from), &hint)));
      } else if (seg.chain >= 0) {
        segment_points[i].push_back(add_point(chain_point(mesh, chains[seg.chain], seg.t0 + s * (seg.t1 - seg.t0))));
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
        else if (seamless) {
          at(i, j) = add_point(lift_seamless(s.face, Eigen::Vector2d(i, j), &hint));
        } else {
          const double u = double(i) / a, v = double(j) / b;
          const Eigen::Vector2d uv = s.coons(u, v);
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
  if (options.relax) {
    std::vector<char> pinned(qm.points.size(), 0);
    for (int p : qm.node_points)
      if (p >= 0) pinned[p] = 1;
    std::map<std::pair<int, int>, int> edge_uses;
    for (const auto& q : qm.quads)
      for (int k = 0; k < 4; ++k) ++edge_uses[std::minmax(q[k], q[(k + 1) % 4])];
    for (const auto& [edge, uses] : edge_uses)
      if (uses == 1) pinned[edge.first] = pinned[edge.second] = 1;
    std::vector<char> in_surface(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f) in_surface[f] = network.face_patch[f] >= 0;
    result.relaxation = relax_quads(qm, mesh, in_surface, pinned);
  }
  return result;
}

}  // namespace quad
