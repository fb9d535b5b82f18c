#pragma once
// embed-bench's modes: each runs the cases and prints one table row per run.
#include "suite.hpp"

#include "embed/branch_and_bound.hpp"

#include <string>
#include <vector>

namespace bench {

/// greedy: every greedy order on every case (cost, time, search work).
void run_greedy(const std::vector<Case>& cases, const std::vector<std::string>& algo_names);
/// bnb: greedy costs, B&B cost, bounds, gap, times, nodes.
void run_bnb(const std::vector<Case>& cases, const embed::BranchAndBoundSettings& settings);
/// quad: embedding, smoothing, quad mesh and its quality, with and without smoothing.
void run_quad(const std::vector<Case>& cases, const std::string& algo_name, double time_limit_s);
/// map: model pairs with a common layout (map_pairs), their
/// cross-parameterization, flips and conformal distortion both ways; a pair
/// whose files are missing gets a "skipped" line. `time_limit_s`: bnb's, per model.
void run_map(const std::string& data, const std::string& filter, const std::string& algo_name, double time_limit_s);
/// ablation: B&B with each feature switched off in turn (paper Fig. 12);
/// `plot`, if given, gets the share of cases finished over time.
void run_ablation(const std::vector<Case>& cases, embed::BranchAndBoundSettings base, const std::string& plot);

}  // namespace bench
