#pragma once
// Injective, distortion-minimizing maps of triangles into the plane:
// projected Newton (Teran et al. 2005: each triangle's Hessian projected
// onto the positive semi-definite cone) with a line search capped before the
// first step that would invert a triangle (Smith & Schaefer 2015). Every
// iterate is injective triangle by triangle if the start is, and the energy
// never increases.
//
// The energy per triangle, J its Jacobian (rest shape -> plane):
//   f(J) = (1 - c) SD(J) + c MIPS(J),   SD = |J|^2 + |J^-1|^2,  MIPS = 2 |J|^2 / det J
// (both 4 at a rotation), measured per unit of rest area with weight 1 - p
// and per unit of plane area with weight p: (1 - p) f + p f det J.
// c = p = 0 is the symmetric Dirichlet energy. For quads, angles count more
// than areas (c), and the plane is what the grid samples (p): a small piece
// of surface blown up around a layout corner costs what it spoils.
//
// A corner's position is an affine function of one free 2D variable (a
// rotation, then a translation) or a constant. That covers plain charts
// (identity), seamless charts whose copies of one vertex are related by the
// layout's transition functions, and pinned corners.
//
// A triangle may carry a plane metric L: its energy is then f(L J), the
// distortion of the plane map followed by L. An inter-surface map measures
// A's triangles against B this way, L being the inverse of B's chart where
// the triangle lies; L then moves with the triangle, to first order: affine
// in the triangle's centroid (gradients exact for that model, Hessians with
// L held still).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace quad {

/// Position of a triangle corner: rotation * x[variable] + offset, or
/// `offset` alone when variable is -1 (pinned).
struct CornerSource {
  int variable = -1;
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

/// A triangle's plane metric (see above):
/// L(c) = at + (c - origin).x() slope[0] + (c - origin).y() slope[1], c the
/// triangle's centroid in the plane.
struct PlaneMetric {
  Eigen::Matrix2d at = Eigen::Matrix2d::Identity();
  std::array<Eigen::Matrix2d, 2> slope{Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Matrix2d operator()(const Eigen::Vector2d& centroid) const;
};

/// The problem: every triangle's rest shape (its 3D corners, already in the
/// units wanted in the plane) and where its three planar corners come from.
/// Rest triangles with (nearly) no area carry no energy but still must not
/// invert.
struct DistortionProblem {
  std::vector<std::array<Eigen::Vector3d, 3>> rest;
  std::vector<std::array<CornerSource, 3>> corners;
  int num_variables = 0;
  /// Per triangle, L above (positive determinant where the energy is
  /// evaluated; elsewhere the energy is infinite); empty: the identity.
  std::vector<PlaneMetric> plane_metric;
  /// Per triangle, i >= 0: its energy is (f' + i SD) / (1 + i), f' the
  /// energy above, and its share of the total 1 + i times its area's, so
  /// the energy stays a weighted mean (4 for an isometry), and the
  /// isometry stays the minimum. Empty: 0 everywhere.
  std::vector<double> isometric_weight;
};

struct DistortionSettings {
  double conformal_weight = 0;   ///< c above
  double plane_area_weight = 0;  ///< p above
  int max_iterations = 200;
  /// Stop when an iteration lowers the energy by less than this fraction.
  double relative_tolerance = 1e-8;
  /// Called after every iteration with its number, the energy and the variables.
  std::function<void(int iteration, double energy, const std::vector<Eigen::Vector2d>& x)> progress;
};

struct DistortionResult {
  std::vector<Eigen::Vector2d> x;
  /// Area-weighted mean energy (4 for an isometry), at the start and after every iteration.
  std::vector<double> energy;
  bool converged = false;
};

/// A rest triangle's edge matrix (columns p1 - p0 and p2 - p0) in an
/// orthonormal frame of its plane, p1 - p0 along the first axis.
Eigen::Matrix2d rest_edge_matrix(const std::array<Eigen::Vector3d, 3>& p);

/// Planar position of one corner under variables `x`.
Eigen::Vector2d corner_position(const CornerSource& corner, const std::vector<Eigen::Vector2d>& x);

/// The energy above, as the solver sees it (area-weighted mean); infinity if
/// a triangle is not strictly positively oriented in floating point.
double distortion_energy(const DistortionProblem& problem, const std::vector<Eigen::Vector2d>& x,
                         const DistortionSettings& settings = {});

/// Triangles that are not strictly counter-clockwise, by exact predicates.
int count_inverted(const DistortionProblem& problem, const std::vector<Eigen::Vector2d>& x);

/// Minimizes the energy from `start`.
/// @throw std::invalid_argument if `start` inverts a triangle or has the wrong size.
DistortionResult minimize_distortion(const DistortionProblem& problem, std::vector<Eigen::Vector2d> start,
                                     const DistortionSettings& settings = {});

/// minimize_distortion for problems of one shape again and again (the same
/// triangles on the same variables, the same slivers without energy; plane
/// metrics may change), as an inter-surface map's rounds of one step each
/// need: the sparsity of the Hessian, where each triangle's entries go in
/// it and its analysis for the sparse Cholesky factorization are made once.
class DistortionSolver {
public:
  /// @throw std::invalid_argument if `shape` has not one corner triple per rest triangle.
  explicit DistortionSolver(const DistortionProblem& shape);
  ~DistortionSolver();
  DistortionSolver(DistortionSolver&&) noexcept;  ///< the moved-from solver may only be destroyed or assigned
  DistortionSolver& operator=(DistortionSolver&&) noexcept;
  /// @throw std::invalid_argument as minimize_distortion, or if `problem`'s
  /// triangles use other variables than those of the shape given, or a
  /// triangle has energy in one and none in the other (rest_shapes' slivers).
  DistortionResult minimize(const DistortionProblem& problem, std::vector<Eigen::Vector2d> start,
                            const DistortionSettings& settings = {});

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quad
