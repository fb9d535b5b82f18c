#include "map/surface_map.hpp"

#include "embed/errors.hpp"
#include "quad/patch_parametrization.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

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

/// Arc-length fraction of every vertex along a path.
std::vector<double> arc_fractions(const embed::RefinableMesh& mesh, const std::vector<int>& path) {
  std::vector<double> t{0};
  for (size_t i = 0; i + 1 < path.size(); ++i)
    t.push_back(t.back() + (mesh.position(path[i + 1]) - mesh.position(path[i])).norm());
  for (double& x : t) x /= t.back();
  return t;
}

/// The point at arc fraction t along a path (given its fractions).
Eigen::Vector3d point_at(const embed::RefinableMesh& mesh, const std::vector<int>& path,
                         const std::vector<double>& fractions, double t) {
  const auto it = std::upper_bound(fractions.begin(), fractions.end(), t);
  const size_t i = std::clamp<size_t>(static_cast<size_t>(it - fractions.begin()), 1, path.size() - 1);
  const double span = fractions[i] - fractions[i - 1];
  const double s = span > 0 ? std::clamp((t - fractions[i - 1]) / span, 0.0, 1.0) : 0.0;
  return (1 - s) * mesh.position(path[i - 1]) + s * mesh.position(path[i]);
}

/// The map from the original vertices of `from` to the original mesh of `to`.
VertexMap one_way(const embed::PathNetwork& from, const embed::RefinableMesh& from_mesh, const embed::PathNetwork& to,
                  const embed::RefinableMesh& to_mesh) {
  const int n = from_mesh.num_vertices();
  VertexMap m;
  m.image.resize(n);
  for (size_t i = 0; i < from.landmarks.size(); ++i) {
    m.image[from.landmarks[i]] = at_vertex(to_mesh, to.landmarks[i]);
  }
  const SurfaceLocator locator(to_mesh);
  for (size_t e = 0; e < from.paths.size(); ++e) {
    const auto& path = from.paths[e];
    const auto t = arc_fractions(from.mesh, path);
    const auto& partner = to.paths[e];
    const auto partner_t = arc_fractions(to.mesh, partner);
    for (size_t i = 1; i + 1 < path.size(); ++i) {
      if (path[i] >= n) continue;  // made by refinement
      m.image[path[i]] = locator.locate(point_at(to.mesh, partner, partner_t, t[i]));
    }
  }
  const quad::PatchMesh from_patches = quad::make_patch_mesh(from), to_patches = quad::make_patch_mesh(to);
  const auto& layout = from.layout_mesh();
  for (auto l_f : layout.faces()) {
    const auto polygon = quad::regular_polygon(static_cast<int>(layout.valence(l_f)));
    const quad::PatchParametrization source(from_patches, l_f.idx(), polygon);
    const quad::PatchParametrization target(to_patches, l_f.idx(), polygon);
    const auto& dm = source.map();
    int hint = 0;
    for (size_t i = dm.num_boundary; i < dm.vertices.size(); ++i) {
      const int v = dm.vertices[i];
      if (v >= n) continue;
      const auto p = target.lift(dm.uv[i], &hint);
      if (!p) throw std::logic_error("patch " + std::to_string(l_f.idx()) + ": a point maps outside its partner");
      m.image[v] = locator.locate(p->position);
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

Distortion measure_distortion(const embed::RefinableMesh& source, const VertexMap& map,
                              const embed::RefinableMesh& target) {
  Distortion d;
  const int num_faces = source.num_faces();
  std::vector<Eigen::Matrix2d> jacobians(num_faces, Eigen::Matrix2d::Zero());
  std::vector<char> mapped(num_faces, 0);
  d.flipped.assign(num_faces, 0);
  double source_area = 0, image_area = 0;
  for (int f = 0; f < num_faces; ++f) {
    const auto v = source.face_vertices(f);
    if (map.image[v[0]].face < 0 || map.image[v[1]].face < 0 || map.image[v[2]].face < 0) continue;
    mapped[f] = 1;
    const Eigen::Vector3d a = source.position(v[0]), e1 = source.position(v[1]) - a, e2 = source.position(v[2]) - a;
    Eigen::Vector3d p[3], surface_normal = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      p[k] = position(target, map.image[v[k]]);
      surface_normal += target.face_area_normal(map.image[v[k]].face).normalized();
    }
    const Eigen::Vector3d f1 = p[1] - p[0], f2 = p[2] - p[0];
    const Eigen::Vector3d image_normal = f1.cross(f2);
    source_area += 0.5 * e1.cross(e2).norm();
    image_area += 0.5 * image_normal.norm();
    if (!(image_normal.dot(surface_normal) > 0)) {
      d.flipped[f] = 1;
      ++d.flipped_count;
      continue;
    }
    // Each triangle in its own orthonormal frame: 2x2 edge matrices.
    auto frame = [](const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
      const Eigen::Vector3d x = u.normalized(), y = (u.cross(w)).cross(u).normalized();
      Eigen::Matrix2d m;
      m << u.dot(x), w.dot(x), u.dot(y), w.dot(y);
      return m;
    };
    jacobians[f] = frame(f1, f2) * frame(e1, e2).inverse();
  }
  const double scale = source_area > 0 ? std::sqrt(image_area / source_area) : 1.0;
  d.area_ratio.assign(num_faces, std::nan(""));
  d.conformal_ratio.assign(num_faces, std::nan(""));
  d.symmetric_dirichlet.assign(num_faces, std::nan(""));
  int counted = 0;
  for (int f = 0; f < num_faces; ++f) {
    if (!mapped[f] || d.flipped[f]) continue;
    // Singular values of a 2x2 matrix: s1^2 + s2^2 = |J|_F^2, s1 s2 = |det J|.
    const double frobenius = jacobians[f].squaredNorm(), det = std::abs(jacobians[f].determinant());
    const double root = std::sqrt(std::max(0.0, frobenius * frobenius - 4 * det * det));
    const Eigen::Vector2d s =
        Eigen::Vector2d(std::sqrt((frobenius + root) / 2), std::sqrt(std::max(0.0, (frobenius - root) / 2))) / scale;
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

CrossParameterization cross_parameterize(const embed::PathNetwork& a, const embed::RefinableMesh& a_mesh,
                                         const embed::PathNetwork& b, const embed::RefinableMesh& b_mesh) {
  const auto start = std::chrono::steady_clock::now();
  const auto problems = check_compatible(a, b);
  if (!problems.empty()) throw embed::InputError("cannot map the two embeddings onto each other: " + problems.front());
  CrossParameterization result;
  result.a_to_b = one_way(a, a_mesh, b, b_mesh);
  result.b_to_a = one_way(b, b_mesh, a, a_mesh);
  result.distortion_a_to_b = measure_distortion(a_mesh, result.a_to_b, b_mesh);
  result.distortion_b_to_a = measure_distortion(b_mesh, result.b_to_a, a_mesh);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace map
