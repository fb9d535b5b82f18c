#include "quad/quad_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace quad {

namespace {

/// One corner of a quad: its point and the two along its edges.
struct Corner {
  int at, next, previous;
};

/// The regularized untangling energy of a region's corners (Garanzha et al.,
/// "Foldover-free maps in 50 lines of code", 2021): per corner
/// (|e1|^2 + |e2|^2) / chi(d, eps), d = n . (e1 x e2) against the surface
/// normal n under the corner, chi(d, eps) = (d + sqrt(eps^2 + d^2)) / 2. It
/// is finite for every d, large where d <= 0, and tends to the corners'
/// shape energy as eps -> 0. The free points move in their tangent planes:
/// point = base + x0 t1 + x1 t2.
class RegionEnergy {
public:
  RegionEnergy(const QuadMesh& mesh, std::vector<Corner> corners, const std::vector<int>& free)
      : mesh_(mesh), corners_(std::move(corners)), free_(free), local_(mesh.points.size(), -1) {
    for (size_t i = 0; i < free.size(); ++i) local_[free[i]] = static_cast<int>(i);
  }

  /// Tangent frames at the free points' current places.
  void set_bases() {
    base_.clear();
    t1_.clear();
    t2_.clear();
    for (int v : free_) {
      base_.push_back(mesh_.points[v]);
      const Eigen::Vector3d n = mesh_.point_normals[v];
      t1_.push_back(n.unitOrthogonal());
      t2_.push_back(n.cross(t1_.back()));
    }
  }

  Eigen::Vector3d point(int v, const Eigen::VectorXd& x) const {
    const int i = local_[v];
    if (i < 0) return mesh_.points[v];
    return base_[i] + x[2 * i] * t1_[i] + x[2 * i + 1] * t2_[i];
  }

  /// The corners' d at x, each against its point's normal at the base.
  std::vector<double> determinants(const Eigen::VectorXd& x) const {
    std::vector<double> d;
    for (const Corner& c : corners_) {
      const Eigen::Vector3d p = point(c.at, x);
      d.push_back(mesh_.point_normals[c.at].dot((point(c.next, x) - p).cross(point(c.previous, x) - p)));
    }
    return d;
  }

  double value(const Eigen::VectorXd& x, double eps, Eigen::VectorXd* gradient) const {
    if (gradient) gradient->setZero(x.size());
    double total = 0;
    auto add = [&](int v, const Eigen::Vector3d& g) {
      const int i = local_[v];
      if (i < 0 || !gradient) return;
      (*gradient)[2 * i] += g.dot(t1_[i]);
      (*gradient)[2 * i + 1] += g.dot(t2_[i]);
    };
    for (const Corner& c : corners_) {
      const Eigen::Vector3d& n = mesh_.point_normals[c.at];
      const Eigen::Vector3d p = point(c.at, x), e1 = point(c.next, x) - p, e2 = point(c.previous, x) - p;
      const double num = e1.squaredNorm() + e2.squaredNorm();
      const double d = n.dot(e1.cross(e2));
      const double s = std::sqrt(eps * eps + d * d), chi = 0.5 * (d + s);
      total += num / chi;
      if (!gradient) continue;
      // d chi / d d = chi / s.
      const Eigen::Vector3d g1 = 2 * e1 / chi - num / (chi * s) * e2.cross(n);
      const Eigen::Vector3d g2 = 2 * e2 / chi - num / (chi * s) * n.cross(e1);
      add(c.next, g1);
      add(c.previous, g2);
      add(c.at, -(g1 + g2));
    }
    return total;
  }

  int num_variables() const { return 2 * static_cast<int>(free_.size()); }

private:
  const QuadMesh& mesh_;
  std::vector<Corner> corners_;
  std::vector<int> free_;
  std::vector<int> local_;
  std::vector<Eigen::Vector3d> base_, t1_, t2_;
};

/// Limited-memory BFGS with a backtracking (Armijo) line search.
Eigen::VectorXd minimize_lbfgs(const RegionEnergy& energy, double eps, Eigen::VectorXd x, int max_iterations) {
  constexpr int kMemory = 8;
  std::deque<Eigen::VectorXd> s_list, y_list;
  Eigen::VectorXd g;
  double f = energy.value(x, eps, &g);
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::VectorXd q = g;
    std::vector<double> alpha(s_list.size());
    for (int i = static_cast<int>(s_list.size()) - 1; i >= 0; --i) {
      alpha[i] = s_list[i].dot(q) / y_list[i].dot(s_list[i]);
      q -= alpha[i] * y_list[i];
    }
    if (!s_list.empty()) q *= s_list.back().dot(y_list.back()) / y_list.back().squaredNorm();
    for (size_t i = 0; i < s_list.size(); ++i) {
      const double beta = y_list[i].dot(q) / y_list[i].dot(s_list[i]);
      q += (alpha[i] - beta) * s_list[i];
    }
    Eigen::VectorXd direction = -q;
    if (!(direction.dot(g) < 0)) direction = -g;  // not a descent direction: steepest descent
    double step = s_list.empty() ? 1.0 / std::max(1.0, g.norm()) : 1.0;
    Eigen::VectorXd x_new, g_new;
    double f_new = f;
    bool found = false;
    for (int k = 0; k < 40; ++k, step *= 0.5) {
      x_new = x + step * direction;
      f_new = energy.value(x_new, eps, &g_new);
      if (f_new <= f + 1e-4 * step * direction.dot(g)) {
        found = true;
        break;
      }
    }
    if (!found) break;
    const Eigen::VectorXd s = x_new - x, y = g_new - g;
    x = std::move(x_new);
    const double gain = f - f_new;
    f = f_new;
    g = std::move(g_new);
    if (s.dot(y) > 1e-16 * s.norm() * y.norm()) {
      s_list.push_back(s);
      y_list.push_back(y);
      if (static_cast<int>(s_list.size()) > kMemory) {
        s_list.pop_front();
        y_list.pop_front();
      }
    }
    if (!(gain > 1e-10 * std::abs(f))) break;
  }
  return x;
}

}  // namespace

int untangle_quads(QuadMesh& mesh, const SurfaceProjection& surface, const std::vector<Hold>& hold,
                   const UntangleOptions& options) {
  const int num_points = static_cast<int>(mesh.points.size());
  if (hold.size() != mesh.points.size())
    throw std::invalid_argument("untangle_quads: " + std::to_string(hold.size()) + " holds for " +
                                std::to_string(num_points) + " points");
  std::vector<std::vector<int>> quads_at(num_points);
  for (size_t q = 0; q < mesh.quads.size(); ++q)
    for (int v : mesh.quads[q]) quads_at[v].push_back(static_cast<int>(q));
  std::vector<double> quality = scaled_jacobians(mesh);
  int mended = 0;
  // Round an inverted quad, the quads within `rings` rings move: the points
  // all of whose quads are among them. Whether that mended the region.
  auto untangle_round = [&](int seed, int rings) {
    std::set<int> region{seed};
    for (int ring = 0; ring < rings; ++ring) {
      std::set<int> grown = region;
      for (int q : region)
        for (int v : mesh.quads[q]) grown.insert(quads_at[v].begin(), quads_at[v].end());
      region = std::move(grown);
    }
    std::vector<int> free;
    std::set<int> seen, affected;
    for (int q : region)
      for (int v : mesh.quads[q]) {
        if (hold[v] != Hold::Free || !seen.insert(v).second) continue;
        if (std::all_of(quads_at[v].begin(), quads_at[v].end(), [&](int w) { return region.count(w) > 0; })) {
          free.push_back(v);
          affected.insert(quads_at[v].begin(), quads_at[v].end());
        }
      }
    if (free.empty()) return false;
    int before = 0;  // inverted quads of the region
    for (int q : affected) before += quality[q] <= 0;
    if (before == 0) return false;
    auto lowest_in = [&] {
      double lowest = 1;
      for (int q : affected) lowest = std::min(lowest, scaled_jacobian(mesh, q));
      return lowest;
    };
    std::vector<Eigen::Vector3d> old_points, old_normals;
    for (int v : free) {
      old_points.push_back(mesh.points[v]);
      old_normals.push_back(mesh.point_normals[v]);
    }
    std::vector<Corner> corners;
    for (int q : affected)
      for (int k = 0; k < 4; ++k) corners.push_back({mesh.quads[q][k], mesh.quads[q][(k + 1) % 4], mesh.quads[q][(k + 3) % 4]});
    RegionEnergy energy(mesh, corners, free);
    // eps from the corners' typical |d|, shrunk while the corners stay
    // positive on the surface, relaxed while they do not.
    energy.set_bases();
    std::vector<double> d = energy.determinants(Eigen::VectorXd::Zero(energy.num_variables()));
    for (double& x : d) x = std::abs(x);
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    const double scale = d[d.size() / 2];
    if (!(scale > 0)) return false;
    double eps = scale;
    std::vector<Eigen::Vector3d> best_points, best_normals;
    double best_lowest = -1;
    for (int outer = 0; outer < options.outer_iterations; ++outer) {
      energy.set_bases();
      const Eigen::VectorXd x =
          minimize_lbfgs(energy, eps, Eigen::VectorXd::Zero(energy.num_variables()), options.inner_iterations);
      for (int v : free) {
        const auto onto = surface.project(energy.point(v, x));
        mesh.points[v] = onto.position;
        mesh.point_normals[v] = onto.normal;
      }
      const double lowest = lowest_in();
      const bool untangled = lowest > 0;
      if (untangled) {
        if (lowest > best_lowest) {
          best_lowest = lowest;
          best_points.clear();
          best_normals.clear();
          for (int v : free) {
            best_points.push_back(mesh.points[v]);
            best_normals.push_back(mesh.point_normals[v]);
          }
        }
        if (eps < 1e-3 * scale) break;
      }
      eps *= untangled ? 0.3 : 0.7;
    }
    // Kept only if it mends: the best untangled state, else where it was.
    const bool keep = !best_points.empty();
    for (size_t i = 0; i < free.size(); ++i) {
      mesh.points[free[i]] = keep ? best_points[i] : old_points[i];
      mesh.point_normals[free[i]] = keep ? best_normals[i] : old_normals[i];
    }
    if (!keep) return false;
    mended += before;
    for (int q : affected) quality[q] = scaled_jacobian(mesh, q);
    return true;
  };
  // The smallest region that mends: the larger ones disturb more good quads.
  int regions = 0;
  for (size_t seed = 0; seed < mesh.quads.size() && regions < options.max_regions; ++seed)
    for (int rings = 1; quality[seed] <= 0 && rings <= options.rings && regions < options.max_regions; ++rings) {
      ++regions;
      if (untangle_round(static_cast<int>(seed), rings)) break;
    }
  return mended;
}

}  // namespace quad
