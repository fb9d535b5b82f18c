#pragma once
// Path smoothing after Praun et al. 2001: each layout edge is re-traced as
// the straight line between its landmarks in a harmonic (mean-value Tutte)
// map of its two adjacent patches onto the unit disk. The new path stays
// inside the union of those two patches, a disk, so it is homotopic to the
// old one and crosses no other path; the cyclic order at both landmarks is
// kept. Shortest paths hug each other and leave landmarks at small angles;
// smoothed paths run through the middle of their patches, which is what a
// quad mesh on the layout needs. The mesh is cut along the new paths
// (edges split where the line crosses them), so paths stay chains of edges.
#include "embed/path_network.hpp"

#include <vector>

namespace quad {

struct SmoothingOptions {
  /// Passes over all layout edges.
  int rounds = 3;
};

struct SmoothingResult {
  double length_before = 0;
  double length_after = 0;
  std::vector<double> length_after_round;
  int retraced = 0;  ///< edge re-tracings done (over all rounds)
  /// Re-tracings not done: boundary edges of a disk layout, edges whose two
  /// patches do not form a disk, or whose map folded; those keep their path.
  int kept = 0;
  double seconds = 0;
};

/// @pre network.is_complete() and its patches valid.
SmoothingResult smooth_paths(embed::PathNetwork& network, const SmoothingOptions& options = {});

}  // namespace quad
