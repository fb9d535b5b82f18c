#pragma once
// A layout with faces other than quads, made into a quad layout on the
// surface: every face marked for splitting becomes quads around a centre
// point (corner, side split point, centre, previous side's split point), as
// one Catmull-Clark step would; the other faces (quads) stay whole, with the
// split points their split neighbours put on their sides as points of a
// side, not corners (T-junctions of the layout, regular vertices of the quad
// mesh). The new layout edges are cut into the mesh: a split point cuts its
// path at the given arc fraction, and a spoke is the straight line from the
// centre to a split point in the face's mean-value Tutte map onto a
// regular polygon. The result is a quad layout with its path network,
// parametrized seamlessly like any other (seamless_parametrization.hpp).
//
// Sides are chains between corners, as in quad_mesh.hpp: vertices of valence
// 2 are not corners and keep their place on their side.
#include "embed/layout.hpp"
#include "embed/path_network.hpp"

#include <array>
#include <memory>
#include <vector>

namespace quad {

struct RefinedLayout {
  /// Vertices: the input layout's V, then the split points (in chain
  /// order), then the centres (in face order). Faces: per input face in
  /// order, the face itself or its quads (one per corner, in its order).
  std::unique_ptr<embed::LayoutMesh> layout;
  embed::PathNetwork network;  ///< on *layout
  std::vector<int> input_face;  ///< per refined face
  std::vector<std::array<int, 4>> corners;  ///< per refined face, its corners in the face's order
  std::vector<int> split_point;  ///< per input side chain: its split point's vertex, -1 if none
  std::vector<int> centre;       ///< per input face: its centre's vertex, -1 if not split
  /// Per refined layout edge: the piece of the input's sides or spokes it
  /// lies on (detail::PieceIds in src/side_chains.hpp).
  std::vector<int> edge_piece;
};

/// Splits the faces marked in `split_face` (per input face; the others must
/// be quads) and the side chains with chain_fraction in (0, 1) (per input
/// chain: the split point's arc fraction from the chain's start; every side
/// of a split face must have one).
/// @pre network.is_complete(), patches valid.
/// @throw std::runtime_error naming the layout face if its map folds or a
/// spoke cannot be cut into the mesh.
RefinedLayout refine_to_quads(const embed::PathNetwork& network, const std::vector<char>& split_face,
                              const std::vector<double>& chain_fraction);

}  // namespace quad
