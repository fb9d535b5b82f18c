#pragma once
// Injective maps of the patches of a complete embedding onto convex
// polygons (Tutte / Floater): boundary fixed by arc length along each layout
// edge, interior by mean-value weights, certified with exact orientation
// predicates. Used for quad resampling and for inter-surface maps.
#include "embed/embedding.hpp"
#include "embed/patches.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace quad {

/// The refined target of a complete embedding, further refined so that
/// every patch can be mapped injectively: no edge inside a patch joins two
/// of its boundary vertices (Floater's condition for convex boundaries).
/// Splits are at edge midpoints, so the surface does not change.
struct PatchMesh {
  embed::RefinableMesh mesh;
  std::vector<int> face_patch;  ///< layout face per mesh face, -1 = outside a disk layout
  /// Per layout face: its boundary as mesh vertices, counter-clockwise, and
  /// where in that loop each corner is (corner k = start of the face's k-th
  /// halfedge in OpenMesh order).
  std::vector<std::vector<int>> boundary;
  std::vector<std::vector<int>> corner_index;
  std::vector<std::vector<int>> faces;  ///< mesh faces per layout face
  int dividing_edges_split = 0;
};

/// @pre embedding.is_complete() and check_patches(embedding, patches) is empty.
PatchMesh make_patch_mesh(const embed::Embedding& embedding, const embed::Patches& patches);

/// The corners of the regular n-gon domain used for a face of degree n:
/// unit circumradius, counter-clockwise, corner 0 at angle 0.
std::vector<Eigen::Vector2d> regular_polygon(int n);

/// A point of the target: mesh face, barycentric coordinates, position and
/// the face's unit normal.
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

enum class Weights { MeanValue, Uniform };

/// One patch mapped onto a convex polygon.
class PatchParametrization {
public:
  /// Maps patch `layout_face` of `patch_mesh` onto the polygon `corners`
  /// (counter-clockwise, one per corner of the face), mean-value weights
  /// first and uniform weights if those fold (float round-off on needle
  /// triangles). @throw std::runtime_error if both fold.
  PatchParametrization(const PatchMesh& patch_mesh, int layout_face, std::vector<Eigen::Vector2d> corners);

  int layout_face() const { return layout_face_; }
  Weights weights() const { return weights_; }
  const std::vector<Eigen::Vector2d>& corners() const { return corners_; }
  int num_triangles() const { return static_cast<int>(triangles_.size()); }
  /// Local vertex -> mesh vertex, and the domain position of each local vertex.
  const std::vector<int>& vertices() const { return vertices_; }
  const std::vector<Eigen::Vector2d>& uv() const { return uv_; }
  /// Local vertex triangles (counter-clockwise in the domain) and their mesh faces.
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  const std::vector<int>& triangle_faces() const { return triangle_faces_; }

  /// The surface point whose image is `uv`; nullopt outside the polygon
  /// (beyond a relative tolerance of 1e-9).
  std::optional<SurfacePoint> lift(const Eigen::Vector2d& uv) const;
  /// Triangles not strictly counter-clockwise under exact predicates (0 once constructed).
  int count_folded() const;

private:
  bool solve(Weights weights);
  const PatchMesh* patch_mesh_;
  int layout_face_;
  Weights weights_ = Weights::MeanValue;
  std::vector<Eigen::Vector2d> corners_;
  std::vector<int> vertices_;
  std::vector<Eigen::Vector2d> uv_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<int> triangle_faces_;
  int num_boundary_ = 0;  // local vertices [0, num_boundary_) are the boundary loop
  // Point location: uniform grid over the domain's bounding box.
  Eigen::Vector2d grid_min_, grid_cell_;
  int grid_n_ = 0;
  std::vector<std::vector<int>> grid_;
  void build_grid();
};

}  // namespace quad
