#include "jitter/cost_jumps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace jitter {

double motion_bound(const std::vector<int>& degrees, const std::vector<double>& step_travel) {
  if (degrees.size() != step_travel.size())
    throw std::invalid_argument("motion_bound: one degree and one distance per landmark expected");
  double bound = 0;
  for (size_t l = 0; l < degrees.size(); ++l) bound += degrees[l] * step_travel[l];
  return bound;
}

JumpAnalysis find_jumps(const std::vector<std::optional<double>>& costs, const std::vector<double>& motion_bounds,
                        const JumpCriterion& criterion) {
  if (costs.empty() || motion_bounds.size() + 1 != costs.size())
    throw std::invalid_argument("find_jumps: expected one motion bound per step after the first");
  JumpAnalysis a;
  for (size_t k = 1; k < costs.size(); ++k) {
    if (!costs[k - 1] || !costs[k]) {
      a.jumps.push_back(std::nullopt);
      a.thresholds.push_back(std::nullopt);
      continue;
    }
    const double threshold = motion_bounds[k - 1] + criterion.relative_slack * std::max(*costs[k - 1], *costs[k]);
    const double change = std::abs(*costs[k] - *costs[k - 1]);
    const bool jump = change > threshold;
    if (threshold > 0) a.max_change_ratio = std::max(a.max_change_ratio, change / threshold);
    else if (change > 0) a.max_change_ratio = std::numeric_limits<double>::infinity();
    a.jumps.push_back(jump);
    a.thresholds.push_back(threshold);
    a.jump_count += jump;
    ++a.judged_steps;
  }
  return a;
}

}  // namespace jitter
