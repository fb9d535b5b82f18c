#pragma once
// A layout with faces other than quads, made into a quad layout on the
// surface: every face is split into quads around a centre point (corner,
// side midpoint, centre, previous side midpoint), as one Catmull-Clark step
// would. The new layout edges are cut into the mesh: a side's midpoint
// splits its path at half its length, and a spoke is the straight line from
// the centre to a side midpoint in the face's mean-value Tutte map onto a
// regular polygon. The result is a pure quad layout with its path network,
// parametrized seamlessly like any other (seamless_parametrization.hpp).
//
// Sides are chains between corners, as in quad_mesh.hpp: vertices of valence
// 2 are not corners and keep their place on their side.
#include "embed/layout.hpp"
#include "embed/path_network.hpp"

#include <memory>
#include <vector>

namespace quad {

struct RefinedLayout {
  /// Vertices: the input layout's V, then the midpoint of side chain c at
  /// V + c, then the centre of face f at V + C + f. Faces: the quads of
  /// input face 0 (one per corner, in the face's order), then of face 1, ...
  std::unique_ptr<embed::LayoutMesh> layout;
  embed::PathNetwork network;  ///< on *layout
  std::vector<int> input_face;  ///< per refined face
  int num_chains = 0;
};

/// @pre network.is_complete(), patches valid.
/// @throw std::runtime_error naming the layout face if its map folds or a
/// spoke cannot be cut into the mesh.
RefinedLayout refine_to_quads(const embed::PathNetwork& network);

}  // namespace quad
