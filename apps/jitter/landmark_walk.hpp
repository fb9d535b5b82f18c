#pragma once
// Seeded random walks of landmarks over the target's edges, for the
// robustness experiment of the paper's Sec. 5.2 (Fig. 13): every landmark
// travels along mesh edges in K steps, and the embedding is recomputed after
// each step.
#include <cstdint>
#include <vector>

namespace embed {
class RefinableMesh;
}

namespace jitter {

struct LandmarkWalkOptions {
  std::uint64_t seed = 1;
  /// K: steps after the start (the result has K + 1 entries).
  int steps = 10;
  /// Edges each landmark walks per step (used when step_length <= 0).
  int hops_per_step = 2;
  /// When > 0: each landmark walks edges in a step until it has travelled at
  /// least this far in that step (the last edge may overshoot).
  double step_length = 0;
};

/// Where the landmarks are after one step.
struct LandmarkWalkStep {
  std::vector<int> landmarks;  ///< target vertex per layout vertex; distinct, interior
  /// Per landmark: total length of the mesh edges walked since the start.
  std::vector<double> travel;
  /// Per landmark: the vertices entered during this step, in order (empty at
  /// step 0, or for a landmark that had no free neighbour).
  std::vector<std::vector<int>> hops;
  double mean_travel() const;
  /// Per landmark: edge length walked in this step (travel minus the previous step's).
  std::vector<double> step_travel(const LandmarkWalkStep& previous) const;
};

struct LandmarkWalkResult {
  std::vector<LandmarkWalkStep> steps;  ///< steps[0] = the start; K + 1 entries
};

/// Walks the landmarks: in each round every landmark still walking in this
/// step moves, in layout-vertex order, to a neighbour chosen uniformly among
/// the free ones (not another landmark, not on the boundary), never straight
/// back to the vertex it came from unless that is the only free neighbour
/// (a non-backtracking walk gets farther for the same travel). A landmark
/// with no free neighbour waits.
///
/// Reproducible across platforms for a seed: std::mt19937_64's output is
/// fixed by the standard, and the choice among n neighbours is our own
/// rejection sampling, not a std:: distribution (whose algorithm is left to
/// the library implementation).
///
/// @pre `landmarks` are distinct interior vertices of `target`
/// @throw std::invalid_argument for steps < 1, or neither hops_per_step >= 1 nor step_length > 0
LandmarkWalkResult walk_landmarks(const embed::RefinableMesh& target, const std::vector<int>& landmarks,
                                  const LandmarkWalkOptions& options = {});

/// A uniformly distributed integer in [0, n), n >= 1, from `next()` values
/// uniform on all 64-bit integers: rejection of the top remainder so that
/// every residue is equally likely.
template <class Generator>
std::uint64_t uniform_index(Generator& next, std::uint64_t n) {
  constexpr std::uint64_t kMax = ~std::uint64_t{0};
  const std::uint64_t limit = kMax - kMax % n;  // a multiple of n
  std::uint64_t x;
  do x = next();
  while (x >= limit);
  return x % n;
}

}  // namespace jitter
