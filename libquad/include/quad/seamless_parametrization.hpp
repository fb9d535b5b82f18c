#pragma once
// A seamless parametrization of a quad layout's patches: patch f maps onto
// its a x b rectangle, the layout vertices pinned at the rectangle corners,
// and across every layout edge the two charts are related by the rigid
// motion (a rotation by a multiple of 90 degrees) that glues the two
// rectangles' sides. The vertices on an embedded path are not tied to their
// rectangle's side: each has one position, seen from both patches through
// that transition, so the rectangle sides (the iso-lines that become the
// quad mesh's patch boundaries) move across the surface where that lowers the
// distortion. The embedded paths give only the start and the combinatorics.
//
// Start: a mean-value Tutte map of every patch onto its rectangle (sides by
// arc length). Then the distortion of all patches together is minimized with
// no triangle ever inverting (distortion_solver.hpp).
#include "quad/patch_parametrization.hpp"
#include "quad/distortion_solver.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

namespace quad {

/// One patch's rectangle: layout face, the positions in its boundary loop
/// (PatchMesh::boundary) of the rectangle's corners (0,0), (width,0),
/// (width,height), (0,height), counter-clockwise, and the size in quads;
/// T-junctions (loop position, point on a side at an integer position),
/// where a side meets two neighbours.
struct RectanglePatch {
  int layout_face = -1;
  std::array<int, 4> loop_corner{};
  int width = 1, height = 1;
  std::vector<std::pair<int, Eigen::Vector2d>> side_nodes;
};

struct SeamlessSettings {
  /// Model length of one unit in the plane (a quad's edge).
  double unit_length = 1;
  /// Mostly conformal, half per plane area: on the synthetic and shared
  /// layouts this gave the fewest inverted quads (docs/BENCHMARKS.md). Stop
  /// when an iteration gains less than 1e-4 of the energy: 1e-6 ran the
  /// dumbbell's 14k quads to the 100-iteration cap (35 s against 9.5 s) for
  /// the same inverted quads, give or take a few.
  DistortionSettings solver{0.9, 0.5, 100, 1e-4, {}};
  /// Larger problems keep the start: a sparse Cholesky factorization of
  /// millions of variables (a target refined far below the quads) takes
  /// gigabytes and minutes.
  int max_variables = 400000;
};

class SeamlessParametrization {
public:
  /// @throw std::runtime_error if a patch's start map folds, or if two patches
  /// meeting at a layout edge give its side different lengths.
  SeamlessParametrization(const PatchMesh& patch_mesh, std::vector<RectanglePatch> patches,
                          const SeamlessSettings& settings = {});
  SeamlessParametrization(PatchMesh&&, std::vector<RectanglePatch>, const SeamlessSettings& = {}) = delete;

  /// The surface point at `uv` of patch `patch`'s chart (its rectangle; points
  /// past a side are found in the neighbouring chart). nullopt if no triangle
  /// holds it (outside a disk layout). `hint`: a triangle to start the walk
  /// from, set to the one found.
  std::optional<SurfacePoint> lift(int patch, const Eigen::Vector2d& uv, int* hint = nullptr) const;

  const DistortionProblem& problem() const { return problem_; }
  /// Whether the distortion was minimized (see SeamlessSettings::max_variables).
  bool optimized() const { return optimized_; }
  /// Patches whose start map needed uniform weights (the mean-value map folded).
  int uniform_weight_patches() const { return uniform_weight_patches_; }
  const std::vector<Eigen::Vector2d>& variables() const { return x_; }
  /// Energy at the start and after every iteration (see DistortionResult).
  const std::vector<double>& energy() const { return energy_; }
  /// Patch (index into the patches given) of each problem triangle.
  const std::vector<int>& triangle_patch() const { return triangle_patch_; }
  /// Mesh face (of the patch mesh) of each problem triangle; its corners
  /// are that face's vertices in order.
  const std::vector<int>& triangle_faces() const { return triangle_face_; }
  /// Per problem triangle, its patch's uv of its corners.
  std::array<Eigen::Vector2d, 3> triangle_uv(int triangle) const;

private:
  /// A rigid motion of the plane: p -> R^turns p + offset.
  struct Motion {
    int turns = 0;
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
    Motion after(const Motion& first) const;  ///< this o first
  };
  const PatchMesh* patch_mesh_;
  std::vector<RectanglePatch> patches_;
  DistortionProblem problem_;
  std::vector<Eigen::Vector2d> x_;
  std::vector<double> energy_;
  int uniform_weight_patches_ = 0;
  bool optimized_ = false;
  std::vector<int> triangle_patch_;
  std::vector<int> triangle_face_;  ///< mesh face of each problem triangle
  /// Per triangle and corner k: the triangle across the edge opposite k (-1:
  /// none), and the motion from this triangle's chart into that one's.
  std::vector<std::array<int, 3>> neighbours_;
  std::vector<std::array<Motion, 3>> crossing_;
  std::vector<int> first_triangle_;  ///< per patch
  SurfacePoint surface_point(int triangle, const Eigen::Vector3d& barycentric) const;
  Eigen::Vector3d barycentric(int triangle, const Eigen::Vector2d& uv) const;
};

}  // namespace quad
