#pragma once
// Injective maps of the patches of a complete embedding onto convex
// polygons (Tutte / Floater): boundary fixed by arc length along each layout
// edge, interior by mean-value weights, certified with exact orientation
// predicates. Used for quad resampling and for inter-surface maps.
#include "quad/tutte_map.hpp"
#include "embed/path_network.hpp"

#include <Eigen/Core>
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


}  // namespace quad
