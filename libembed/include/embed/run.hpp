#pragma once
// One entry point for every embedding algorithm, so that tools offering a
// choice (`embed`, `quadmesh`, ...) run them the same way.
#include "embed/branch_and_bound.hpp"
#include "embed/greedy.hpp"

#include <optional>
#include <string>
#include <vector>

namespace embed {

enum class Algorithm { BranchAndBound, ShortestFirst, Praun, Kraevoy, Schreiner };

/// "bnb", "greedy", "praun", "kraevoy", "schreiner".
std::string to_string(Algorithm algorithm);
/// The algorithm of that name, or nullopt.
std::optional<Algorithm> parse_algorithm(const std::string& name);

struct EmbedSettings {
  Algorithm algorithm = Algorithm::BranchAndBound;
  BranchAndBoundSettings branch_and_bound;  ///< for Algorithm::BranchAndBound
  GreedyOptions greedy;                     ///< for the greedy orders (its algorithm is set from `algorithm`)
};

struct EmbedResult {
  /// Every edge embedded and every patch a disk bounded by its layout edges.
  bool complete = false;
  bool timed_out = false;
  bool interrupted = false;  ///< branch-and-bound stopped by its `stop` flag
  /// Greedy only: all edges embedded but the target boundary inside a layout face.
  bool invalid_patches = false;
  double cost = 0;
  double seconds = 0;
  std::vector<int> missing_edges;  ///< layout edges left unembedded
  std::optional<BranchAndBoundResult> branch_and_bound;
  std::optional<GreedyResult> greedy;
};

/// Runs the chosen algorithm on `embedding` (no edge embedded yet); on
/// return it holds the result.
EmbedResult run_embedding(Embedding& embedding, const EmbedSettings& settings);

/// Why an embedding is not complete, for the error line (empty if it is).
std::string incomplete_reason(const EmbedResult& r);

}  // namespace embed
