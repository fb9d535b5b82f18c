#pragma once
// Tutte / Floater maps of a triangulated disk into the plane: the boundary
// loop is pinned to given positions on a convex polygon, every interior
// vertex is a convex combination of its neighbours (mean-value weights,
// positive on any mesh, so the map is injective by Floater's theorem when no
// interior edge joins two vertices of one straight side). Injectivity is
// certified with exact orientation predicates, not assumed.
#include "embed/refinable_mesh.hpp"

#include <Eigen/Core>
#include <array>
#include <vector>

namespace quad {

enum class DiskMapWeights { MeanValue, Uniform };

struct DiskMap {
  std::vector<int> vertices;  ///< local vertex -> mesh vertex; the boundary loop comes first
  int num_boundary = 0;
  std::vector<Eigen::Vector2d> uv;             ///< per local vertex
  std::vector<std::array<int, 3>> triangles;  ///< local vertices, counter-clockwise for a valid map
  std::vector<int> triangle_faces;            ///< mesh face of each triangle
  DiskMapWeights weights = DiskMapWeights::MeanValue;
  /// Triangles not strictly counter-clockwise under exact predicates; 0 for
  /// an injective map.
  int folded = 0;
};

/// Maps the mesh faces `faces` (a disk) with boundary `loop` (mesh vertices,
/// counter-clockwise around the disk) pinned at `loop_uv`. Tries mean-value
/// weights, then uniform weights if those fold (round-off on needles); the
/// result reports which was used and how many triangles still fold.
DiskMap map_disk(const embed::RefinableMesh& mesh, const std::vector<int>& faces, const std::vector<int>& loop,
                 const std::vector<Eigen::Vector2d>& loop_uv);

/// Triangles of `map` that are not strictly counter-clockwise (exact predicates).
int count_folded(const DiskMap& map);

}  // namespace quad
