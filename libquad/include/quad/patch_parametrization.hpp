#pragma once
// Injective maps of the patches of a complete embedding onto convex
// polygons (Tutte / Floater): boundary fixed by arc length along each layout
// edge, interior by mean-value weights, certified with exact orientation
// predicates. Used for quad resampling and for inter-surface maps.
#include "quad/tutte_map.hpp"
#include "embed/path_network.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace quad {

/// The refined target of a complete path network, further refined so that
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

/// @pre network.is_complete() and its patches valid.
PatchMesh make_patch_mesh(const embed::PathNetwork& network);

/// Positions of a patch's boundary loop on a convex polygon: corner k of
/// `polygon` at loop position `corner_at[k]` (cyclically increasing), the
/// loop vertices of each side between them spaced by arc length.
std::vector<Eigen::Vector2d> place_on_polygon(const embed::RefinableMesh& mesh, const std::vector<int>& loop,
                                              const std::vector<int>& corner_at,
                                              const std::vector<Eigen::Vector2d>& polygon);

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

/// One patch mapped onto a convex polygon, with point location.
class PatchParametrization {
public:
  /// Maps patch `layout_face` of `patch_mesh` onto the polygon `corners`
  /// (counter-clockwise, one per corner of the face), each side's vertices
  /// spaced by arc length. @throw std::runtime_error if the map folds even
  /// with uniform weights.
  PatchParametrization(const PatchMesh& patch_mesh, int layout_face, std::vector<Eigen::Vector2d> corners);
  /// It keeps a pointer to the patch mesh: a temporary would dangle.
  PatchParametrization(PatchMesh&&, int, std::vector<Eigen::Vector2d>) = delete;

  int layout_face() const { return layout_face_; }
  const std::vector<Eigen::Vector2d>& corners() const { return corners_; }
  const DiskMap& map() const { return map_; }

  /// The surface point whose image is `uv`; nullopt outside the polygon
  /// (beyond a round-off tolerance). Found by walking across the domain
  /// triangles from triangle `*hint` (0 if null), which is then set to the
  /// triangle found: queries close to the previous one take a few steps.
  std::optional<SurfacePoint> lift(const Eigen::Vector2d& uv, int* hint = nullptr) const;

private:
  const PatchMesh* patch_mesh_;
  int layout_face_;
  std::vector<Eigen::Vector2d> corners_;
  DiskMap map_;
  // Per triangle, the triangle across the edge opposite each corner (-1 on
  // the boundary), for walking. A walk is not disturbed by the long slivers
  // of strongly compressed maps, which ruin grids and bounding-box trees.
  std::vector<std::array<int, 3>> neighbours_;
  std::optional<SurfacePoint> lift_by_scan(const Eigen::Vector2d& uv) const;
  SurfacePoint surface_point(int triangle, const Eigen::Vector3d& barycentric) const;
  Eigen::Vector3d barycentric(int triangle, const Eigen::Vector2d& uv) const;
};

}  // namespace quad
