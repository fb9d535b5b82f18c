#include "map/surface_map.hpp"

#include "chart_pair.hpp"

#include "embed/errors.hpp"
#include "quad/seamless_parametrization.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

namespace map {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<Kernel::Triangle_3>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>>>;
Kernel::Point_3 cgal_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct SurfaceLocator::Impl {
  explicit Impl(const embed::RefinableMesh& mesh) : mesh_(mesh) {
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const auto v = mesh.face_vertices(f);
      triangles_.emplace_back(cgal_point(mesh.position(v[0])), cgal_point(mesh.position(v[1])),
                              cgal_point(mesh.position(v[2])));
    }
    tree_.rebuild(triangles_.begin(), triangles_.end());
    tree_.accelerate_distance_queries();
  }
  SurfacePoint locate(const Eigen::Vector3d& p) const {
    const auto hit = tree_.closest_point_and_primitive(cgal_point(p));
    SurfacePoint s;
    s.face = static_cast<int>(hit.second - triangles_.begin());
    const auto v = mesh_.face_vertices(s.face);
    const Eigen::Vector3d a = mesh_.position(v[0]), b = mesh_.position(v[1]), c = mesh_.position(v[2]);
    const Eigen::Vector3d q(hit.first.x(), hit.first.y(), hit.first.z());
    // Barycentric coordinates by sub-triangle areas (q lies in the triangle).
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double area = n.squaredNorm();
    s.barycentric = Eigen::Vector3d((b - q).cross(c - q).dot(n), (c - q).cross(a - q).dot(n),
                                    (a - q).cross(b - q).dot(n)) / area;
    s.barycentric = s.barycentric.cwiseMax(0.0);
    s.barycentric /= s.barycentric.sum();
    return s;
  }

  const embed::RefinableMesh& mesh_;
  Triangles triangles_;
  Tree tree_;
};

SurfaceLocator::SurfaceLocator(const embed::RefinableMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
SurfaceLocator::~SurfaceLocator() = default;
SurfacePoint SurfaceLocator::locate(const Eigen::Vector3d& p) const { return impl_->locate(p); }

namespace {

/// The surface point at mesh vertex v.
SurfacePoint at_vertex(const embed::RefinableMesh& mesh, int v) {
  const int h = mesh.is_boundary_vertex(v) ? mesh.ccw_rotated(mesh.out_halfedge(v)) : mesh.out_halfedge(v);
  SurfacePoint p;
  p.face = mesh.face(h);
  const auto fv = mesh.face_vertices(p.face);
  for (int k = 0; k < 3; ++k) p.barycentric[k] = fv[k] == v ? 1.0 : 0.0;
  return p;
}

/// The common domain: layout face f as the regular polygon of unit side, its
/// corners where the patch mesh's loop has them.
std::vector<quad::PolygonPatch> domain_polygons(const quad::PatchMesh& patch_mesh, int num_faces) {
  std::vector<quad::PolygonPatch> polygons(num_faces);
  for (int f = 0; f < num_faces; ++f) {
    quad::PolygonPatch& p = polygons[f];
    p.layout_face = f;
    p.loop_corner = patch_mesh.corner_index[f];
    const auto corners = quad::regular_polygon(static_cast<int>(p.loop_corner.size()));
    const double side = (corners[1] - corners[0]).norm();
    for (const auto& c : corners) p.corners.push_back(c / side);
  }
  return polygons;
}

/// The composed map's energy: MIPS, the conformal distortion, per area of
/// A. It is at least 4 at every point and 4 exactly where the map is a
/// similarity, however B's metric is read, so a mesh mapped onto itself
/// stays near the identity (measured in part per area of B,
/// DistortionSettings::plane_area_weight, the map can gain by errors of
/// that reading). Blends with the symmetric Dirichlet energy, or half per
/// area of B, gave more flipped triangles on cat/horse and the rabbits
/// (docs/BENCHMARKS.md).
const quad::DistortionSettings kMapEnergy{1.0, 0.0, 0, 0, {}};

/// Each model's own chart is the start of the map's optimization, and how
/// well the two charts fit decides most of the map's distortion: on
/// cat/horse 10, 20, 30, 40 and 50 iterations gave mean conformal ratios
/// of 2.30, 2.25, 2.15, 2.05 and 2.00 and 130, 81, 50, 39 and 38 flipped
/// triangles (both charts: 7 s at 10, 28 s at 40; 100 took 70 s and gave
/// 2.16 and 46). The domain's cone angles (60 degrees per triangle at a
/// landmark) are far from the surfaces', so the charts themselves stay
/// distorted; only their fit matters.
constexpr int kChartIterations = 40;

/// One model's chart onto the domain, its plane unit chosen so that the
/// domain's area is the model's.
Chart make_chart(const quad::PatchMesh& patch_mesh, const std::vector<quad::PolygonPatch>& polygons, int iterations) {
  double domain_area = 0, surface_area = 0;
  for (const auto& p : polygons) {
    const size_t n = p.corners.size();
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d a = p.corners[k], b = p.corners[(k + 1) % n];
      domain_area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    for (int t : patch_mesh.faces[p.layout_face]) surface_area += 0.5 * patch_mesh.mesh.face_area_normal(t).norm();
  }
  quad::SeamlessSettings settings;
  settings.unit_length = std::sqrt(surface_area / domain_area);
  // The composed map's energy, so that the start is already of its kind.
  settings.solver = {kMapEnergy.conformal_weight, 0.0, iterations, 1e-4, {}};
  settings.corner_weight = 0;  // measured for quads only
  return quad::SeamlessParametrization(patch_mesh, polygons, settings);
}

/// The metric tensor of a chart's inverse (domain -> surface, in model units
/// of that chart) on one of its triangles, in the triangle's own chart.
Eigen::Matrix2d triangle_metric(const Chart& chart, int triangle) {
  const auto corners = chart.triangle_uv(triangle);
  Eigen::Matrix2d plane;
  plane.col(0) = corners[1] - corners[0];
  plane.col(1) = corners[2] - corners[0];
  const Eigen::Matrix2d jacobian = quad::rest_edge_matrix(chart.problem().rest[triangle]) * plane.inverse();
  return jacobian.transpose() * jacobian;
}

/// Per triangle and corner, the chart's metric at that corner's vertex, in
/// the triangle's own chart: the mean of the triangles around the vertex,
/// each turned into this chart by the transitions crossed on the way. Read
/// between the corners by barycentric coordinates, the metric is then
/// continuous, so the map's energy does not jump when a point crosses an
/// edge of the chart. At a landmark the transitions round the vertex do not
/// come back to the identity (the domain's cone), there is no common frame,
/// and each triangle keeps its own metric.
std::vector<std::array<Eigen::Matrix2d, 3>> corner_metrics(const Chart& chart, const quad::PatchMesh& patches) {
  const int num_triangles = static_cast<int>(chart.triangle_faces().size());
  std::vector<Eigen::Matrix2d> own(num_triangles);
  for (int t = 0; t < num_triangles; ++t) own[t] = triangle_metric(chart, t);
  std::vector<std::array<Eigen::Matrix2d, 3>> metric(num_triangles);
  for (int t = 0; t < num_triangles; ++t) {
    const auto tv = patches.mesh.face_vertices(chart.triangle_faces()[t]);
    for (int k = 0; k < 3; ++k) {
      const int v = tv[k];
      Eigen::Matrix2d sum = own[t];
      int count = 1;
      // Round the vertex: leave each triangle across its other edge at v.
      int current = t, across = (k + 1) % 3;  // the edge opposite corner `across`
      Chart::Motion into_current;             // from t's chart into current's
      bool closed = false;
      for (int step = 0; step < 64; ++step) {
        const int next = chart.neighbour(current, across);
        if (next < 0) break;
        into_current = chart.crossing(current, across).after(into_current);
        if (next == t) {
          closed = true;
          break;
        }
        const Eigen::Matrix2d& r = into_current.rotation;
        sum += r.transpose() * own[next] * r;
        ++count;
        // In `next`, the edge at v that was not crossed: the one opposite
        // the far end of the crossed edge.
        const auto nv = patches.mesh.face_vertices(chart.triangle_faces()[next]);
        const auto cv = patches.mesh.face_vertices(chart.triangle_faces()[current]);
        const int shared_far = cv[(across + 1) % 3] == v ? cv[(across + 2) % 3] : cv[(across + 1) % 3];
        for (int j = 0; j < 3; ++j)
          if (nv[j] == shared_far) across = j;
        current = next;
      }
      const bool flat = closed && (into_current.rotation - Eigen::Matrix2d::Identity()).norm() < 1e-9;
      metric[t][k] = flat ? Eigen::Matrix2d(sum / count) : own[t];
    }
  }
  return metric;
}

/// Per triangle of A's chart, B's metric under it as the solver's plane
/// metric: L^T L is B's metric tensor at the triangle's centroid (`located`
/// in B), seen from A's patch chart; if `moving`, L's slope is that of the
/// tensor read linearly across B's triangle there, else 0.
std::vector<quad::PlaneMetric> metric_under(const Chart& a_chart, const Chart& b_chart,
                                            const std::vector<std::array<Eigen::Matrix2d, 3>>& b_metric,
                                            const std::vector<Chart::Location>& located, bool moving) {
  std::vector<quad::PlaneMetric> metric(located.size());
  for (size_t t = 0; t < located.size(); ++t) {
    const Chart::Location& where = located[t];
    const auto& g = b_metric[where.triangle];
    const Eigen::Matrix2d& r = where.into_triangle_chart.rotation;
    Eigen::Vector3d bary = where.barycentric.cwiseMax(0.0);
    bary /= bary.sum();
    const Eigen::Matrix2d tensor = r.transpose() * (bary[0] * g[0] + bary[1] * g[1] + bary[2] * g[2]) * r;
    const Eigen::Matrix2d u = Eigen::LLT<Eigen::Matrix2d>(tensor).matrixU();
    quad::PlaneMetric& m = metric[t];
    m.at = u;
    const auto uv = a_chart.triangle_uv(static_cast<int>(t));
    m.origin = (uv[0] + uv[1] + uv[2]) / 3;
    if (!moving) continue;
    // d(beta_1, beta_2)/dc = P^-1 R, P B's edge matrix; beta_0 = 1 - beta_1 - beta_2.
    const auto corners = b_chart.triangle_uv(where.triangle);
    Eigen::Matrix2d plane;
    plane.col(0) = corners[1] - corners[0];
    plane.col(1) = corners[2] - corners[0];
    const Eigen::Matrix2d dbeta = plane.inverse() * r;
    const Eigen::Matrix2d u_inverse = u.inverse();
    for (int a = 0; a < 2; ++a) {
      const Eigen::Matrix2d d_tensor = r.transpose() * (dbeta(0, a) * (g[1] - g[0]) + dbeta(1, a) * (g[2] - g[0])) * r;
      // The upper Cholesky factor's derivative: dU = phi(U^-T dG U^-1) U,
      // phi keeping the upper triangle with half the diagonal.
      Eigen::Matrix2d x = u_inverse.transpose() * d_tensor * u_inverse;
      x(1, 0) = 0;
      x(0, 0) /= 2;
      x(1, 1) /= 2;
      m.slope[a] = x * u;
    }
  }
  return metric;
}

double composed_energy(const Chart& chart, std::vector<quad::PlaneMetric> metric) {
  quad::DistortionProblem problem = chart.problem();
  problem.plane_metric = std::move(metric);
  return quad::distortion_energy(problem, chart.variables(), kMapEnergy);
}

/// The map from the original vertices of `from` (those of `from_mesh`) to
/// the original mesh `to_mesh`: each vertex's chart coordinates walked to in
/// the other chart from its triangle's centroid (`located` there);
/// landmarks exactly onto landmarks.
VertexMap lift_vertices(const embed::PathNetwork& from, const embed::RefinableMesh& from_mesh,
                        const quad::PatchMesh& from_patches, const Chart& from_chart, const embed::PathNetwork& to,
                        const embed::RefinableMesh& to_mesh, const SurfaceLocator& on_to_mesh, const Chart& to_chart,
                        const std::vector<Chart::Location>& located) {
  const int n = from_mesh.num_vertices();
  VertexMap m;
  m.image.resize(n);
  std::vector<char> done(n, 0);
  for (size_t i = 0; i < from.landmarks.size(); ++i) {
    m.image[from.landmarks[i]] = at_vertex(to_mesh, to.landmarks[i]);
    done[from.landmarks[i]] = 1;
  }
  for (size_t t = 0; t < from_chart.triangle_faces().size(); ++t) {
    const auto fv = from_patches.mesh.face_vertices(from_chart.triangle_faces()[t]);
    const auto uv = from_chart.triangle_uv(static_cast<int>(t));
    for (int k = 0; k < 3; ++k) {
      const int v = fv[k];
      if (v >= n || done[v]) continue;  // made by refinement, or mapped already
      const auto p = to_chart.walk(located[t], uv[k]);
      if (!p) throw std::logic_error("a point of layout face " + std::to_string(from_chart.triangle_patch()[t]) +
                                     " maps outside its partner");
      m.image[v] = on_to_mesh.locate(to_chart.surface_point(*p).position);
      done[v] = 1;
    }
  }
  // Vertices left are outside every patch (beyond a disk layout): face -1.
  return m;
}

}  // namespace

std::vector<std::string> check_compatible(const embed::PathNetwork& a, const embed::PathNetwork& b) {
  std::vector<std::string> problems;
  const auto &la = a.layout_mesh(), &lb = b.layout_mesh();
  if (la.n_vertices() != lb.n_vertices() || la.n_edges() != lb.n_edges() || la.n_faces() != lb.n_faces()) {
    problems.push_back("the layouts differ: " + std::to_string(la.n_vertices()) + "/" + std::to_string(la.n_edges()) +
                       "/" + std::to_string(la.n_faces()) + " against " + std::to_string(lb.n_vertices()) + "/" +
                       std::to_string(lb.n_edges()) + "/" + std::to_string(lb.n_faces()) + " vertices/edges/faces");
    return problems;
  }
  for (auto f : la.faces()) {
    std::vector<int> ca, cb;
    for (auto v : la.fv_range(f)) ca.push_back(v.idx());
    for (auto v : lb.fv_range(lb.face_handle(f.idx()))) cb.push_back(v.idx());
    if (ca != cb) {
      problems.push_back("the layouts differ at face " + std::to_string(f.idx()));
      return problems;
    }
  }
  for (auto e : la.edges()) {
    const OpenMesh::HalfedgeHandle ha = la.halfedge_handle(e, 0), hb = lb.halfedge_handle(lb.edge_handle(e.idx()), 0);
    if (la.from_vertex_handle(ha).idx() != lb.from_vertex_handle(hb).idx() ||
        la.to_vertex_handle(ha).idx() != lb.to_vertex_handle(hb).idx()) {
      problems.push_back("the layouts number their edges differently (edge " + std::to_string(e.idx()) + ")");
      return problems;
    }
  }
  for (const auto* net : {&a, &b}) {
    const std::string which = net == &a ? "A" : "B";
    if (!net->is_complete()) {
      problems.push_back("the embedding on " + which + " is incomplete");
      continue;
    }
    // Cyclic order at each landmark, read off the mesh's rotation: the paths'
    // first steps, counter-clockwise, must follow the layout's rotation.
    const auto& mesh = net->mesh;
    const auto& layout = net->layout_mesh();
    std::map<std::pair<int, int>, int> first_step;  // (landmark, next vertex) -> layout edge
    for (size_t e = 0; e < net->paths.size(); ++e) {
      const auto& p = net->paths[e];
      first_step[{p[0], p[1]}] = static_cast<int>(e);
      first_step[{p.back(), p[p.size() - 2]}] = static_cast<int>(e);
    }
    for (auto l_v : layout.vertices()) {
      const int t_v = net->landmarks[l_v.idx()];
      std::vector<int> around;
      const int start = mesh.out_halfedge(t_v);
      int h = start;
      do {
        const auto it = first_step.find({t_v, mesh.to_vertex(h)});
        if (it != first_step.end()) around.push_back(it->second);
        h = mesh.ccw_rotated(h);
      } while (h != start);
      std::vector<int> expected;
      for (auto l_h : layout.voh_ccw_range(l_v)) expected.push_back(layout.edge_handle(l_h).idx());
      bool same = around.size() == expected.size() && !around.empty();
      if (same) {
        const auto it = std::find(expected.begin(), expected.end(), around.front());
        same = it != expected.end();
        if (same) {
          std::rotate(expected.begin(), it, expected.end());
          same = expected == around;
        }
      }
      if (!same)
        problems.push_back("on " + which + ", the paths around layout vertex " + std::to_string(l_v.idx()) +
                           " are not in the layout's cyclic order");
    }
  }
  return problems;
}

Eigen::Vector3d position(const embed::RefinableMesh& mesh, const SurfacePoint& p) {
  const auto v = mesh.face_vertices(p.face);
  return p.barycentric[0] * mesh.position(v[0]) + p.barycentric[1] * mesh.position(v[1]) +
         p.barycentric[2] * mesh.position(v[2]);
}

namespace {

/// One triangle of `source` under `map`: unmapped (a corner outside a disk
/// layout), flipped (its image faces against the target's normals there, or
/// has no area), or mapped, with its Jacobian between the two triangles'
/// own orthonormal frames.
struct TriangleImage {
  enum class State { Unmapped, Flipped, Mapped } state = State::Unmapped;
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();
  double source_area = 0, image_area = 0;
  /// Cosine between the image's normal and the target's there (the flip
  /// test's margin); 0 where unmapped.
  double facing = 0;
};

/// A triangle's edge vectors u, w in its own orthonormal frame (x along u),
/// as the columns of a matrix of positive determinant.
Eigen::Matrix2d edge_frame(const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
  const Eigen::Vector3d x = u.normalized(), y = (u.cross(w)).cross(u).normalized();
  Eigen::Matrix2d m;
  m << u.dot(x), w.dot(x), u.dot(y), w.dot(y);
  return m;
}

TriangleImage triangle_image(const embed::RefinableMesh& source, const VertexMap& map,
                             const embed::RefinableMesh& target, int f) {
  TriangleImage t;
  const auto v = source.face_vertices(f);
  if (map.image[v[0]].face < 0 || map.image[v[1]].face < 0 || map.image[v[2]].face < 0) return t;
  const Eigen::Vector3d a = source.position(v[0]), e1 = source.position(v[1]) - a, e2 = source.position(v[2]) - a;
  Eigen::Vector3d p[3], surface_normal = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    p[k] = position(target, map.image[v[k]]);
    surface_normal += target.face_area_normal(map.image[v[k]].face).normalized();
  }
  const Eigen::Vector3d f1 = p[1] - p[0], f2 = p[2] - p[0];
  const Eigen::Vector3d image_normal = f1.cross(f2);
  t.source_area = 0.5 * e1.cross(e2).norm();
  t.image_area = 0.5 * image_normal.norm();
  t.facing = image_normal.normalized().dot(surface_normal.normalized());
  if (!(image_normal.dot(surface_normal) > 0)) {
    t.state = TriangleImage::State::Flipped;
    return t;
  }
  t.state = TriangleImage::State::Mapped;
  t.jacobian = edge_frame(f1, f2) * edge_frame(e1, e2).inverse();
  return t;
}

/// Singular values s1 >= s2 of a 2x2 matrix: s1^2 + s2^2 = |J|_F^2, s1 s2 = |det J|.
Eigen::Vector2d singular_values(const Eigen::Matrix2d& j) {
  const double frobenius = j.squaredNorm(), det = std::abs(j.determinant());
  const double root = std::sqrt(std::max(0.0, frobenius * frobenius - 4 * det * det));
  return {std::sqrt((frobenius + root) / 2), std::sqrt(std::max(0.0, (frobenius - root) / 2))};
}

/// The conformal ratio s1 / s2 of a mapped triangle's image; infinity where
/// measure_distortion counts it flipped (also when s2 is 0).
double conformal_ratio(const TriangleImage& t) {
  if (t.state == TriangleImage::State::Flipped) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d s = singular_values(t.jacobian);
  return s[1] > 0 ? s[0] / s[1] : std::numeric_limits<double>::infinity();
}

}  // namespace

Distortion measure_distortion(const embed::RefinableMesh& source, const VertexMap& map,
                              const embed::RefinableMesh& target) {
  Distortion d;
  const int num_faces = source.num_faces();
  std::vector<Eigen::Matrix2d> jacobians(num_faces, Eigen::Matrix2d::Zero());
  std::vector<char> mapped(num_faces, 0);
  d.flipped.assign(num_faces, 0);
  double source_area = 0, image_area = 0;
  for (int f = 0; f < num_faces; ++f) {
    const TriangleImage t = triangle_image(source, map, target, f);
    if (t.state == TriangleImage::State::Unmapped) continue;
    mapped[f] = 1;
    source_area += t.source_area;
    image_area += t.image_area;
    if (t.state == TriangleImage::State::Flipped) {
      d.flipped[f] = 1;
      ++d.flipped_count;
      continue;
    }
    jacobians[f] = t.jacobian;
  }
  const double scale = source_area > 0 ? std::sqrt(image_area / source_area) : 1.0;
  d.area_ratio.assign(num_faces, std::nan(""));
  d.conformal_ratio.assign(num_faces, std::nan(""));
  d.symmetric_dirichlet.assign(num_faces, std::nan(""));
  int counted = 0;
  for (int f = 0; f < num_faces; ++f) {
    if (!mapped[f] || d.flipped[f]) continue;
    const Eigen::Vector2d s = singular_values(jacobians[f]) / scale;
    if (!(s[1] > 0)) {
      d.flipped[f] = 1;
      ++d.flipped_count;
      continue;
    }
    d.area_ratio[f] = s[0] * s[1];
    d.conformal_ratio[f] = s[0] / s[1];
    d.symmetric_dirichlet[f] = (s[0] * s[0] + s[1] * s[1] + 1 / (s[0] * s[0]) + 1 / (s[1] * s[1])) / 4;
    const double area = std::max(d.area_ratio[f], 1 / d.area_ratio[f]);
    d.max_area_ratio = std::max(d.max_area_ratio, area);
    d.mean_area_ratio += area;
    d.max_conformal_ratio = std::max(d.max_conformal_ratio, d.conformal_ratio[f]);
    d.mean_conformal_ratio += d.conformal_ratio[f];
    d.max_symmetric_dirichlet = std::max(d.max_symmetric_dirichlet, d.symmetric_dirichlet[f]);
    d.mean_symmetric_dirichlet += d.symmetric_dirichlet[f];
    ++counted;
  }
  if (counted > 0) {
    d.mean_area_ratio /= counted;
    d.mean_conformal_ratio /= counted;
    d.mean_symmetric_dirichlet /= counted;
  }
  return d;
}

namespace {

/// The faces round each source vertex, and which vertices a repair of the
/// vertex map must leave where they are.
struct VertexStars {
  std::vector<std::vector<int>> faces_at;
  std::vector<char> fixed;
};

VertexStars vertex_stars(const embed::RefinableMesh& source, const VertexMap& map,
                         const std::vector<int>& fixed_vertices) {
  const int n = source.num_vertices();
  VertexStars stars{std::vector<std::vector<int>>(n), std::vector<char>(n, 0)};
  for (int f = 0; f < source.num_faces(); ++f)
    for (int v : source.face_vertices(f)) stars.faces_at[v].push_back(f);
  for (int v : fixed_vertices) stars.fixed[v] = 1;
  // Next to an unmapped vertex (the rim of a disk layout's region) a move
  // could leave the region: those stay too.
  for (int f = 0; f < source.num_faces(); ++f) {
    const auto fv = source.face_vertices(f);
    if (map.image[fv[0]].face < 0 || map.image[fv[1]].face < 0 || map.image[fv[2]].face < 0)
      for (int v : fv) stars.fixed[v] = 1;
  }
  return stars;
}

/// Points for moving v's image to: from its position on the way to the mean
/// of its neighbours' images (a neighbour listed twice counts twice), at
/// each of `steps`; then round it in the tangent plane of its face, eight
/// at each of `radii` times their mean distance. None without neighbours.
std::vector<Eigen::Vector3d> points_round(const embed::RefinableMesh& target, const VertexMap& map, int v,
                                          const std::vector<int>& neighbours, std::initializer_list<double> steps,
                                          std::initializer_list<double> radii) {
  if (neighbours.empty()) return {};
  const Eigen::Vector3d from = position(target, map.image[v]);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double spacing = 0;
  for (int w : neighbours) {
    const Eigen::Vector3d p = position(target, map.image[w]);
    mean += p;
    spacing += (p - from).norm();
  }
  mean /= static_cast<double>(neighbours.size());
  spacing /= static_cast<double>(neighbours.size());
  std::vector<Eigen::Vector3d> points;
  for (double step : steps) points.push_back(from + step * (mean - from));
  const Eigen::Vector3d normal = target.face_area_normal(map.image[v].face).normalized();
  const Eigen::Vector3d t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  for (double radius : radii)
    for (int k = 0; k < 8; ++k)
      points.push_back(from + radius * spacing * (std::cos(k * EIGEN_PI / 4) * t1 + std::sin(k * EIGEN_PI / 4) * t2));
  return points;
}

}  // namespace

int untangle_vertex_map(const embed::RefinableMesh& source, VertexMap& map, const embed::RefinableMesh& target,
                        const SurfaceLocator& on_target, const std::vector<int>& fixed_vertices, double worst_allowed) {
  const VertexStars stars = vertex_stars(source, map, fixed_vertices);
  const auto& faces_at = stars.faces_at;
  const auto& fixed = stars.fixed;
  auto is_flipped = [&](int f) {
    const TriangleImage t = triangle_image(source, map, target, f);
    return t.state != TriangleImage::State::Unmapped && std::isinf(conformal_ratio(t));
  };
  // Round v: its flipped triangles, their images' area, and the largest
  // conformal ratio of the others.
  struct Star {
    int flipped = 0;
    double flipped_area = 0, worst = 1;
  };
  auto star = [&](int v) {
    Star s;
    for (int f : faces_at[v]) {
      const TriangleImage t = triangle_image(source, map, target, f);
      if (t.state == TriangleImage::State::Unmapped) continue;
      const double r = conformal_ratio(t);
      if (std::isinf(r)) {
        ++s.flipped;
        s.flipped_area += t.image_area;
      } else {
        s.worst = std::max(s.worst, r);
      }
    }
    return s;
  };
  // Better: fewer flipped, or as many with less flipped area (a cluster of
  // flipped triangles may need one vertex to go part of the way first).
  auto better = [](const Star& x, const Star& y) {
    return x.flipped < y.flipped || (x.flipped == y.flipped && x.flipped_area < 0.99 * y.flipped_area);
  };
  int moves = 0;
  // Rounds that only shrink flipped areas end after a few: the area is a
  // guide, the count is what is wanted.
  int fewest_flipped = std::numeric_limits<int>::max(), rounds_without_fewer = 0;
  // Each point tried costs a closest-point query and its triangles (a few
  // microseconds): a map folded in tens of thousands of triangles would take
  // minutes, and is not what this repairs.
  long long tries_left = 5'000'000;
  for (int round = 0; round < 50 && rounds_without_fewer < 5 && tries_left > 0; ++round) {
    std::vector<int> candidates;
    int flipped = 0;
    for (int f = 0; f < source.num_faces(); ++f)
      if (is_flipped(f)) {
        ++flipped;
        for (int v : source.face_vertices(f))
          if (!fixed[v] && map.image[v].face >= 0) candidates.push_back(v);
      }
    rounds_without_fewer = flipped < fewest_flipped ? 0 : rounds_without_fewer + 1;
    fewest_flipped = std::min(fewest_flipped, flipped);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    int round_moves = 0;
    for (int v : candidates) {
      const Star before = star(v);
      if (before.flipped == 0) continue;  // an earlier move mended it
      const Eigen::Vector3d from = position(target, map.image[v]);
      // Where to try: on the way to the mean of its neighbours' images;
      // round it in the tangent plane, at fractions of their mean distance;
      // and just across the far edge of each flipped triangle (its foot on
      // that edge's line, and past it).
      std::vector<int> neighbours;  // each once per triangle of v's
      for (int f : faces_at[v])
        for (int w : source.face_vertices(f))
          if (w != v && map.image[w].face >= 0) neighbours.push_back(w);
      std::vector<Eigen::Vector3d> tries =
          points_round(target, map, v, neighbours, {1.5, 1.0, 0.75, 0.5, 0.25, 0.125}, {0.1, 0.3, 0.6});
      for (int f : faces_at[v]) {
        if (!is_flipped(f)) continue;
        const auto fv = source.face_vertices(f);
        const int k = static_cast<int>(std::find(fv.begin(), fv.end(), v) - fv.begin());
        if (map.image[fv[(k + 1) % 3]].face < 0 || map.image[fv[(k + 2) % 3]].face < 0) continue;
        const Eigen::Vector3d q = position(target, map.image[fv[(k + 1) % 3]]),
                              edge = position(target, map.image[fv[(k + 2) % 3]]) - q;
        if (!(edge.squaredNorm() > 0)) continue;
        const Eigen::Vector3d foot = q + edge.dot(from - q) / edge.squaredNorm() * edge;
        for (double past : {0.1, 0.3, 1.0}) tries.push_back(foot + past * (foot - from));
      }
      SurfacePoint best = map.image[v];
      Star best_star = before;
      tries_left -= static_cast<long long>(tries.size());
      for (const Eigen::Vector3d& p : tries) {
        map.image[v] = on_target.locate(p);
        const Star now = star(v);
        if (better(now, best_star) && now.worst <= std::max(before.worst, worst_allowed)) {
          best = map.image[v];
          best_star = now;
        }
      }
      map.image[v] = best;
      round_moves += better(best_star, before);
    }
    moves += round_moves;
    if (round_moves == 0) break;
  }
  return moves;
}

int unfold_vertex_map(const embed::RefinableMesh& source, VertexMap& map, const embed::RefinableMesh& target,
                      const SurfaceLocator& on_target, const std::vector<int>& fixed_vertices, double worst_allowed) {
  const VertexStars stars = vertex_stars(source, map, fixed_vertices);
  const auto& faces_at = stars.faces_at;
  const int n = source.num_vertices();
  std::vector<std::vector<int>> ring(n);
  for (int v = 0; v < n; ++v) {
    for (int f : faces_at[v])
      for (int w : source.face_vertices(f))
        if (w != v) ring[v].push_back(w);
    std::sort(ring[v].begin(), ring[v].end());
    ring[v].erase(std::unique(ring[v].begin(), ring[v].end()), ring[v].end());
  }
  auto mapped_star = [&](int v) {
    if (map.image[v].face < 0 || faces_at[v].empty()) return false;
    for (int w : ring[v])
      if (map.image[w].face < 0) return false;
    return true;
  };
  // Folded: one of its image triangles turns the other way in the plane of
  // them all (their area normals summed).
  auto folded = [&](int v) {
    if (!mapped_star(v)) return false;
    const Eigen::Vector3d p = position(target, map.image[v]);
    std::vector<Eigen::Vector3d> normals;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int f : faces_at[v]) {
      const auto fv = source.face_vertices(f);
      const int k = static_cast<int>(std::find(fv.begin(), fv.end(), v) - fv.begin());
      normals.push_back((position(target, map.image[fv[(k + 1) % 3]]) - p)
                            .cross(position(target, map.image[fv[(k + 2) % 3]]) - p));
      sum += normals.back();
    }
    return std::any_of(normals.begin(), normals.end(), [&](const Eigen::Vector3d& m) { return !(m.dot(sum) > 0); });
  };
  // What moving `movers` changes: their triangles (a flip counts far more
  // than a fold, so that no fold is traded for one) and the folds of their
  // stars' vertices; and the largest conformal ratio of their triangles.
  struct Local {
    long long bad = 0;
    double worst = 1;
  };
  auto local = [&](const std::vector<int>& movers) {
    std::vector<int> faces, vertices;
    for (int v : movers) {
      faces.insert(faces.end(), faces_at[v].begin(), faces_at[v].end());
      vertices.push_back(v);
      vertices.insert(vertices.end(), ring[v].begin(), ring[v].end());
    }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    Local l;
    for (int f : faces) {
      const double r = conformal_ratio(triangle_image(source, map, target, f));
      if (std::isinf(r)) l.bad += 1000;
      else l.worst = std::max(l.worst, r);
    }
    for (int v : vertices) l.bad += folded(v);
    return l;
  };
  // Where a vertex may go: where it is (so that of a pair one may stay), on
  // the way to the mean of its ring's images, and round it in the tangent plane.
  auto tries_for = [&](int v) { return points_round(target, map, v, ring[v], {0.0, 1.0, 0.75, 0.5, 0.25}, {0.2, 0.5}); };
  int moves = 0;
  // A pair tries 21 x 21 points, each judged on some 20 stars: a map
  // folded in thousands of places would take minutes, and is the
  // untangling's to mend, not this.
  long long tries_left = 1'000'000;
  for (int round = 0; round < 10 && tries_left > 0; ++round) {
    std::vector<int> folds;
    for (int v = 0; v < n; ++v)
      if (folded(v)) folds.push_back(v);
    int round_moves = 0;
    for (int v : folds) {
      // v alone, or v with one of its ring: a fold can need both to move.
      std::vector<int> partners{-1};
      partners.insert(partners.end(), ring[v].begin(), ring[v].end());
      for (int u : partners) {
        if (!folded(v) || tries_left <= 0) break;
        std::vector<int> movers;
        for (int w : {v, u})
          if (w >= 0 && !stars.fixed[w] && mapped_star(w)) movers.push_back(w);
        if (movers.empty() || (u >= 0 && movers.size() < 2 && movers[0] == v)) continue;
        const Local before = local(movers);
        const std::vector<Eigen::Vector3d> first = tries_for(movers[0]);
        const std::vector<Eigen::Vector3d> second =
            movers.size() > 1 ? tries_for(movers[1]) : std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero()};
        std::vector<SurfacePoint> best;
        for (int w : movers) best.push_back(map.image[w]);
        Local best_local = before;
        const double bound = std::max(before.worst, worst_allowed);
        tries_left -= static_cast<long long>(first.size() * second.size());
        for (const Eigen::Vector3d& a : first) {
          map.image[movers[0]] = on_target.locate(a);
          for (const Eigen::Vector3d& b : second) {
            if (movers.size() > 1) map.image[movers[1]] = on_target.locate(b);
            const Local now = local(movers);
            const bool better = now.bad < best_local.bad || (now.bad == best_local.bad && now.worst < 0.99 * best_local.worst);
            if (better && now.worst <= bound) {
              best_local = now;
              for (size_t i = 0; i < movers.size(); ++i) best[i] = map.image[movers[i]];
            }
          }
        }
        for (size_t i = 0; i < movers.size(); ++i) map.image[movers[i]] = best[i];
        round_moves += best_local.bad < before.bad || best_local.worst < before.worst;
      }
    }
    moves += round_moves;
    if (round_moves == 0) break;
  }
  return moves;
}

namespace {

/// The star of one image vertex flattened into the plane of its image
/// triangles (their area normals summed): per triangle round it, J(x) = J0 - x h^T is the Jacobian of the
/// triangle's map when the vertex's image moves to x in that plane (its
/// neighbours' images held). The energy is VertexMapRelaxation's, weighted by
/// the source triangles' areas.
struct FlatStar {
  struct Triangle {
    Eigen::Matrix2d j0;
    Eigen::Vector2d h;
    double weight;
  };
  std::vector<Triangle> triangles;
  double area_weight = 0, scale_squared = 1;

  /// Infinity where a triangle folds in the plane.
  double energy(const Eigen::Vector2d& x) const {
    double e = 0;
    for (const Triangle& t : triangles) e += t.weight * triangle_energy(t, x, nullptr);
    return e;
  }
  Eigen::Vector2d gradient(const Eigen::Vector2d& x) const {
    Eigen::Vector2d g = Eigen::Vector2d::Zero(), triangle_gradient;
    for (const Triangle& t : triangles) {
      triangle_energy(t, x, &triangle_gradient);
      g += t.weight * triangle_gradient;
    }
    return g;
  }

private:
  /// q^2 of one triangle, and its gradient if asked for (where q is finite).
  double triangle_energy(const Triangle& t, const Eigen::Vector2d& x, Eigen::Vector2d* gradient) const {
    const Eigen::Matrix2d j = t.j0 - x * t.h.transpose();
    const double det = j.determinant(), frobenius = j.squaredNorm();
    if (!(det > 0)) {
      if (gradient) gradient->setConstant(std::numeric_limits<double>::quiet_NaN());
      return std::numeric_limits<double>::infinity();
    }
    const double q = frobenius / det + area_weight * (det / scale_squared + scale_squared / det);
    if (gradient) {
      Eigen::Matrix2d cofactor;
      cofactor << j(1, 1), -j(1, 0), -j(0, 1), j(0, 0);
      // d|J|^2/dx = -2 J h, d det/dx = -cof(J) h.
      const Eigen::Vector2d dq = (-2 * j * t.h * det + frobenius * cofactor * t.h) / (det * det) -
                                 area_weight * (1 / scale_squared - scale_squared / (det * det)) * cofactor * t.h;
      *gradient = 2 * q * dq;
    }
    return q * q;
  }
};

/// Newton's method on the flat star from x (a Hessian by differences of
/// the gradient, a gradient step where it is not positive definite), each
/// step at most `spacing` long and backtracked until the energy falls.
Eigen::Vector2d minimize_flat_star(const FlatStar& star, double spacing, Eigen::Vector2d x) {
  double e = star.energy(x);
  const double eps = 1e-5 * spacing;
  for (int iteration = 0; iteration < 10; ++iteration) {
    const Eigen::Vector2d g = star.gradient(x);
    if (!(g.norm() > 0)) break;
    Eigen::Matrix2d hessian;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d dx = eps * Eigen::Vector2d::Unit(k);
      hessian.col(k) = (star.gradient(x + dx) - star.gradient(x - dx)) / (2 * eps);
    }
    hessian = 0.5 * (hessian + hessian.transpose()).eval();
    Eigen::Vector2d d;
    if (hessian.determinant() > 0 && hessian.trace() > 0)
      d = -hessian.inverse() * g;
    else
      d = -0.25 * spacing / g.norm() * g;
    if (d.norm() > spacing) d *= spacing / d.norm();
    bool stepped = false;
    for (double t = 1; t > 1e-4; t /= 2) {
      const double now = star.energy(x + t * d);
      if (now < e + 1e-4 * t * g.dot(d)) {
        x += t * d;
        e = now;
        stepped = true;
        break;
      }
    }
    if (!stepped || d.norm() < 1e-6 * spacing) break;
  }
  return x;
}

/// q^2 of one source triangle (the inverse of its edge frame given) whose
/// image has the corners y in space, and, if asked, its gradient by corner
/// (columns). Infinity (and a NaN gradient) where the image has no area. The Jacobian is taken
/// between the triangles' own planes, so no projection can fold it.
double chord_energy(const Eigen::Matrix2d& source_inverse, const std::array<Eigen::Vector3d, 3>& y,
                    double area_weight, double scale_squared, Eigen::Matrix3d* gradient) {
  Eigen::Matrix<double, 3, 2> edges;
  edges << y[1] - y[0], y[2] - y[0];
  const Eigen::Matrix<double, 3, 2> j = edges * source_inverse;
  const Eigen::Matrix2d g = j.transpose() * j;
  const double det = g.determinant();
  if (!(det > 0)) {
    if (gradient) gradient->setConstant(std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::infinity();
  }
  // r = s1 s2, |J|^2 = s1^2 + s2^2: q = |J|^2 / r + w (r / A + A / r).
  const double r = std::sqrt(det), frobenius = g.trace();
  const double q = frobenius / r + area_weight * (r / scale_squared + scale_squared / r);
  if (gradient) {
    Eigen::Matrix2d adjugate;
    adjugate << g(1, 1), -g(0, 1), -g(1, 0), g(0, 0);
    const Eigen::Matrix<double, 3, 2> dr = j * adjugate / r;  // d(r^2) = 2 tr(adj(G) J^T dJ)
    const Eigen::Matrix<double, 3, 2> dq =
        2 * j / r + (-frobenius / (r * r) + area_weight * (1 / scale_squared - scale_squared / (r * r))) * dr;
    const Eigen::Matrix<double, 3, 2> by_edge = 2 * q * dq * source_inverse.transpose();
    gradient->col(1) = by_edge.col(0);
    gradient->col(2) = by_edge.col(1);
    gradient->col(0) = -(by_edge.col(0) + by_edge.col(1));
  }
  return q * q;
}

/// The nearest positive semi-definite matrix (negative eigenvalues set to 0);
/// fixed sizes for the common cases, which are many times faster. Most
/// triangles' Hessians are positive definite already, which a Cholesky
/// factorization tells at a fraction of an eigen-decomposition's cost.
template <int N>
Eigen::MatrixXd projected(const Eigen::MatrixXd& h) {
  const Eigen::Matrix<double, N, N> fixed = h;
  if (fixed.llt().info() == Eigen::Success) return h;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eigen(fixed);
  return eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
}
Eigen::MatrixXd positive_semidefinite(const Eigen::MatrixXd& h) {
  switch (h.rows()) {
    case 2: return projected<2>(h);
    case 4: return projected<4>(h);
    default: return projected<6>(h);
  }
}

/// The relaxation's energy measured on the surfaces, triangle by triangle:
/// source area times q^2 (q of chord_energy, from the vertex map's images),
/// infinite where measure_distortion counts the triangle flipped.
struct MeasuredEnergy {
  double energy = 0, worst_ratio = 1;
};

/// Adds triangle f to e; returns its source area.
double add_measured(const embed::RefinableMesh& source, const VertexMap& map, const embed::RefinableMesh& target,
                    int f, double area_weight, double scale_squared, MeasuredEnergy& e) {
  const TriangleImage t = triangle_image(source, map, target, f);
  // As conformal_ratio judges it, from one pair of singular values.
  const Eigen::Vector2d s = singular_values(t.jacobian);
  if (t.state != TriangleImage::State::Mapped || !(s[1] > 0)) {
    e.energy = std::numeric_limits<double>::infinity();
    return t.source_area;
  }
  const double r = s[0] / s[1], a = s[0] * s[1] / scale_squared;
  const double q = r + 1 / r + area_weight * (a + 1 / a);
  e.energy += t.source_area * q * q;
  e.worst_ratio = std::max(e.worst_ratio, r);
  return t.source_area;
}

/// Projected Newton on all free images at once (Teran et al. 2005: each
/// triangle's Hessian made positive semi-definite; Eigen's sparse Cholesky).
/// Each image moves in the tangent plane of the target face under it and is
/// put back onto the surface by the closest point; a step is kept if the
/// measured energy falls, no triangle flips and the largest conformal ratio
/// stays within max(its value, `worst_allowed`). `free` marks the images
/// that may move; every triangle round them must be mapped. Returns the
/// steps taken.
int newton_relax(const embed::RefinableMesh& source, VertexMap& map, const embed::RefinableMesh& target,
                 const SurfaceLocator& on_target, const std::vector<char>& free, const std::vector<char>& counted,
                 double area_weight, double scale_squared, double worst_allowed, int max_steps,
                 double relative_tolerance) {
  const int n = source.num_vertices();
  std::vector<int> variable(n, -1);
  int num_variables = 0;
  for (int v = 0; v < n; ++v)
    if (free[v]) variable[v] = num_variables++;
  if (num_variables == 0) return 0;
  std::vector<int> triangles;
  for (int f = 0; f < source.num_faces(); ++f) {
    if (!counted[f]) continue;
    const auto fv = source.face_vertices(f);
    if (free[fv[0]] || free[fv[1]] || free[fv[2]]) triangles.push_back(f);
  }
  std::vector<Eigen::Matrix2d> source_inverse(triangles.size());
  std::vector<double> weight(triangles.size());
  double total_area = 0;
  for (size_t i = 0; i < triangles.size(); ++i) {
    const auto fv = source.face_vertices(triangles[i]);
    const Eigen::Vector3d e1 = source.position(fv[1]) - source.position(fv[0]),
                          e2 = source.position(fv[2]) - source.position(fv[0]);
    source_inverse[i] = edge_frame(e1, e2).inverse();
    weight[i] = 0.5 * e1.cross(e2).norm();
    total_area += weight[i];
  }
  for (double& w : weight) w /= total_area;
  // The measured energy of the triangles round free images; infinite where
  // one breaks the flip test or a conformal ratio is above `bound`.
  auto measured = [&](double bound) {
    MeasuredEnergy total;
    for (int f : triangles) {
      MeasuredEnergy e;
      add_measured(source, map, target, f, area_weight, scale_squared, e);
      total.energy += e.worst_ratio > bound ? std::numeric_limits<double>::infinity() : e.energy;
      total.worst_ratio = std::max(total.worst_ratio, e.worst_ratio);
    }
    total.energy /= total_area;
    return total;
  };
  MeasuredEnergy now = measured(std::numeric_limits<double>::infinity());
  if (std::isinf(now.energy)) return 0;

  std::vector<Eigen::Vector3d> y(n);
  std::vector<Eigen::Matrix<double, 3, 2>> tangent(n);
  std::vector<double> reach(n);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool pattern_analyzed = false;
  double damping = 1e-3;
  std::vector<Eigen::Triplet<double>> entries;
  int steps = 0;
  for (; steps < max_steps; ++steps) {
    for (int v = 0; v < n; ++v) {
      if (map.image[v].face < 0) continue;
      y[v] = position(target, map.image[v]);
      if (!free[v]) continue;
      const Eigen::Vector3d normal = target.face_area_normal(map.image[v].face).normalized();
      tangent[v].col(0) = normal.unitOrthogonal();
      tangent[v].col(1) = normal.cross(tangent[v].col(0));
    }
    // How far an image may move in one step: its mean image edge. The
    // closest point of a longer move may land on another part of the surface.
    std::fill(reach.begin(), reach.end(), 0.0);
    std::vector<int> edges_at(n, 0);
    for (int f : triangles) {
      const auto fv = source.face_vertices(f);
      for (int k = 0; k < 3; ++k) {
        reach[fv[k]] += (y[fv[(k + 1) % 3]] - y[fv[k]]).norm() + (y[fv[(k + 2) % 3]] - y[fv[k]]).norm();
        edges_at[fv[k]] += 2;
      }
    }
    for (int v = 0; v < n; ++v)
      if (edges_at[v] > 0) reach[v] /= edges_at[v];
    const double bound = std::max(now.worst_ratio, worst_allowed);
    // Held this step: the corners of triangles close to the flip test's edge
    // (it reads the target's normals, which the energy does not see) or to
    // the bound. A step that would break either is cut short by the line
    // search, however far the rest of the map wants to go.
    std::vector<char> moving = free;
    for (int f : triangles) {
      const TriangleImage t = triangle_image(source, map, target, f);
      if (t.facing < 0.3 || conformal_ratio(t) > 0.9 * bound)
        for (int v : source.face_vertices(f)) moving[v] = 0;
    }
    // The projected-Newton step for the moving images, damped
    // (Levenberg-Marquardt: the Hessian's diagonal added `damping` times).
    Eigen::VectorXd gradient = Eigen::VectorXd::Zero(2 * num_variables);
    entries.clear();
    for (int v = 0; v < n; ++v)
      if (free[v] && !moving[v])
        for (int r = 0; r < 2; ++r) entries.emplace_back(2 * variable[v] + r, 2 * variable[v] + r, 1.0);
    for (size_t i = 0; i < triangles.size(); ++i) {
      const auto fv = source.face_vertices(triangles[i]);
      // Zeros between all free corners: the solver's pattern is analysed
      // once, so it must not change with the images held.
      for (int a : fv)
        for (int b : fv)
          if (free[a] && free[b])
            for (int r = 0; r < 2; ++r)
              for (int c = 0; c < 2; ++c) entries.emplace_back(2 * variable[a] + r, 2 * variable[b] + c, 0.0);
      std::array<int, 3> local{};
      int m = 0;
      for (int k = 0; k < 3; ++k)
        if (moving[fv[k]]) local[m++] = k;
      if (m == 0) continue;
      const std::array<Eigen::Vector3d, 3> corners{y[fv[0]], y[fv[1]], y[fv[2]]};
      Eigen::Matrix3d g;
      chord_energy(source_inverse[i], corners, area_weight, scale_squared, &g);
      if (!g.allFinite()) continue;
      // The Hessian in the tangent directions of the moving corners, by
      // central differences of the gradient.
      Eigen::MatrixXd h(2 * m, 2 * m);
      const double eps = 1e-6 * ((corners[1] - corners[0]).norm() + (corners[2] - corners[0]).norm());
      for (int a = 0; a < m; ++a)
        for (int c = 0; c < 2; ++c) {
          Eigen::Matrix3d plus, minus;
          auto moved = corners;
          moved[local[a]] = corners[local[a]] + eps * tangent[fv[local[a]]].col(c);
          chord_energy(source_inverse[i], moved, area_weight, scale_squared, &plus);
          moved[local[a]] = corners[local[a]] - eps * tangent[fv[local[a]]].col(c);
          chord_energy(source_inverse[i], moved, area_weight, scale_squared, &minus);
          for (int b = 0; b < m; ++b)
            h.block<2, 1>(2 * b, 2 * a + c) =
                tangent[fv[local[b]]].transpose() * (plus - minus).col(local[b]) / (2 * eps);
        }
      h = 0.5 * (h + h.transpose()).eval();
      if (!h.allFinite()) continue;
      h = positive_semidefinite(h);
      for (int a = 0; a < m; ++a) {
        const int va = variable[fv[local[a]]];
        gradient.segment<2>(2 * va) += weight[i] * tangent[fv[local[a]]].transpose() * g.col(local[a]);
        for (int b = 0; b < m; ++b)
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c)
              entries.emplace_back(2 * va + r, 2 * variable[fv[local[b]]] + c, weight[i] * h(2 * a + r, 2 * b + c));
      }
    }
    Eigen::SparseMatrix<double> hessian(2 * num_variables, 2 * num_variables);
    hessian.setFromTriplets(entries.begin(), entries.end());
    const Eigen::VectorXd diagonal = hessian.diagonal();
    for (int i = 0; i < 2 * num_variables; ++i) hessian.coeffRef(i, i) += damping * diagonal[i] + 1e-12;
    if (!pattern_analyzed) {
      solver.analyzePattern(hessian);
      pattern_analyzed = true;
    }
    solver.factorize(hessian);
    if (solver.info() != Eigen::Success) break;
    const Eigen::VectorXd step = solver.solve(-gradient);
    if (!step.allFinite() || !(step.dot(gradient) < 0)) break;
    const std::vector<SurfacePoint> before = map.image;
    const double slope = step.dot(gradient);
    double longest = 0;
    for (int v = 0; v < n; ++v)
      if (moving[v]) longest = std::max(longest, step.segment<2>(2 * variable[v]).norm() / reach[v]);
    // Too long a step is cut to the reach, and the next one damped more; a
    // full step that is kept lets the next be damped less.
    if (longest > 1) damping *= 4;
    bool stepped = false, full = false;
    MeasuredEnergy trial;
    for (double alpha = std::min(1.0, 1 / longest); alpha > 1e-3 && !stepped; alpha *= 0.5) {
      // A held image keeps its face: the flip test reads the normals of
      // the faces under the corners, and a point on an edge has two.
      for (int v = 0; v < n; ++v)
        if (free[v])
          map.image[v] = moving[v] ? on_target.locate(y[v] + alpha * tangent[v] * step.segment<2>(2 * variable[v]))
                                   : before[v];
      trial = measured(bound);
      stepped = trial.energy < now.energy + 1e-4 * alpha * slope;
      full = stepped && alpha == 1;
    }
    if (!stepped) {
      map.image = before;
      break;
    }
    if (full && longest <= 1) damping = std::max(damping / 4, 1e-6);
    const double gain = now.energy - trial.energy;
    now = trial;
    if (gain < relative_tolerance * now.energy) {
      ++steps;
      break;
    }
  }
  return steps;
}

}  // namespace

VertexMapRelaxation relax_vertex_map(const embed::RefinableMesh& source, VertexMap& map,
                                     const embed::RefinableMesh& target, const SurfaceLocator& on_target,
                                     const std::vector<int>& fixed_vertices, const VertexMapRelaxSettings& settings) {
  const VertexStars stars = vertex_stars(source, map, fixed_vertices);
  // The energy's area term is relative to the map's overall area scale
  // (MIPS alone lets the areas drift far).
  double source_area = 0, image_area = 0;
  for (int f = 0; f < source.num_faces(); ++f) {
    const TriangleImage t = triangle_image(source, map, target, f);
    if (t.state != TriangleImage::State::Mapped) continue;
    source_area += t.source_area;
    image_area += t.image_area;
  }
  const double scale_squared = source_area > 0 && image_area > 0 ? image_area / source_area : 1.0;
  auto measure = [&](int f, MeasuredEnergy& e) {
    return add_measured(source, map, target, f, settings.area_weight, scale_squared, e);
  };
  auto star = [&](int v) {
    MeasuredEnergy e;
    for (int f : stars.faces_at[v]) measure(f, e);
    return e;
  };
  // Per source area, and the largest conformal ratio.
  auto total_energy = [&] {
    MeasuredEnergy total;
    double area = 0;
    for (int f = 0; f < source.num_faces(); ++f) {
      MeasuredEnergy e;
      const double triangle_area = measure(f, e);
      if (std::isinf(e.energy)) continue;  // unmapped, or flipped: the untangling's
      total.energy += e.energy;
      total.worst_ratio = std::max(total.worst_ratio, e.worst_ratio);
      area += triangle_area;
    }
    if (area > 0) total.energy /= area;
    return total;
  };
  const MeasuredEnergy start_energy = total_energy();
  const double worst_allowed = std::min(settings.conformal_allowance, start_energy.worst_ratio);
  VertexMapRelaxation result;
  result.energy_before = result.energy_after = start_energy.energy;
  const std::vector<SurfacePoint> start_images = map.image;
  const int n = source.num_vertices();
  // One Gauss-Seidel sweep: each image in turn to the minimum of its
  // star's energy, its neighbours held. Returns the moves made.
  auto sweep = [&] {
    int sweep_moves = 0;
    for (int v = 0; v < n; ++v) {
      if (stars.fixed[v] || map.image[v].face < 0 || stars.faces_at[v].empty()) continue;
      const MeasuredEnergy before = star(v);
      if (std::isinf(before.energy)) continue;
      const SurfacePoint start = map.image[v];
      const Eigen::Vector3d p = position(target, start);
      // Each triangle round v as (v, a, b) in its own order, with the images
      // of a and b relative to v's.
      struct Corner {
        int a, b;
        Eigen::Vector3d qa, qb;
      };
      std::vector<Corner> corners;
      for (int f : stars.faces_at[v]) {
        const auto fv = source.face_vertices(f);
        const int k = static_cast<int>(std::find(fv.begin(), fv.end(), v) - fv.begin());
        const int a = fv[(k + 1) % 3], b = fv[(k + 2) % 3];
        corners.push_back({a, b, position(target, map.image[a]) - p, position(target, map.image[b]) - p});
      }
      // The plane of the image star itself (its triangles' area normals
      // summed): on a curved part of the target the normal of the face
      // under the image can fold some of them in projection.
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      for (const Corner& c : corners) normal += c.qa.cross(c.qb);
      if (!(normal.norm() > 0)) continue;
      normal.normalize();
      const Eigen::Vector3d t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
      FlatStar flat;
      flat.area_weight = settings.area_weight;
      flat.scale_squared = scale_squared;
      double spacing = 0;
      for (const Corner& c : corners) {
        const Eigen::Vector3d ea = source.position(c.a) - source.position(v), eb = source.position(c.b) - source.position(v);
        const Eigen::Matrix2d s_inverse = edge_frame(ea, eb).inverse();
        Eigen::Matrix2d image_edges;
        image_edges << c.qa.dot(t1), c.qb.dot(t1), c.qa.dot(t2), c.qb.dot(t2);
        flat.triangles.push_back(
            {image_edges * s_inverse, s_inverse.transpose() * Eigen::Vector2d::Ones(), 0.5 * ea.cross(eb).norm()});
        spacing += c.qa.norm() + c.qb.norm();
      }
      spacing /= 2.0 * corners.size();
      // The plane may fold what the surface does not (or the reverse), so
      // the energy measured on the surface decides. A star that folds in its
      // own plane has its image outside its neighbours' (pulled over a ridge
      // or a tip of the target, where the flip test still passes): its
      // minimum is sought from their centroid, and the star is left as it
      // is if that folds too.
      if (!(spacing > 0)) continue;
      Eigen::Vector2d from = Eigen::Vector2d::Zero();
      if (std::isinf(flat.energy(from))) {
        // Each neighbour is an a once and a b once, but at a boundary.
        for (const Corner& c : corners) from += Eigen::Vector2d((c.qa + c.qb).dot(t1), (c.qa + c.qb).dot(t2));
        from /= 2.0 * corners.size();
        if (std::isinf(flat.energy(from))) continue;
      }
      const Eigen::Vector2d x = minimize_flat_star(flat, spacing, from);
      if (!(x.norm() > 1e-6 * spacing)) continue;
      // Each vertex's minimum with its neighbours held undershoots the
      // minimum of all together; going past it first (over-relaxation,
      // beyond Newton's own way from its start) needed a third fewer sweeps
      // on cat/horse (docs/BENCHMARKS.md).
      bool moved = false;
      for (double scale : {1.7, 1.0, 0.5, 0.25}) {
        const Eigen::Vector2d to = from + scale * (x - from);
        map.image[v] = on_target.locate(p + to[0] * t1 + to[1] * t2);
        const MeasuredEnergy now = star(v);
        if (now.energy < before.energy && now.worst_ratio <= std::max(before.worst_ratio, worst_allowed)) {
          moved = true;
          break;
        }
      }
      if (!moved) map.image[v] = start;
      sweep_moves += moved;
    }
    return sweep_moves;
  };
  // Newton may move what the sweeps may, where every triangle round it is
  // mapped (the moves of either never flip a triangle, so this holds).
  std::vector<char> counted(source.num_faces(), 0), free(n, 0);
  for (int f = 0; f < source.num_faces(); ++f) {
    MeasuredEnergy e;
    measure(f, e);
    counted[f] = !std::isinf(e.energy);
  }
  for (int v = 0; v < n; ++v) {
    free[v] = !stars.fixed[v] && map.image[v].face >= 0 && !stars.faces_at[v].empty();
    for (int f : stars.faces_at[v]) free[v] = free[v] && counted[f];
  }
  // The sweeps settle each star but move a region as a whole only slowly;
  // Newton's steps on all images together do that, and the sweeps after
  // them settle what the steps left near the flip test and the bound.
  for (int round = 0; round < std::max(1, settings.max_rounds); ++round) {
    const double round_start = result.energy_after;
    while (result.sweeps < settings.max_sweeps) {
      const int sweep_moves = sweep();
      result.moves += sweep_moves;
      ++result.sweeps;
      const double energy = total_energy().energy;
      const double gain = result.energy_after - energy;
      result.energy_after = energy;
      if (sweep_moves == 0 || !(gain > settings.relative_tolerance * energy)) break;
    }
    if (settings.newton_steps <= 0) break;
    // Its steps go on to a hundredth of the sweeps' tolerance: each is
    // dearer than a sweep but gains more.
    result.newton_steps += newton_relax(source, map, target, on_target, free, counted, settings.area_weight,
                                        scale_squared, worst_allowed, settings.newton_steps,
                                        settings.relative_tolerance / 100);
    result.energy_after = total_energy().energy;
    if (!(round_start - result.energy_after > settings.relative_tolerance * result.energy_after)) break;
  }
  Eigen::Vector3d lo = target.position(0), hi = lo;
  for (int v = 0; v < target.num_vertices(); ++v) {
    lo = lo.cwiseMin(target.position(v));
    hi = hi.cwiseMax(target.position(v));
  }
  const double diagonal = (hi - lo).norm();
  int mapped = 0;
  for (int v = 0; v < n && diagonal > 0; ++v) {
    if (map.image[v].face < 0) continue;
    const double shift = (position(target, map.image[v]) - position(target, start_images[v])).norm() / diagonal;
    result.mean_shift += shift;
    result.max_shift = std::max(result.max_shift, shift);
    ++mapped;
  }
  if (mapped > 0) result.mean_shift /= mapped;
  return result;
}

namespace {

/// Optimizes `moving` for the composed map into `fixed` (its energy per
/// area of `moving`'s model): rounds of one Newton step each on a model of
/// `fixed`'s metric under `moving`'s triangles, read again after the step
/// where the triangles went. First the metric held still, whose steps are
/// long but overshoot once the triangles move across the metric; then the
/// metric moving with each triangle to first order, whose gradient is that
/// of the true energy. A step whose true energy is not lower is halved back
/// towards its start (the step's injective line search keeps that segment
/// injective); when halving does not help, the phase ends, and so it does
/// when a round gains less than `relative_tolerance` of the energy, or when
/// `behind` (asked every 10 rounds with the centroids' locations) says so.
struct Rounds {
  int rounds = 0;
  double energy_start = 0, energy_final = 0;
  std::vector<Chart::Location> located;  ///< `moving`'s centroids in `fixed`
  bool behind = false;                    ///< ended by `behind`
};
Rounds optimize_against(Chart& moving, const Chart& fixed, const quad::PatchMesh& fixed_patches, int max_rounds,
                        const std::function<void(const std::string&)>& say, double relative_tolerance,
                        const std::function<bool(const std::vector<Chart::Location>&)>& behind) {
  Rounds r;
  const auto fixed_metric = corner_metrics(fixed, fixed_patches);
  r.located = locate_centroids(moving, fixed);
  double energy = composed_energy(moving, metric_under(moving, fixed, fixed_metric, r.located, false));
  r.energy_start = energy;
  quad::DistortionSettings step_settings = kMapEnergy;
  step_settings.max_iterations = 1;
  for (const bool follow : {false, true}) {
    while (r.rounds < max_rounds) {
      const std::vector<Eigen::Vector2d> before = moving.variables();
      moving.reoptimize(metric_under(moving, fixed, fixed_metric, r.located, follow), step_settings);
      const std::vector<Eigen::Vector2d> after = moving.variables();
      double gain = 0, fraction = 1;
      for (int halving = 0; halving < 6 && !(gain > 0); ++halving, fraction /= 2) {
        if (halving > 0) {
          std::vector<Eigen::Vector2d> x = before;
          for (size_t i = 0; i < x.size(); ++i) x[i] += fraction * (after[i] - before[i]);
          try {
            moving.set_variables(std::move(x));
          } catch (const std::invalid_argument&) {
            continue;  // a nearly flat triangle inverted by round-off: try a shorter step
          }
        }
        std::vector<Chart::Location> moved = locate_centroids(moving, fixed);
        const double moved_energy = composed_energy(moving, metric_under(moving, fixed, fixed_metric, moved, false));
        if (moved_energy < energy) {
          gain = energy - moved_energy;
          energy = moved_energy;
          r.located = std::move(moved);
        }
      }
      if (!(gain > 0)) {
        moving.set_variables(before);
        break;
      }
      ++r.rounds;
      if (r.rounds % 10 == 0) {
        say("map: round " + std::to_string(r.rounds) + ", energy " + std::to_string(energy));
        if (behind && behind(r.located)) {
          r.energy_final = energy;
          r.behind = true;
          return r;
        }
      }
      if (gain < relative_tolerance * energy) break;
    }
  }
  r.energy_final = energy;
  return r;
}

int flipped(const CrossParameterization& m) {
  return m.distortion_a_to_b.flipped_count + m.distortion_b_to_a.flipped_count;
}

/// One map through the two charts: both made with `chart_iterations`, then
/// A's optimized for the composed map in up to `max_rounds` rounds, and B's
/// after it; A's map is left unfinished once it flips more than
/// `flipped_to_beat` triangles.
struct ChartMap {
  Chart a_chart, b_chart;
  std::vector<Chart::Location> a_in_b;
  CrossParameterization map;  ///< without the overlay and the time
};

/// The models' original meshes, their refinements into patches, and the
/// point location on each: shared by both candidate maps.
struct MappedMesh {
  const embed::PathNetwork& network;
  const embed::RefinableMesh& mesh;
  quad::PatchMesh patches;
  SurfaceLocator locator;
  MappedMesh(const embed::PathNetwork& n, const embed::RefinableMesh& m)
      : network(n), mesh(m), patches(quad::make_patch_mesh(n)), locator(m) {}
};

ChartMap map_through_charts(const MappedMesh& a_side, const MappedMesh& b_side, int chart_iterations, int max_rounds,
                            int flipped_to_beat, const MapSettings& settings) {
  const embed::PathNetwork &a = a_side.network, &b = b_side.network;
  const embed::RefinableMesh &a_mesh = a_side.mesh, &b_mesh = b_side.mesh;
  const quad::PatchMesh &a_patches = a_side.patches, &b_patches = b_side.patches;
  auto say = [&](const std::string& line) {
    if (settings.progress) settings.progress(line);
  };
  const int num_faces = static_cast<int>(a.layout_mesh().n_faces());
  // The two charts are independent: B's on a second thread.
  auto b_future = std::async(std::launch::async, [&] {
    return make_chart(b_patches, domain_polygons(b_patches, num_faces), chart_iterations);
  });
  Chart a_chart = make_chart(a_patches, domain_polygons(a_patches, num_faces), chart_iterations);
  ChartMap m{std::move(a_chart), b_future.get(), {}, {}};
  Chart& a_opt = m.a_chart;
  CrossParameterization& result = m.map;

  auto lift = [&] {
    result.a_to_b = lift_vertices(a, a_mesh, a_patches, a_opt, b, b_mesh, b_side.locator, m.b_chart, m.a_in_b);
    result.b_to_a = lift_vertices(b, b_mesh, b_patches, m.b_chart, a, a_mesh, a_side.locator, a_opt,
                                  locate_centroids(m.b_chart, a_opt));
    result.distortion_a_to_b = measure_distortion(a_mesh, result.a_to_b, b_mesh);
    result.distortion_b_to_a = measure_distortion(b_mesh, result.b_to_a, a_mesh);
  };
  // A map behind the Tutte charts' in flipped triangles after 10 rounds
  // stayed behind to the end of A's rounds in the benchmarks, and was
  // dropped in the end but once (ellipsoid -> dumbbell: B's rounds brought
  // 6 flipped triangles to 0, and the Tutte charts' map relaxes as well
  // there; docs/BENCHMARKS.md): it is not finished (on bumpy -> dumbbell
  // the optimization then takes 6 s instead of 25).
  auto behind = [&](const std::vector<Chart::Location>& located) {
    m.a_in_b = located;
    lift();
    return flipped(result) > flipped_to_beat;
  };
  const Rounds a_rounds =
      optimize_against(a_opt, m.b_chart, b_patches, max_rounds, say, settings.relative_tolerance, behind);
  result.energy_start = a_rounds.energy_start;
  result.rounds = a_rounds.rounds;
  result.energy_final = a_rounds.energy_final;
  if (max_rounds > 0) {
    if (a_rounds.behind || behind(a_rounds.located)) {
      say("map: after A's chart " + std::to_string(flipped(result)) + " flipped triangles, more than the " +
          std::to_string(flipped_to_beat) + " to beat; not optimized further");
      result.optimization_stopped = true;
      return m;
    }
    // A's chart sees B's metric at its own triangles only, while the map
    // B -> A is measured on B's triangles: B's chart then follows A's
    // (on cat/horse 39 -> 29 flipped triangles, max conformal ratio 143 ->
    // 51, docs/BENCHMARKS.md).
    const Rounds b_rounds =
        optimize_against(m.b_chart, a_opt, a_patches, max_rounds, say, settings.relative_tolerance, nullptr);
    say("map: B's chart against A's, energy " + std::to_string(b_rounds.energy_start) + " -> " +
        std::to_string(b_rounds.energy_final) + " in " + std::to_string(b_rounds.rounds) + " rounds");
    result.rounds += b_rounds.rounds;
    m.a_in_b = locate_centroids(a_opt, m.b_chart);
    const auto b_metric = corner_metrics(m.b_chart, b_patches);
    result.energy_final = composed_energy(a_opt, metric_under(a_opt, m.b_chart, b_metric, m.a_in_b, false));
  } else {
    m.a_in_b = a_rounds.located;
  }
  lift();
  return m;
}

}  // namespace

CrossParameterization cross_parameterize(const embed::PathNetwork& a, const embed::RefinableMesh& a_mesh,
                                         const embed::PathNetwork& b, const embed::RefinableMesh& b_mesh,
                                         const MapSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const auto problems = check_compatible(a, b);
  if (!problems.empty()) throw embed::InputError("cannot map the two embeddings onto each other: " + problems.front());
  auto say = [&](const std::string& line) {
    if (settings.progress) settings.progress(line);
  };
  const MappedMesh a_side(a, a_mesh), b_side(b, b_mesh);
  // Two candidates, and the one with fewer flipped triangles is kept: the
  // Tutte maps onto the polygons as they are (the paths fixed, each side by
  // arc length), and the optimized map. The optimization lowers the
  // distortion on every shared pair but, on some, leaves more flipped
  // triangles where the Tutte maps had none (docs/BENCHMARKS.md); until it
  // does not, the user gets the better of the two.
  ChartMap plain = map_through_charts(a_side, b_side, 0, 0, 0, settings);
  say("map: Tutte charts, " + std::to_string(flipped(plain.map)) + " flipped triangles");
  ChartMap kept = std::move(plain);
  // Charts too large to optimize (SeamlessSettings::max_variables) keep their Tutte maps.
  const bool optimizable = kept.a_chart.optimized() && kept.b_chart.optimized();
  if (!optimizable) say("map: the charts are too large to optimize; the Tutte charts' map is kept");
  if (settings.max_rounds > 0 && optimizable) {
    ChartMap optimized =
        map_through_charts(a_side, b_side, kChartIterations, settings.max_rounds, flipped(kept.map), settings);
    say("map: optimized, energy " + std::to_string(optimized.map.energy_start) + " -> " +
        std::to_string(optimized.map.energy_final) + " in " + std::to_string(optimized.map.rounds) + " rounds, " +
        std::to_string(flipped(optimized.map)) + " flipped triangles");
    const bool better = flipped(optimized.map) < flipped(kept.map) ||
                        (flipped(optimized.map) == flipped(kept.map) &&
                         optimized.map.distortion_a_to_b.mean_conformal_ratio <=
                             kept.map.distortion_a_to_b.mean_conformal_ratio);
    if (better) {
      kept = std::move(optimized);
    } else {
      kept.map.energy_start = optimized.map.energy_start;
      kept.map.energy_final = optimized.map.energy_final;
      kept.map.rounds = optimized.map.rounds;
      kept.map.optimization_stopped = optimized.map.optimization_stopped;
    }
    kept.map.optimized = better;
  }
  CrossParameterization result = std::move(kept.map);
  say(std::string("map: kept the ") + (result.optimized ? "optimized map" : "Tutte charts' map"));
  if (flipped(result) > 0) {
    // Only the map kept: untangled, the optimized map can beat the Tutte
    // map's mean conformal ratio with a far larger maximum (sphere ->
    // bumpy: 1.33 against 1.48, max 72 against 2.7; docs/BENCHMARKS.md).
    result.flipped_before_untangling = flipped(result);
    // A flipped triangle may become a distorted one, though none more than
    // the direction's worst already (or 10).
    result.untangling_moves =
        untangle_vertex_map(a_mesh, result.a_to_b, b_mesh, b_side.locator, a.landmarks,
                            std::max(10.0, result.distortion_a_to_b.max_conformal_ratio)) +
        untangle_vertex_map(b_mesh, result.b_to_a, a_mesh, a_side.locator, b.landmarks,
                            std::max(10.0, result.distortion_b_to_a.max_conformal_ratio));
    result.distortion_a_to_b = measure_distortion(a_mesh, result.a_to_b, b_mesh);
    result.distortion_b_to_a = measure_distortion(b_mesh, result.b_to_a, a_mesh);
    say("map: untangled, " + std::to_string(result.flipped_before_untangling) + " -> " +
        std::to_string(flipped(result)) + " flipped triangles in " + std::to_string(result.untangling_moves) +
        " moves");
  }
  // Folds the flip test does not see (a star pulled over a tip of the
  // target, its slivers still facing outwards) go next: they hold the
  // relaxation's worst triangles (cat/horse 26.2 -> 7.1, docs/BENCHMARKS.md).
  {
    const auto unfolding_start = std::chrono::steady_clock::now();
    // The two directions only read the meshes (as the relaxation's below).
    // A moved star may reach a conformal ratio of 10, not the direction's
    // largest as in the untangling: with that, cat/horse's fold came out as
    // a ratio of 39 instead of 7 (docs/BENCHMARKS.md).
    auto b_to_a = std::async(std::launch::async, [&] {
      return unfold_vertex_map(b_mesh, result.b_to_a, a_mesh, a_side.locator, b.landmarks, 10.0);
    });
    result.unfolding_moves = unfold_vertex_map(a_mesh, result.a_to_b, b_mesh, b_side.locator, a.landmarks, 10.0);
    result.unfolding_moves += b_to_a.get();
    if (result.unfolding_moves > 0) {
      result.distortion_a_to_b = measure_distortion(a_mesh, result.a_to_b, b_mesh);
      result.distortion_b_to_a = measure_distortion(b_mesh, result.b_to_a, a_mesh);
      say("map: unfolded in " + std::to_string(result.unfolding_moves) + " moves (" +
          std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - unfolding_start).count()) +
          " s)");
    }
  }

  if (settings.relaxation.max_sweeps > 0) {
    // The two directions only read the meshes, and each queries the other
    // model's locator.
    auto b_to_a = std::async(std::launch::async, [&] {
      return relax_vertex_map(b_mesh, result.b_to_a, a_mesh, a_side.locator, b.landmarks, settings.relaxation);
    });
    result.relaxation_a_to_b =
        relax_vertex_map(a_mesh, result.a_to_b, b_mesh, b_side.locator, a.landmarks, settings.relaxation);
    result.relaxation_b_to_a = b_to_a.get();
    result.distortion_a_to_b = measure_distortion(a_mesh, result.a_to_b, b_mesh);
    result.distortion_b_to_a = measure_distortion(b_mesh, result.b_to_a, a_mesh);
    auto summary = [](const VertexMapRelaxation& r) {
      return "energy " + std::to_string(r.energy_before) + " -> " + std::to_string(r.energy_after) + " in " +
             std::to_string(r.sweeps) + " sweeps and " + std::to_string(r.newton_steps) + " Newton steps";
    };
    say("map: vertex maps relaxed, A -> B " + summary(result.relaxation_a_to_b) + ", B -> A " +
        summary(result.relaxation_b_to_a));
  }

  if (settings.overlay) {
    try {
      result.overlay = make_overlay(a_side.patches, kept.a_chart, b_side.patches, kept.b_chart, kept.a_in_b);
      say("map: overlay of " + std::to_string(result.overlay.faces.size()) + " faces");
    } catch (const std::logic_error& e) {
      // The map itself stands; only its common refinement is missing.
      result.overlay_problem = e.what();
      say("map: no overlay: " + result.overlay_problem);
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace map
