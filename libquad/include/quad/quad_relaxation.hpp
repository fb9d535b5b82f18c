#pragma once
// A last, local clean-up of a quad mesh on its target: vertices near poor
// quads move towards the mean of their neighbours, in the tangent plane,
// and are projected back onto the surface. A move is kept only if it makes
// no quad around the vertex worse than the worst one was and inverts none
// that was not, so the mesh's worst quad never gets worse.
#include "quad/quad_mesh.hpp"

#include "embed/refinable_mesh.hpp"

#include <vector>

namespace quad {

struct RelaxationOptions {
  int rounds = 50;
  /// Quads with a scaled Jacobian below this, and every vertex within
  /// `rings` edges of them, take part.
  double poor_quality = 0.5;
  /// Corners with a scaled Jacobian below this are penalized (squared shortfall).
  double target_quality = 0.8;
  int rings = 2;
};

/// Relaxes `mesh` on the surface made of `surface`'s faces whose entry in
/// `face_in_surface` is nonzero. Points marked in `pinned` (layout nodes,
/// the boundary of a disk layout) do not move.
RelaxationResult relax_quads(QuadMesh& mesh, const embed::RefinableMesh& surface, const std::vector<char>& face_in_surface,
                             const std::vector<char>& pinned, const RelaxationOptions& options = {});

}  // namespace quad
