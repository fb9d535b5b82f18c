#include "quad/distortion_solver.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <cstdlib>

namespace quad {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A triangle's rest shape as the inverse of its edge matrix in a local
/// orthonormal frame, and its share of the total rest area (0 for slivers
/// whose inverse would be meaningless).
struct RestShape {
  Eigen::Matrix2d inverse = Eigen::Matrix2d::Zero();
  double weight = 0;
  double isometric = 0;  ///< DistortionProblem::isometric_weight
};

std::vector<RestShape> rest_shapes(const DistortionProblem& problem) {
  std::vector<RestShape> shapes(problem.rest.size());
  std::vector<double> areas(problem.rest.size(), 0);
  if (!problem.isometric_weight.empty() && problem.isometric_weight.size() != problem.rest.size())
    throw std::invalid_argument("distortion solver: " + std::to_string(problem.isometric_weight.size()) +
                                " isometric weights for " + std::to_string(problem.rest.size()) + " triangles");
  auto extra = [&](size_t t) { return problem.isometric_weight.empty() ? 0.0 : problem.isometric_weight[t]; };
  double total = 0, weighted_total = 0;
  for (size_t t = 0; t < problem.rest.size(); ++t) {
    const auto& p = problem.rest[t];
    areas[t] = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    total += areas[t];
    weighted_total += areas[t] * (1 + extra(t));
  }
  if (!(total > 0)) throw std::invalid_argument("distortion solver: the rest triangles have no area");
  if (!problem.plane_metric.empty() && problem.plane_metric.size() != problem.rest.size())
    throw std::invalid_argument("distortion solver: " + std::to_string(problem.plane_metric.size()) +
                                " plane metrics for " + std::to_string(problem.rest.size()) + " triangles");
  const double min_area = 1e-12 * total / problem.rest.size();
  for (size_t t = 0; t < problem.rest.size(); ++t) {
    if (areas[t] <= min_area) continue;
    shapes[t].inverse = rest_edge_matrix(problem.rest[t]).inverse();
    shapes[t].weight = areas[t] * (1 + extra(t)) / weighted_total;
    shapes[t].isometric = extra(t);
  }
  return shapes;
}

/// Columns: the planar edge vectors c1 - c0 and c2 - c0.
Eigen::Matrix2d edge_matrix(const std::array<Eigen::Vector2d, 3>& c) {
  Eigen::Matrix2d m;
  m.col(0) = c[1] - c[0];
  m.col(1) = c[2] - c[0];
  return m;
}

std::array<Eigen::Vector2d, 3> triangle_corners(const DistortionProblem& problem, size_t t,
                                                const std::vector<Eigen::Vector2d>& x) {
  return {corner_position(problem.corners[t][0], x), corner_position(problem.corners[t][1], x),
          corner_position(problem.corners[t][2], x)};
}

/// The energy of one Jacobian (see the header) with its gradient and its
/// Hessian projected onto the positive semi-definite cone, all with respect
/// to (J00, J01, J10, J11).
struct LocalEnergy {
  double value;
  Eigen::Vector4d gradient;
  Eigen::Matrix4d hessian;
};

double local_value(const Eigen::Matrix2d& jacobian, const DistortionSettings& settings, double isometric) {
  const double s = jacobian.squaredNorm(), det = jacobian.determinant();
  const double c = settings.conformal_weight, p = settings.plane_area_weight;
  const double sd = s * (1 + 1 / (det * det));
  const double f = (1 - c) * sd + c * 2 * s / det;
  return ((1 - p) * f + p * f * det + isometric * sd) / (1 + isometric);
}

LocalEnergy local_energy(const Eigen::Matrix2d& jacobian, const DistortionSettings& settings, double isometric) {
  const Eigen::Vector4d j(jacobian(0, 0), jacobian(0, 1), jacobian(1, 0), jacobian(1, 1));
  const double s = j.squaredNorm();
  const double det = jacobian.determinant();
  const Eigen::Vector4d ddet(j[3], -j[2], -j[1], j[0]);
  Eigen::Matrix4d hdet = Eigen::Matrix4d::Zero();
  hdet(0, 3) = hdet(3, 0) = 1;
  hdet(1, 2) = hdet(2, 1) = -1;
  const double inv1 = 1 / det, inv2 = inv1 * inv1, inv3 = inv2 * inv1, inv4 = inv2 * inv2;
  const double c = settings.conformal_weight, p = settings.plane_area_weight;
  const Eigen::Matrix4d jd = j * ddet.transpose() + ddet * j.transpose();
  const Eigen::Matrix4d dd = ddet * ddet.transpose();
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  // SD = s (1 + 1/det^2), MIPS = 2 s / det, f = (1 - c) SD + c MIPS
  const double sd = s * (1 + inv2);
  const Eigen::Vector4d g_sd = 2 * (1 + inv2) * j - 2 * s * inv3 * ddet;
  const Eigen::Matrix4d h_sd = 2 * (1 + inv2) * identity - 4 * inv3 * jd + s * (6 * inv4 * dd - 2 * inv3 * hdet);
  const double f = (1 - c) * sd + c * 2 * s * inv1;
  const Eigen::Vector4d gf = (1 - c) * g_sd + c * 2 * (2 * inv1 * j - s * inv2 * ddet);
  const Eigen::Matrix4d hf = (1 - c) * h_sd + c * 2 * (2 * inv1 * identity - 2 * inv2 * jd + 2 * s * inv3 * dd - s * inv2 * hdet);
  // ((1 - p) f + p f det + i SD) / (1 + i), i the triangle's isometric weight
  const double scale = 1 / (1 + isometric);
  LocalEnergy e;
  e.value = scale * ((1 - p) * f + p * f * det + isometric * sd);
  e.gradient = scale * ((1 - p) * gf + p * (gf * det + f * ddet) + isometric * g_sd);
  const Eigen::Matrix4d h =
      scale * ((1 - p) * hf + p * (hf * det + gf * ddet.transpose() + ddet * gf.transpose() + f * hdet) + isometric * h_sd);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(h);
  e.hessian = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
  return e;
}

/// d vec(J) / d (u0, v0, u1, v1, u2, v2) for J = metric * edge_matrix * inverse,
/// the metric held still.
Eigen::Matrix<double, 4, 6> jacobian_derivative(const Eigen::Matrix2d& inverse, const Eigen::Matrix2d& metric) {
  const Eigen::Vector2d c[3] = {-(inverse.row(0) + inverse.row(1)).transpose(), inverse.row(0).transpose(),
                                inverse.row(1).transpose()};
  Eigen::Matrix<double, 4, 6> b = Eigen::Matrix<double, 4, 6>::Zero();
  for (int k = 0; k < 3; ++k) {
    b(0, 2 * k) = c[k][0];
    b(1, 2 * k) = c[k][1];
    b(2, 2 * k + 1) = c[k][0];
    b(3, 2 * k + 1) = c[k][1];
  }
  // Row-major vec: vec(L J) = (L kron I) vec(J).
  Eigen::Matrix4d metric_kron = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) metric_kron.block<2, 2>(2 * i, 2 * k) = metric(i, k) * Eigen::Matrix2d::Identity();
  return metric_kron * b;
}

/// Largest t such that no triangle degenerates on [0, t) moving along `direction`.
double max_injective_step(const DistortionProblem& problem, const std::vector<Eigen::Vector2d>& x,
                          const std::vector<Eigen::Vector2d>& direction) {
  double t_max = kInfinity;
  for (size_t t = 0; t < problem.corners.size(); ++t) {
    std::array<Eigen::Vector2d, 3> d;
    for (int k = 0; k < 3; ++k) {
      const CornerSource& c = problem.corners[t][k];
      d[k] = c.variable < 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(c.rotation * direction[c.variable]);
    }
    const Eigen::Matrix2d e = edge_matrix(triangle_corners(problem, t, x)), de = edge_matrix(d);
    // det(e + t de) = a t^2 + b t + c
    const double a = de.determinant();
    const double b = e(0, 0) * de(1, 1) + de(0, 0) * e(1, 1) - e(0, 1) * de(1, 0) - de(0, 1) * e(1, 0);
    const double c = e.determinant();
    double root = kInfinity;
    if (std::abs(a) < 1e-300 * std::max(1.0, std::abs(b))) {
      if (b < 0) root = -c / b;
    } else {
      const double disc = b * b - 4 * a * c;
      if (disc >= 0) {
        // Numerically stable roots of the quadratic.
        const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
        for (double r : {q / a, q != 0 ? c / q : kInfinity})
          if (r > 0) root = std::min(root, r);
      }
    }
    t_max = std::min(t_max, root);
  }
  return t_max;
}

/// The plane metric of triangle t with corners c (identity without one).
Eigen::Matrix2d metric_at(const DistortionProblem& problem, size_t t, const std::array<Eigen::Vector2d, 3>& c) {
  if (problem.plane_metric.empty()) return Eigen::Matrix2d::Identity();
  return problem.plane_metric[t]((c[0] + c[1] + c[2]) / 3);
}

double energy_of(const DistortionProblem& problem, const std::vector<RestShape>& shapes,
                 const std::vector<Eigen::Vector2d>& x, const DistortionSettings& settings) {
  double energy = 0;
  for (size_t t = 0; t < problem.rest.size(); ++t) {
    const auto c = triangle_corners(problem, t, x);
    const Eigen::Matrix2d e = edge_matrix(c);
    if (!(e.determinant() > 0)) return kInfinity;
    if (shapes[t].weight == 0) continue;
    const Eigen::Matrix2d metric = metric_at(problem, t, c);
    if (!(metric.determinant() > 0)) return kInfinity;
    energy += shapes[t].weight * local_value(metric * e * shapes[t].inverse, settings, shapes[t].isometric);
  }
  return energy;
}

}  // namespace

Eigen::Matrix2d PlaneMetric::operator()(const Eigen::Vector2d& centroid) const {
  const Eigen::Vector2d d = centroid - origin;
  return at + d.x() * slope[0] + d.y() * slope[1];
}

Eigen::Matrix2d rest_edge_matrix(const std::array<Eigen::Vector3d, 3>& p) {
  const Eigen::Vector3d e1 = p[1] - p[0], e2 = p[2] - p[0];
  const double l1 = e1.norm();
  Eigen::Matrix2d m;
  m << l1, e1.dot(e2) / l1, 0, e1.cross(e2).norm() / l1;
  return m;
}

Eigen::Vector2d corner_position(const CornerSource& corner, const std::vector<Eigen::Vector2d>& x) {
  if (corner.variable < 0) return corner.offset;
  return corner.rotation * x[corner.variable] + corner.offset;
}

double distortion_energy(const DistortionProblem& problem, const std::vector<Eigen::Vector2d>& x,
                         const DistortionSettings& settings) {
  return energy_of(problem, rest_shapes(problem), x, settings);
}

int count_inverted(const DistortionProblem& problem, const std::vector<Eigen::Vector2d>& x) {
  int inverted = 0;
  for (size_t t = 0; t < problem.corners.size(); ++t) {
    const auto c = triangle_corners(problem, t, x);
    if (CGAL::orientation(Kernel::Point_2(c[0].x(), c[0].y()), Kernel::Point_2(c[1].x(), c[1].y()),
                          Kernel::Point_2(c[2].x(), c[2].y())) != CGAL::LEFT_TURN)
      ++inverted;
  }
  return inverted;
}

struct DistortionSolver::Impl {
  explicit Impl(const DistortionProblem& shape) : num_variables(shape.num_variables) {
    if (shape.rest.size() != shape.corners.size())
      throw std::invalid_argument("distortion solver: " + std::to_string(shape.corners.size()) + " corner triples for " +
                                  std::to_string(shape.rest.size()) + " triangles");
    const size_t num_triangles = shape.corners.size();
    corner_variables.resize(num_triangles);
    // Triangles without energy (slivers, which the refinements by paths
    // have many of) have no entries: with them the factorization was slower
    // (the dumbbell's icosahedron layout: 38.5 against 34 s).
    const std::vector<RestShape> shapes = rest_shapes(shape);
    weighted.resize(num_triangles);
    std::vector<Eigen::Triplet<double>> pattern_entries;
    for (size_t t = 0; t < num_triangles; ++t) {
      weighted[t] = shapes[t].weight != 0;
      for (int a = 0; a < 3; ++a) {
        corner_variables[t][a] = shape.corners[t][a].variable;
        for (int b = 0; b < 3; ++b)
          if (weighted[t] && shape.corners[t][a].variable >= 0 && shape.corners[t][b].variable >= 0)
            for (int r = 0; r < 2; ++r)
              for (int c = 0; c < 2; ++c)
                pattern_entries.emplace_back(2 * shape.corners[t][a].variable + r, 2 * shape.corners[t][b].variable + c,
                                             0.0);
      }
    }
    // Variables that no triangle touches still need a pivot.
    for (int i = 0; i < 2 * num_variables; ++i) pattern_entries.emplace_back(i, i, 0.0);
    pattern.resize(2 * num_variables, 2 * num_variables);
    pattern.setFromTriplets(pattern_entries.begin(), pattern_entries.end());
    pattern.makeCompressed();
    auto index_of = [&](int row, int col) {
      const int* begin = pattern.innerIndexPtr() + pattern.outerIndexPtr()[col];
      const int* end = pattern.innerIndexPtr() + pattern.outerIndexPtr()[col + 1];
      return static_cast<int>(std::lower_bound(begin, end, row) - pattern.innerIndexPtr());
    };
    entry.assign(num_triangles, {});
    for (size_t t = 0; t < num_triangles; ++t)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) {
              const int va = corner_variables[t][a], vb = corner_variables[t][b];
              entry[t][((a * 3 + b) * 2 + r) * 2 + c] =
                  weighted[t] && va >= 0 && vb >= 0 ? index_of(2 * va + r, 2 * vb + c) : -1;
            }
    diagonal.resize(2 * num_variables);
    for (int i = 0; i < 2 * num_variables; ++i) diagonal[i] = index_of(i, i);
  }

  DistortionResult minimize(const DistortionProblem& problem, std::vector<Eigen::Vector2d> start,
                            const DistortionSettings& settings);

  int num_variables;
  std::vector<std::array<int, 3>> corner_variables;
  std::vector<char> weighted;
  /// The Hessian's entries, all zero; per triangle, where its block of
  /// corners a and b, row r and column c goes in the values (-1: pinned),
  /// and where each diagonal entry is.
  Eigen::SparseMatrix<double> pattern;
  std::vector<std::array<int, 36>> entry;
  std::vector<int> diagonal;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analyzed = false;
};

DistortionResult DistortionSolver::Impl::minimize(const DistortionProblem& problem, std::vector<Eigen::Vector2d> start,
                                                  const DistortionSettings& settings) {
  bool same_shape = problem.num_variables == num_variables && problem.corners.size() == corner_variables.size() &&
                    problem.rest.size() == problem.corners.size();
  for (size_t t = 0; same_shape && t < problem.corners.size(); ++t)
    for (int a = 0; a < 3; ++a) same_shape = same_shape && problem.corners[t][a].variable == corner_variables[t][a];
  if (!same_shape)
    throw std::invalid_argument("distortion solver: the problem's triangles use other variables than the solver was made for");
  if (static_cast<int>(start.size()) != problem.num_variables)
    throw std::invalid_argument("distortion solver: " + std::to_string(start.size()) + " start values for " +
                                std::to_string(problem.num_variables) + " variables");
  if (const int inverted = count_inverted(problem, start); inverted > 0)
    throw std::invalid_argument("distortion solver: the start inverts " + std::to_string(inverted) + " triangles");
  const std::vector<RestShape> shapes = rest_shapes(problem);
  for (size_t t = 0; t < shapes.size(); ++t)
    if ((shapes[t].weight != 0) != (weighted[t] != 0))
      throw std::invalid_argument("distortion solver: triangle " + std::to_string(t) +
                                  " has energy in one of the problems and none in the other");
  std::vector<Eigen::Matrix<double, 4, 6>> derivatives(shapes.size());
  for (size_t t = 0; t < shapes.size(); ++t) derivatives[t] = jacobian_derivative(shapes[t].inverse, Eigen::Matrix2d::Identity());

  DistortionResult result;
  result.x = std::move(start);
  double energy = energy_of(problem, shapes, result.x, settings);
  if (!problem.plane_metric.empty() && !(energy < kInfinity))
    throw std::invalid_argument("distortion solver: a plane metric at the start does not preserve orientation");
  result.energy.push_back(energy);
  const int n = problem.num_variables;
  if (n == 0) {
    result.converged = true;
    return result;
  }

  Eigen::SparseMatrix<double> hessian = pattern;
  double* values = hessian.valuePtr();
  for (int iteration = 1; iteration <= settings.max_iterations; ++iteration) {
    Eigen::VectorXd gradient = Eigen::VectorXd::Zero(2 * n);
    std::fill(values, values + hessian.nonZeros(), 0.0);
    double diagonal_scale = 0;
    for (size_t t = 0; t < shapes.size(); ++t) {
      if (shapes[t].weight == 0) continue;
      const auto corners = triangle_corners(problem, t, result.x);
      const Eigen::Matrix2d plane_jacobian = edge_matrix(corners) * shapes[t].inverse;
      const Eigen::Matrix2d metric = metric_at(problem, t, corners);
      const LocalEnergy local = local_energy(metric * plane_jacobian, settings, shapes[t].isometric);
      const Eigen::Matrix<double, 4, 6> derivative =
          problem.plane_metric.empty() ? derivatives[t] : jacobian_derivative(shapes[t].inverse, metric);
      Eigen::Matrix<double, 6, 1> g = shapes[t].weight * derivative.transpose() * local.gradient;
      if (!problem.plane_metric.empty()) {
        // The metric moves with the centroid, a third of each corner's move.
        for (int a = 0; a < 2; ++a) {
          const Eigen::Matrix2d moved = problem.plane_metric[t].slope[a] * plane_jacobian;
          const double along = shapes[t].weight / 3 *
                               local.gradient.dot(Eigen::Vector4d(moved(0, 0), moved(0, 1), moved(1, 0), moved(1, 1)));
          for (int k = 0; k < 3; ++k) g[2 * k + a] += along;
        }
      }
      const Eigen::Matrix<double, 6, 6> h = shapes[t].weight * derivative.transpose() * local.hessian * derivative;
      for (int a = 0; a < 3; ++a) {
        const CornerSource& ca = problem.corners[t][a];
        if (ca.variable < 0) continue;
        const Eigen::Matrix2d& ra = ca.rotation;
        gradient.segment<2>(2 * ca.variable) += ra.transpose() * g.segment<2>(2 * a);
        for (int b = 0; b < 3; ++b) {
          const CornerSource& cb = problem.corners[t][b];
          if (cb.variable < 0) continue;
          const Eigen::Matrix2d block = ra.transpose() * h.block<2, 2>(2 * a, 2 * b) * cb.rotation;
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) {
              values[entry[t][((a * 3 + b) * 2 + r) * 2 + c]] += block(r, c);
              if (ca.variable == cb.variable && r == c) diagonal_scale = std::max(diagonal_scale, std::abs(block(r, c)));
            }
        }
      }
    }
    double regularization = 1e-10 * std::max(diagonal_scale, 1e-300);
    Eigen::VectorXd step;
    for (int attempt = 0; attempt < 8; ++attempt, regularization *= 100) {
      Eigen::SparseMatrix<double> regularized = hessian;
      for (int i = 0; i < 2 * n; ++i) regularized.valuePtr()[diagonal[i]] += regularization;
      if (!analyzed) {
        solver.analyzePattern(regularized);
        analyzed = true;
      }
      solver.factorize(regularized);
      if (solver.info() != Eigen::Success) continue;
      step = solver.solve(-gradient);
      if (solver.info() == Eigen::Success && step.allFinite() && step.dot(gradient) < 0) break;
      step.resize(0);
    }
    if (step.size() == 0) step = -gradient;  // the Hessian failed: fall back to steepest descent
    std::vector<Eigen::Vector2d> direction(n);
    for (int i = 0; i < n; ++i) direction[i] = step.segment<2>(2 * i);
    const double slope = step.dot(gradient);
    double alpha = std::min(1.0, 0.8 * max_injective_step(problem, result.x, direction));
    std::vector<Eigen::Vector2d> trial(n);
    double trial_energy = kInfinity;
    for (int halving = 0; halving < 40; ++halving, alpha *= 0.5) {
      for (int i = 0; i < n; ++i) trial[i] = result.x[i] + alpha * direction[i];
      trial_energy = energy_of(problem, shapes, trial, settings);
      if (trial_energy <= energy + 1e-4 * alpha * slope && count_inverted(problem, trial) == 0) break;
      trial_energy = kInfinity;
    }
    if (!(trial_energy < energy)) {  // no step lowers the energy any more
      result.converged = true;
      break;
    }
    const double decrease = energy - trial_energy;
    result.x = trial;
    energy = trial_energy;
    result.energy.push_back(energy);
    if (settings.progress) settings.progress(iteration, energy, result.x);
    if (decrease < settings.relative_tolerance * energy) {
      result.converged = true;
      break;
    }
  }
  return result;
}

DistortionSolver::DistortionSolver(const DistortionProblem& shape) : impl_(std::make_unique<Impl>(shape)) {}
DistortionSolver::~DistortionSolver() = default;
DistortionSolver::DistortionSolver(DistortionSolver&&) noexcept = default;
DistortionSolver& DistortionSolver::operator=(DistortionSolver&&) noexcept = default;

DistortionResult DistortionSolver::minimize(const DistortionProblem& problem, std::vector<Eigen::Vector2d> start,
                                            const DistortionSettings& settings) {
  return impl_->minimize(problem, std::move(start), settings);
}

DistortionResult minimize_distortion(const DistortionProblem& problem, std::vector<Eigen::Vector2d> start,
                                     const DistortionSettings& settings) {
  return DistortionSolver(problem).minimize(problem, std::move(start), settings);
}

}  // namespace quad
