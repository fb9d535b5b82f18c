#include "jitter/cost_jumps.hpp"
#include "jitter/jitter_experiment.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace embed;
using namespace jitter;

TEST_CASE("motion_bound: valence-weighted travel", "[jitter]") {
  REQUIRE(motion_bound({3, 4, 5}, {0.5, 0.0, 0.25}) == Approx(3 * 0.5 + 5 * 0.25));
  REQUIRE_THROWS_AS(motion_bound({3, 4}, {0.5}), std::invalid_argument);
}

TEST_CASE("find_jumps: changes beyond motion plus slack, in either direction", "[jitter]") {
  JumpCriterion criterion;
  criterion.relative_slack = 0.02;
  // Step 1: |0.5| <= 0.9 + 0.02 * 10.5. Step 2: |1.5| > 0.9 + 0.02 * 12.
  // Steps 3 and 4 touch an incomplete run. Step 5: a drop of 3 > 0.5 + 0.02 * 11.
  // Step 6: a small change with no motion stays within the slack alone.
  const std::vector<std::optional<double>> costs = {10.0, 10.5, 12.0, std::nullopt, 11.0, 8.0, 8.1};
  const std::vector<double> motion = {0.9, 0.9, 0.9, 0.9, 0.5, 0.0};
  const JumpAnalysis a = find_jumps(costs, motion, criterion);
  REQUIRE(a.jumps.size() == 6);
  REQUIRE(a.jumps[0] == false);
  REQUIRE(a.jumps[1] == true);
  REQUIRE_FALSE(a.jumps[2].has_value());
  REQUIRE_FALSE(a.jumps[3].has_value());
  REQUIRE(a.jumps[4] == true);
  REQUIRE(a.jumps[5] == false);
  REQUIRE(a.jump_count == 2);
  REQUIRE(a.judged_steps == 4);
  REQUIRE(*a.thresholds[1] == Approx(0.9 + 0.02 * 12.0));
  REQUIRE(*a.thresholds[4] == Approx(0.5 + 0.02 * 11.0));
  REQUIRE(a.max_change_ratio == Approx(3.0 / (0.5 + 0.02 * 11.0)));
}

TEST_CASE("find_jumps: a change equal to the threshold is no jump", "[jitter]") {
  JumpCriterion criterion;
  criterion.relative_slack = 0;
  REQUIRE(find_jumps({1.0, 1.5}, {0.5}, criterion).jump_count == 0);
  REQUIRE(find_jumps({1.0, 1.5}, {0.25}, criterion).jump_count == 1);
  REQUIRE_THROWS_AS(find_jumps({1.0, 1.5}, {0.5, 0.5}, criterion), std::invalid_argument);
}

TEST_CASE("run_jitter_experiment: every algorithm at every step, bounds from the walk", "[jitter]") {
  const PolygonSoup sphere = shapes::icosphere(6);
  const RefinableMesh target(sphere);
  const LayoutMesh layout = make_layout_mesh(shapes::cube_layout());
  const auto landmarks = shapes::random_vertices(8, target.num_vertices(), 2);
  REQUIRE(opposed_area_fraction(layout, target, landmarks) < 0.8);  // oriented as given
  JitterOptions options;
  options.walk.steps = 3;
  options.walk.hops_per_step = 1;
  options.settings.branch_and_bound.threads = 1;
  options.settings.branch_and_bound.time_limit_s = 10;
  int calls = 0;
  options.progress = [&](const JitterProgress&) { ++calls; };
  const JitterResult r = run_jitter_experiment(layout, target, landmarks, options);
  REQUIRE(r.steps.size() == 4);
  REQUIRE(calls == 4 * 5);
  REQUIRE(r.jumps.size() == 5);
  REQUIRE(r.steps[0].landmarks == landmarks);
  REQUIRE(r.steps[0].motion_bound == 0);
  for (size_t k = 1; k < r.steps.size(); ++k) {
    // Every cube corner has valence 3.
    double moved = 0;
    for (size_t l = 0; l < 8; ++l) moved += r.steps[k].travel[l] - r.steps[k - 1].travel[l];
    REQUIRE(r.steps[k].motion_bound == Approx(3 * moved));
    const JitterRun& bnb = r.steps[k].runs.back();
    REQUIRE(bnb.algorithm == Algorithm::BranchAndBound);
    REQUIRE(bnb.complete);
    REQUIRE(bnb.lower_bound.has_value());
    REQUIRE(*bnb.lower_bound <= bnb.cost + 1e-9);
    // B&B's cost is at most the greedy ones by construction (it starts from
    // them); its lower bound is not: LB <= optimum <= every complete embedding.
    for (const JitterRun& run : r.steps[k].runs)
      if (run.complete) REQUIRE(*bnb.lower_bound <= run.cost + 1e-9);
  }
}
