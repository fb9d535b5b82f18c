#pragma once
// Greedy insertion orders (Sec. 5, "Greedy Ordering Heuristics"), adapted
// to a fixed layout as in the paper:
//  - ShortestFirst: always insert the shortest candidate path.
//  - Praun 2001: swirl detection, a metric that pushes paths away from
//    foreign landmarks, spanning tree before cycle-closing edges.
//  - Kraevoy 2003: shortest candidate whose insertion blocks no other edge.
//  - Schreiner 2004: swirl detection, spanning tree, edges between
//    "extremal" landmarks (large mean geodesic distance to the others) first.
#include "embed/embedding.hpp"

#include <limits>
#include <string>
#include <vector>

namespace embed {

enum class GreedyAlgorithm { ShortestFirst, Praun, Kraevoy, Schreiner };

/// "greedy", "praun", "kraevoy", "schreiner".
std::string to_string(GreedyAlgorithm algorithm);

struct GreedyOptions {
  GreedyAlgorithm algorithm = GreedyAlgorithm::ShortestFirst;
  /// Praun: radius of the landmark repulsion, relative to the median
  /// straight-line length of the layout edges.
  double repulsion_radius = 0.25;
  /// Praun: step length factor right at a foreign landmark is 1 + strength.
  double repulsion_strength = 1.0;
  /// Stop (incomplete) once this much time has passed.
  double time_limit_s = std::numeric_limits<double>::infinity();
};

struct GreedyResult {
  /// Every layout edge embedded and every patch a disk bounded by its layout edges.
  bool complete = false;
  /// All edges embedded, but the target boundary ended up inside a layout
  /// face (disk layouts only); then complete is false.
  bool invalid_patches = false;
  double cost = 0;                 ///< total path length of what was embedded
  std::vector<int> sequence;       ///< layout edges in insertion order
  std::vector<int> missing_edges;  ///< layout edges left unembedded
  bool timed_out = false;
  double seconds = 0;
  long long settled_nodes = 0;     ///< A* work
};

/// Runs the greedy order on `embedding`, which must have no embedded edge;
/// on return it holds the result.
GreedyResult embed_greedy(Embedding& embedding, const GreedyOptions& options = {});

}  // namespace embed
