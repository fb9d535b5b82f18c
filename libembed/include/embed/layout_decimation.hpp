#pragma once
// Layout templates (paper Sec. 5.2): a triangle mesh decimated by halfedge
// collapses until only its landmark vertices remain. The coarse connectivity
// that is left is a layout whose vertex i is landmark i, with the mesh's
// genus and orientation.
#include "embed/mesh_validation.hpp"
#include "embed/polygon_soup.hpp"

#include <string>
#include <vector>

namespace embed {

struct LayoutDecimationResult {
  /// Vertex i at the position of target vertex landmarks[i]; triangles
  /// oriented like the mesh.
  PolygonSoup layout;
  SurfaceTopology topology;  ///< of the layout; equals the mesh's Euler characteristic and boundary loops
  int collapses = 0;
  /// Collapses made without the orientation test, when no checked one was left.
  int unoriented_collapses = 0;
  int flips = 0;  ///< edge flips that unblocked such collapses
  int delaunay_flips = 0;  ///< edge flips afterwards, towards the landmarks' Delaunay triangulation
  /// Layout triangles facing against the surface normals at their corners.
  int opposed_triangles = 0;
};

/// check_surface plus triangles only: what decimate_to_landmarks accepts.
/// @throw InputError naming the file and face
SurfaceTopology check_decimation_input(const PolygonSoup& mesh);

/// Collapses every non-landmark vertex into a neighbour, farthest (along
/// mesh edges) from the landmarks first, each into the neighbour nearest to
/// the same landmark when allowed. Every collapse keeps the mesh a manifold
/// simplicial complex (OpenMesh's link-condition test) and, while any such
/// collapse is left, leaves every changed triangle facing the way the
/// surface does at its corners. When only unoriented collapses are left
/// they are made (preferring oriented ones, with edge flips where the link
/// condition blocks) and counted. The result is checked again as a surface
/// before it is returned.
/// @param mesh       a mesh that passes check_decimation_input
/// @param landmarks  distinct interior vertices of `mesh`
/// @throw InputError naming `mesh.source` when the landmarks are too few
///        for the genus or the decimation gets stuck (what remains is named).
LayoutDecimationResult decimate_to_landmarks(const PolygonSoup& mesh, const std::vector<int>& landmarks);

}  // namespace embed
