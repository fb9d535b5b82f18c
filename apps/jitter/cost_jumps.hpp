#pragma once
// Discontinuous changes of embedding cost under landmark motion (paper
// Sec. 5.2, Fig. 13): when landmarks move a little and the paths keep their
// homotopy class, the cost may only change a little; a larger change means
// some path switched class.
//
// The bound: a shortest path between landmarks a and b in a fixed homotopy
// class changes its length by at most d_a + d_b when a moves by (geodesic)
// distance d_a and b by d_b (triangle inequality, with the moving endpoint's
// trajectory appended to or cut off the path). Summed over the layout edges,
//   |cost_k - cost_{k-1}| <= sum_l deg(l) d_l,
// deg(l) the valence of layout vertex l. The walk's edge length in the step
// bounds d_l from above. Edge paths on a mesh obey this only approximately
// (their length depends on how the path meets the triangulation, and the
// searches return costs within a gap of the optimum), so a relative slack is
// added: a step is a jump when
//   |cost_k - cost_{k-1}| > sum_l deg(l) d_l + slack * max(cost_{k-1}, cost_k).
#include <optional>
#include <vector>

namespace jitter {

struct JumpCriterion {
  /// Relative slack: 1% for the branch-and-bound gap (its costs lie within
  /// 1% of the optimum by default) plus 1% for the discretisation.
  double relative_slack = 0.02;
};

/// sum_l deg(l) d_l: how much landmark motion alone may change the cost.
/// @param degrees valence of each layout vertex
/// @param step_travel distance each landmark moved in the step (an upper bound of its geodesic distance)
double motion_bound(const std::vector<int>& degrees, const std::vector<double>& step_travel);

struct JumpAnalysis {
  /// Per step k >= 1 (index k - 1): whether cost jumped from step k - 1 to k;
  /// nullopt when either cost is missing (an incomplete embedding).
  std::vector<std::optional<bool>> jumps;
  /// Per step k >= 1 (index k - 1): the largest |change| that is not a jump
  /// (nullopt with the jump flag).
  std::vector<std::optional<double>> thresholds;
  int jump_count = 0;
  int judged_steps = 0;  ///< steps where both costs were there
  /// Largest |change| / threshold over the judged steps (> 1 iff a jump):
  /// how close the method came to a jump, or how far past it went.
  double max_change_ratio = 0;
};

/// @param costs per step (K + 1 entries), nullopt for no complete embedding
/// @param motion_bounds per step k >= 1 (K entries): motion_bound() of that step
/// @throw std::invalid_argument when motion_bounds.size() + 1 != costs.size()
JumpAnalysis find_jumps(const std::vector<std::optional<double>>& costs, const std::vector<double>& motion_bounds,
                        const JumpCriterion& criterion = {});

}  // namespace jitter
