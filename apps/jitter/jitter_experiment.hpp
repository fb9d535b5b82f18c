#pragma once
// The robustness experiment of the paper's Sec. 5.2 (Fig. 13): landmarks
// walk over the target in K steps; at every step each algorithm embeds the
// layout afresh, and each algorithm's cost sequence is checked for jumps
// (jitter/cost_jumps.hpp).
#include "jitter/cost_jumps.hpp"
#include "jitter/landmark_walk.hpp"
#include "embed/layout.hpp"
#include "embed/run.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace jitter {

/// One algorithm's embedding at one step.
struct JitterRun {
  embed::Algorithm algorithm = embed::Algorithm::BranchAndBound;
  bool complete = false;
  double cost = 0;  ///< total path length (of what was embedded, when incomplete)
  double seconds = 0;
  /// Branch-and-bound only.
  std::optional<double> lower_bound;
  bool proven = false;
};

struct JitterProgress {
  int step = 0;   ///< 0 = the original landmarks
  int steps = 0;  ///< K
  const JitterRun* run = nullptr;
};

struct JitterOptions {
  LandmarkWalkOptions walk;
  /// Settings of every run; `algorithm` is replaced by each of `algorithms`.
  embed::EmbedSettings settings;
  std::vector<embed::Algorithm> algorithms = {embed::Algorithm::Praun, embed::Algorithm::Kraevoy,
                                              embed::Algorithm::Schreiner, embed::Algorithm::ShortestFirst,
                                              embed::Algorithm::BranchAndBound};
  JumpCriterion criterion;
  /// Called after each run, from the calling thread.
  std::function<void(const JitterProgress&)> progress;
};

struct JitterStep {
  std::vector<int> landmarks;
  std::vector<double> travel;  ///< per landmark, cumulative, along mesh edges
  double mean_travel = 0;
  /// motion_bound() of the move from the previous step (0 at step 0).
  double motion_bound = 0;
  std::vector<JitterRun> runs;  ///< in the order of JitterOptions::algorithms
};

struct JitterResult {
  std::vector<JitterStep> steps;  ///< K + 1
  /// Per algorithm, in the order of JitterOptions::algorithms.
  std::vector<JumpAnalysis> jumps;
  double seconds = 0;
};

/// @pre `landmarks` are distinct interior vertices of `target`, and `layout`
///      is oriented as it should be embedded (as load_problem leaves it)
/// @throw std::invalid_argument for bad walk options
JitterResult run_jitter_experiment(const embed::LayoutMesh& layout, const embed::RefinableMesh& target,
                                   const std::vector<int>& landmarks, const JitterOptions& options = {});

}  // namespace jitter
