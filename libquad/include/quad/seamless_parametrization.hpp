#pragma once
// A seamless parametrization of a layout's patches: patch f maps onto a
// convex polygon (a quad patch onto its a x b rectangle), the layout
// vertices pinned at the polygon's corners, and across every layout edge the
// two charts are related by the rigid motion that glues the two polygons'
// sides (for rectangles, a rotation by a multiple of 90 degrees). The
// vertices on an embedded path are not tied to their polygon's side: each
// has one position, seen from both patches through that transition, so the
// sides (the iso-lines that become the quad mesh's patch boundaries, or
// where an inter-surface map glues its patches) move across the surface
// where that lowers the distortion. The embedded paths give only the start
// and the combinatorics.
//
// Start: a mean-value Tutte map of every patch onto its polygon (sides by
// arc length). Then the distortion of all patches together is minimized with
// no triangle ever inverting (distortion_solver.hpp).
#include "quad/patch_parametrization.hpp"
#include "quad/distortion_solver.hpp"

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace quad {

/// One patch's polygon: layout face, the positions in its boundary loop
/// (PatchMesh::boundary) of the polygon's corners, counter-clockwise, and
/// the corners' positions; sides glued to each other must have the same
/// length. Side nodes: (loop position, point on a side) where a side meets
/// two neighbours (a quad layout's T-junctions).
struct PolygonPatch {
  int layout_face = -1;
  std::vector<int> loop_corner;
  std::vector<Eigen::Vector2d> corners;
  std::vector<std::pair<int, Eigen::Vector2d>> side_nodes;
};

struct SeamlessSettings {
  /// Model length of one unit in the plane (a quad's edge).
  double unit_length = 1;
  /// Where a layout does not fit its landmarks (the sides of one chord ring
  /// differ in length), the optimum put the misfit round the corners, the
  /// charts' cones, and twisted the quads there. Each triangle gets the
  /// isometric weight corner_weight exp(-(d / corner_radius)^2)
  /// (DistortionProblem::isometric_weight), d its distance from its patch's
  /// nearest corner in plane units. 3 was measured before the relaxation
  /// and the split points moved; now 0.5 leaves 21 inverted quads over
  /// compare-quads' 25 cases against 3's 28 and 0's 26, with higher means
  /// and 5th percentiles on most (docs/BENCHMARKS.md).
  double corner_weight = 0.5;
  double corner_radius = 1.5;
  /// Mostly conformal, half per plane area: on the synthetic and shared
  /// layouts this gave the fewest inverted quads (docs/BENCHMARKS.md). Stop
  /// when an iteration gains less than 1e-4 of the energy: 1e-6 ran the
  /// dumbbell's 14k quads to the 100-iteration cap (35 s against 9.5 s) for
  /// the same inverted quads, give or take a few.
  DistortionSettings solver{0.9, 0.5, 100, 1e-4, {}};
  /// Cells of the grid may be rectangles up to max_aspect : 1 instead of
  /// squares. One count per chord cannot fit every patch the chord crosses
  /// (an arm, then the chest): measured against squares, the optimum puts
  /// that misfit into stretch across the grid's axes, which is shear, and
  /// the scaled Jacobian sees it. So the solve is repeated aspect_rounds
  /// times, each triangle's energy measured after the plane metric
  /// diag(sqrt(r), 1 / sqrt(r)), r its current stretch along u over v
  /// (model length per unit of u, over that per unit of v) clamped to
  /// [1 / max_aspect, max_aspect]: stretch along the axes is then free up
  /// to the bound, angles and areas are not. 1: squares, one solve.
  double max_aspect = 1;
  int aspect_rounds = 3;
  /// Newton iterations per round: each starts from the optimum of the
  /// last, and on the templates the three rounds took 13 together; where
  /// the first solve ran to its cap (unsmoothed paths through the
  /// dumbbell's neck), uncapped rounds doubled the quad stage.
  int aspect_round_iterations = 10;
  /// Mesh vertices at polygon corners that may move. Where one is a corner
  /// of every polygon round it and they turn once round it (a regular
  /// point, such as a split point between two faces split into quads), it
  /// gets one variable, seen from each patch through the transitions round
  /// it, like a vertex inside a side; the others (cones, T-junctions, nodes
  /// not listed) stay pinned. A pinned regular point holds the charts round
  /// it to a place the counts did not choose: the 5th-95th percentile of
  /// the split points' quad corners on a template was 23-152 degrees
  /// instead of 90. Moving T-junctions too left 1-2 quads of the bundled
  /// fish inverted at four quad counts out of four (docs/BENCHMARKS.md).
  std::vector<int> movable_nodes;
  /// Larger problems keep the start: a sparse Cholesky factorization of
  /// millions of variables (a target refined far below the quads) takes
  /// gigabytes and minutes.
  int max_variables = 400000;
};

class SeamlessParametrization {
public:
  /// @throw std::runtime_error if a patch's start map folds, or if two patches
  /// meeting at a layout edge give its side different lengths.
  SeamlessParametrization(const PatchMesh& patch_mesh, std::vector<PolygonPatch> patches,
                          const SeamlessSettings& settings = {});
  SeamlessParametrization(PatchMesh&&, std::vector<PolygonPatch>, const SeamlessSettings& = {}) = delete;

  /// A rigid motion of the plane: p -> rotation p + offset.
  struct Motion {
    Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
    Motion after(const Motion& first) const;  ///< this o first
    Motion inverse() const;
  };
  /// Where a point of a chart is: the problem triangle that holds it, the
  /// motion from the chart asked about into that triangle's chart, and the
  /// point's barycentric coordinates there.
  struct Location {
    int triangle = -1;
    Motion into_triangle_chart;
    Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  };
  /// The point at `uv` of patch `patch`'s chart (its polygon; points past a
  /// side are found in the neighbouring chart). nullopt if no triangle holds
  /// it (outside a disk layout). `hint`: a triangle to start the walk from,
  /// set to the one found when it is in `patch`.
  std::optional<Location> locate(int patch, const Eigen::Vector2d& uv, int* hint = nullptr) const;
  /// The point `uv` of the chart that `from.into_triangle_chart` maps into
  /// the chart of `from.triangle`, found by walking straight from there;
  /// nullopt if the walk leaves the layout or does not end. Near a landmark
  /// the charts form a cone, where a long walk can go round the wrong side:
  /// walks from a nearby known location are the ones to trust.
  std::optional<Location> walk(const Location& from, const Eigen::Vector2d& uv) const;
  /// The surface point at `uv` of patch `patch`'s chart (see locate).
  std::optional<SurfacePoint> lift(int patch, const Eigen::Vector2d& uv, int* hint = nullptr) const;
  /// The surface point of a location (barycentric coordinates round-off
  /// outside its triangle clamped onto it).
  SurfacePoint surface_point(const Location& location) const;

  /// Its plane metrics are those of the last solve (the aspect rounds' or reoptimize's).
  const DistortionProblem& problem() const { return problem_; }
  /// How many of SeamlessSettings::movable_nodes got a variable (the regular ones).
  int moved_nodes() const { return moved_nodes_; }
  /// Whether the distortion was minimized (see SeamlessSettings::max_variables).
  bool optimized() const { return optimized_; }
  /// Patches whose start map needed uniform weights (the mean-value map folded).
  int uniform_weight_patches() const { return uniform_weight_patches_; }
  const std::vector<Eigen::Vector2d>& variables() const { return x_; }
  /// Energy at the start and after every iteration of the first solve, against squares (see DistortionResult).
  const std::vector<double>& energy() const { return energy_; }
  /// Newton iterations of the aspect rounds (SeamlessSettings::max_aspect), all rounds together.
  int aspect_iterations() const { return aspect_iterations_; }
  /// Patch (index into the patches given) of each problem triangle.
  const std::vector<int>& triangle_patch() const { return triangle_patch_; }
  /// Mesh face (of the patch mesh) of each problem triangle; its corners
  /// are that face's vertices in order.
  const std::vector<int>& triangle_faces() const { return triangle_face_; }
  /// Per problem triangle, its patch's uv of its corners.
  std::array<Eigen::Vector2d, 3> triangle_uv(int triangle) const;
  /// The triangle across the edge opposite corner k of `triangle` (-1: none),
  /// and the motion from this triangle's chart into that one's.
  int neighbour(int triangle, int k) const { return neighbours_[triangle][k]; }
  const Motion& crossing(int triangle, int k) const { return crossing_[triangle][k]; }
  /// Minimizes again from the current charts, each triangle's energy now
  /// measured after its plane metric (DistortionProblem::plane_metric, one
  /// per problem triangle). Returns the solver's energies; energy() stays
  /// the first optimization's, and problem() keeps these metrics.
  std::vector<double> reoptimize(std::vector<PlaneMetric> plane_metric, const DistortionSettings& settings);
  /// Puts the charts back to earlier variables (from variables()).
  /// @throw std::invalid_argument if they invert a triangle or have the wrong size.
  void set_variables(std::vector<Eigen::Vector2d> x);

private:
  const PatchMesh* patch_mesh_;
  std::vector<PolygonPatch> patches_;
  DistortionProblem problem_;
  /// Made by the first reoptimize, kept for the others.
  std::unique_ptr<DistortionSolver> solver_;
  std::vector<Eigen::Vector2d> x_;
  std::vector<double> energy_;
  int uniform_weight_patches_ = 0;
  int moved_nodes_ = 0;
  int aspect_iterations_ = 0;
  bool optimized_ = false;
  std::vector<int> triangle_patch_;
  std::vector<int> triangle_face_;  ///< mesh face of each problem triangle
  /// Per triangle and corner k: the triangle across the edge opposite k (-1:
  /// none), and the motion from this triangle's chart into that one's.
  std::vector<std::array<int, 3>> neighbours_;
  std::vector<std::array<Motion, 3>> crossing_;
  std::vector<int> first_triangle_;  ///< per patch
  Eigen::Vector3d barycentric(int triangle, const Eigen::Vector2d& uv) const;
  /// The rounds of SeamlessSettings::max_aspect.
  void free_aspect(const SeamlessSettings& settings);
};

}  // namespace quad
