#include "embed/branch_and_bound.hpp"
#include "embed/greedy.hpp"
#include "embed/layout.hpp"
#include "embed/patches.hpp"
#include "embed/path_search.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"
#include "invariants.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <numeric>

using namespace embed;
using namespace embed::testing;

namespace {

struct Case {
  RefinableMesh target;
  LayoutMesh layout;
  std::vector<int> landmarks;
};

/// A layout on an icosphere at seeded random landmarks, oriented as load_problem would.
Case random_case(const PolygonSoup& layout_soup, int frequency, std::uint64_t seed) {
  Case c{RefinableMesh(shapes::icosphere(frequency)), make_layout_mesh(layout_soup), {}};
  c.landmarks = shapes::random_vertices(static_cast<int>(layout_soup.points.size()), c.target.num_vertices(), seed);
  if (opposed_area_fraction(c.layout, c.target, c.landmarks) >= 0.8) c.layout = make_layout_mesh(reversed(layout_soup));
  return c;
}

/// Cost of the shortest-path embedding of every insertion order (infinite
/// when an edge is blocked), minimised by brute force.
double exhaustive_optimum(const Case& c) {
  std::vector<int> order(c.layout.n_edges());
  std::iota(order.begin(), order.end(), 0);
  PathSearch search;
  double best = std::numeric_limits<double>::infinity();
  do {
    Embedding e(c.layout, c.target, c.landmarks);
    bool ok = true;
    for (int l_e : order) {
      const auto p = search.shortest_path(e, l_e);
      if (!p) {
        ok = false;
        break;
      }
      e.insert_path(l_e, *p);
    }
    if (ok) best = std::min(best, e.cost());
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

BranchAndBoundResult run(const Case& c, BranchAndBoundSettings s, Embedding* out = nullptr) {
  Embedding e(c.layout, c.target, c.landmarks);
  const auto r = branch_and_bound(e, s);
  if (out) *out = e;
  return r;
}

}  // namespace

TEST_CASE("branch_and_bound: finds the exhaustive optimum over insertion orders", "[bnb]") {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    INFO("seed " << seed);
    const Case c = random_case(shapes::tetrahedron_layout(), 6, seed);
    const double optimum = exhaustive_optimum(c);
    REQUIRE(std::isfinite(optimum));
    BranchAndBoundSettings s;
    s.gap = 0;
    s.threads = 1;
    Embedding e(c.layout, c.target, c.landmarks);
    const auto r = run(c, s, &e);
    REQUIRE(r.complete);
    REQUIRE(r.proven);
    REQUIRE(r.cost == Approx(optimum).epsilon(1e-6));
    REQUIRE(r.lower_bound <= r.cost + 1e-12);
    REQUIRE(e.is_complete());
    REQUIRE(e.cost() == Approx(r.cost).epsilon(1e-12));
    REQUIRE(check_paths(e).empty());
  }
}

TEST_CASE("branch_and_bound: without the greedy start, within the gap of every greedy order", "[bnb]") {
  // The greedy start would make "never worse than greedy" hold by
  // construction; from scratch it holds only if the bounds are right:
  // cost - LB <= gap * cost and LB <= optimum <= any greedy cost.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    const Case c = random_case(shapes::cube_layout(), 8, seed);
    BranchAndBoundSettings s;
    s.threads = 1;
    s.greedy_init = false;
    s.time_limit_s = 60;
    Embedding e(c.layout, c.target, c.landmarks);
    const auto r = run(c, s, &e);
    REQUIRE(r.complete);
    REQUIRE(r.proven);
    REQUIRE(r.greedy_costs.empty());
    for (auto algo : {GreedyAlgorithm::ShortestFirst, GreedyAlgorithm::Praun, GreedyAlgorithm::Kraevoy,
                      GreedyAlgorithm::Schreiner}) {
      Embedding g(c.layout, c.target, c.landmarks);
      const auto gr = embed_greedy(g, {algo});
      if (gr.complete) REQUIRE((1 - s.gap) * r.cost <= gr.cost + 1e-12);
    }
    REQUIRE(r.lower_bound <= r.cost + 1e-12);
    REQUIRE(r.gap == Approx((r.cost - r.lower_bound) / r.cost).margin(1e-12));
    double last_lb = 0, last_ub = std::numeric_limits<double>::infinity();
    for (const auto& ev : r.events) {
      REQUIRE(ev.lower_bound >= last_lb - 1e-12);
      REQUIRE(ev.upper_bound <= last_ub);
      REQUIRE(ev.lower_bound <= ev.upper_bound + 1e-12);
      last_lb = ev.lower_bound;
      last_ub = ev.upper_bound;
    }
    // The returned embedding is the reported one and satisfies every
    // invariant: valid paths, and every patch a disk bounded by its layout face.
    REQUIRE(e.cost() == Approx(r.cost).epsilon(1e-12));
    REQUIRE(check_paths(e).empty());
    REQUIRE(check_patches(e, compute_patches(e)).empty());
  }
}

TEST_CASE("branch_and_bound: every lower bound is below the exhaustive optimum, also when stopped early", "[bnb]") {
  int searched = 0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    INFO("seed " << seed);
    const Case c = random_case(shapes::tetrahedron_layout(), 6, seed);
    const double optimum = exhaustive_optimum(c);
    REQUIRE(std::isfinite(optimum));
    BranchAndBoundSettings s;
    s.gap = 0;
    s.threads = 1;
    s.greedy_init = false;
    const auto full = run(c, s);
    REQUIRE(full.proven);
    REQUIRE(full.cost == Approx(optimum).epsilon(1e-9));
    for (const auto& ev : full.events) REQUIRE(ev.lower_bound <= optimum * (1 + 1e-12));
    searched += full.nodes > 1;  // a conflict-free root needs no search
    for (long long limit = 1; limit <= std::min<long long>(full.nodes, 30); ++limit) {
      INFO("node limit " << limit);
      s.node_limit = limit;
      const auto r = run(c, s);
      REQUIRE(r.nodes <= limit);
      REQUIRE(r.lower_bound <= optimum * (1 + 1e-12));
      for (const auto& ev : r.events) REQUIRE(ev.lower_bound <= optimum * (1 + 1e-12));
      if (r.complete) REQUIRE(r.cost >= optimum * (1 - 1e-12));
    }
  }
  REQUIRE(searched >= 2);
}

TEST_CASE("branch_and_bound: the stop flag ends the search with the best embedding so far", "[bnb]") {
  const Case c = random_case(shapes::cube_layout(), 16, 1);
  std::atomic<bool> stop{true};
  BranchAndBoundSettings s;
  s.threads = 1;
  s.gap = 0;
  s.stop = &stop;
  SECTION("set before the start: the first complete greedy order, nothing searched") {
    Embedding e(c.layout, c.target, c.landmarks);
    const auto r = run(c, s, &e);
    REQUIRE(r.interrupted);
    REQUIRE_FALSE(r.timed_out);
    REQUIRE(r.complete);
    REQUIRE(r.nodes == 0);
    REQUIRE(r.greedy_costs.size() == 1);
    REQUIRE(r.cost == r.greedy_costs.front().second);
    REQUIRE(r.lower_bound <= r.cost);
    REQUIRE(e.cost() == Approx(r.cost).epsilon(1e-12));
    REQUIRE(check_patches(e, compute_patches(e)).empty());
  }
  SECTION("set while it runs: it stops after the batch under way") {
    stop = false;
    s.progress_interval_s = 0;
    s.progress = [&](const BranchAndBoundProgress& p) {
      if (p.nodes >= 3) stop = true;
    };
    const auto r = run(c, s);
    REQUIRE(r.interrupted);
    REQUIRE(r.nodes == 3);
    REQUIRE(r.complete);
    REQUIRE_FALSE(r.proven);
    REQUIRE(r.lower_bound <= r.cost);
  }
  SECTION("without a greedy start nothing is found, and the result says so") {
    s.greedy_init = false;
    const auto r = run(c, s);
    REQUIRE(r.interrupted);
    REQUIRE_FALSE(r.complete);
    REQUIRE(r.nodes == 0);
  }
}

TEST_CASE("branch_and_bound: resolves a swirl that a greedy order produces", "[bnb]") {
  // Seeded random cube on which Kraevoy's order wraps paths around the
  // sphere (about 50% longer than needed) and shortest-first even blocks.
  const Case c = random_case(shapes::cube_layout(), 8, 3);
  Embedding greedy(c.layout, c.target, c.landmarks);
  const auto g = embed_greedy(greedy, {GreedyAlgorithm::Kraevoy});
  REQUIRE(g.complete);
  BranchAndBoundSettings s;
  s.threads = 1;
  s.time_limit_s = 20;
  Embedding e(c.layout, c.target, c.landmarks);
  const auto r = branch_and_bound(e, s);
  REQUIRE(r.complete);
  REQUIRE(r.cost < 0.8 * g.cost);
  REQUIRE(check_paths(e).empty());
}

TEST_CASE("branch_and_bound: ablation switches reach the same optimum", "[bnb]") {
  const Case c = random_case(shapes::tetrahedron_layout(), 6, 2);
  BranchAndBoundSettings base;
  base.gap = 0;
  base.threads = 1;
  const double reference = run(c, base).cost;
  std::vector<BranchAndBoundSettings> variants(6, base);
  variants[0].greedy_init = false;
  variants[1].hashing = false;
  variants[2].delay_nonconflicting = false;
  variants[3].priority = SearchPriority::LowerBound;
  variants[4].priority = SearchPriority::ConflictsTimesLowerBound;
  variants[5].lower_bound = LowerBoundKind::EmbeddedOnly;
  for (size_t i = 0; i < variants.size(); ++i) {
    INFO("variant " << i);
    const auto r = run(c, variants[i]);
    REQUIRE(r.proven);
    REQUIRE(r.cost == Approx(reference).epsilon(1e-6));
  }
}

TEST_CASE("branch_and_bound: reproducible for a thread count and the same optimum for any", "[bnb]") {
  const Case c = random_case(shapes::cube_layout(), 8, 2);
  BranchAndBoundSettings s;
  s.threads = 2;
  s.time_limit_s = 30;
  Embedding a(c.layout, c.target, c.landmarks), b(c.layout, c.target, c.landmarks);
  const auto ra = branch_and_bound(a, s);
  const auto rb = branch_and_bound(b, s);
  REQUIRE(ra.cost == rb.cost);
  REQUIRE(ra.sequence == rb.sequence);
  REQUIRE(ra.nodes == rb.nodes);
  const Case t = random_case(shapes::tetrahedron_layout(), 6, 4);
  BranchAndBoundSettings exact;
  exact.gap = 0;
  exact.threads = 1;
  const double one = run(t, exact).cost;
  exact.threads = 2;
  REQUIRE(run(t, exact).cost == Approx(one).epsilon(1e-6));
}

TEST_CASE("branch_and_bound: stops at the time limit", "[bnb]") {
  // A cube on a finer sphere whose proof takes far longer than the limit.
  const Case c = random_case(shapes::cube_layout(), 16, 1);
  BranchAndBoundSettings s;
  s.threads = 1;
  s.gap = 0;
  s.time_limit_s = 2.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run(c, s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(r.timed_out);
  REQUIRE(r.complete);  // the greedy incumbent at least
  REQUIRE_FALSE(r.proven);
  REQUIRE(r.lower_bound <= r.cost);
  // A sanity bound only (ctest -j and the sanitizers slow everything);
  // how closely the limit is kept is measured by embed-bench.
  REQUIRE(wall <= 3 * s.time_limit_s);
}

TEST_CASE("branch_and_bound: stops at the node limit, the same way every time", "[bnb]") {
  // The sphere5k case whose proof takes about 2000 states.
  const Case c = random_case(shapes::cube_layout(), 16, 1);
  BranchAndBoundSettings s;
  s.threads = 1;
  s.node_limit = 7;
  const auto a = run(c, s), b = run(c, s);
  REQUIRE(a.timed_out);
  REQUIRE(a.nodes == 7);
  REQUIRE_FALSE(a.proven);
  REQUIRE(a.lower_bound <= a.cost);
  REQUIRE(a.settled_nodes > 0);
  REQUIRE(b.nodes == a.nodes);
  REQUIRE(b.cost == a.cost);
  REQUIRE(b.lower_bound == a.lower_bound);
  REQUIRE(b.settled_nodes == a.settled_nodes);
}

TEST_CASE("branch_and_bound: a conflict-free root is optimal at once", "[bnb]") {
  // The cube at its own positions: the root's candidates do not conflict.
  const PolygonSoup sphere = shapes::icosphere(8);
  const PolygonSoup cube = shapes::cube_layout();
  const Case c{RefinableMesh(sphere), make_layout_mesh(cube), nearest_vertices(sphere, cube)};
  BranchAndBoundSettings s;
  s.greedy_init = false;
  s.threads = 1;
  const auto r = run(c, s);
  REQUIRE(r.complete);
  REQUIRE(r.proven);
  REQUIRE(r.nodes == 0);
  REQUIRE(r.lower_bound == Approx(r.cost).epsilon(1e-12));
}
