#include "jitter/landmark_walk.hpp"
#include "embed/refinable_mesh.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

using namespace embed;
using namespace jitter;
using namespace embed::testing;

namespace {

/// Undirected edges of a triangle soup, from its faces (independent of RefinableMesh).
std::set<std::pair<int, int>> soup_edges(const PolygonSoup& soup) {
  std::set<std::pair<int, int>> edges;
  for (const auto& f : soup.faces)
    for (size_t i = 0; i < f.size(); ++i) {
      const int a = f[i], b = f[(i + 1) % f.size()];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  return edges;
}

/// Every step's hops are soup edges from the previous step's landmark to
/// this one's, and the travel grows by exactly their summed lengths.
void check_travel(const PolygonSoup& soup, const LandmarkWalkResult& walk) {
  const auto edges = soup_edges(soup);
  for (size_t k = 1; k < walk.steps.size(); ++k) {
    const auto& before = walk.steps[k - 1];
    const auto& now = walk.steps[k];
    for (size_t l = 0; l < now.landmarks.size(); ++l) {
      int at = before.landmarks[l];
      double walked = 0;
      for (int next : now.hops[l]) {
        REQUIRE(edges.count({std::min(at, next), std::max(at, next)}) == 1);
        walked += (soup.points[next] - soup.points[at]).norm();
        at = next;
      }
      REQUIRE(at == now.landmarks[l]);
      REQUIRE(now.travel[l] >= before.travel[l]);
      REQUIRE(now.travel[l] - before.travel[l] == Approx(walked).margin(1e-12));
    }
  }
}

void check_distinct(const LandmarkWalkResult& walk) {
  for (const auto& step : walk.steps)
    REQUIRE(std::set<int>(step.landmarks.begin(), step.landmarks.end()).size() == step.landmarks.size());
}

}  // namespace

TEST_CASE("walk_landmarks: reproducible for a seed, different for another", "[walk]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const RefinableMesh target(sphere);
  const auto start = shapes::random_vertices(8, target.num_vertices(), 7);
  LandmarkWalkOptions options;
  options.seed = 11;
  options.steps = 6;
  options.hops_per_step = 3;
  const auto a = walk_landmarks(target, start, options);
  const auto b = walk_landmarks(target, start, options);
  REQUIRE(a.steps.size() == 7);
  REQUIRE(a.steps[0].landmarks == start);
  bool same_as_other_seed = true;
  options.seed = 12;
  const auto c = walk_landmarks(target, start, options);
  for (size_t k = 0; k < a.steps.size(); ++k) {
    REQUIRE(a.steps[k].landmarks == b.steps[k].landmarks);
    REQUIRE(a.steps[k].travel == b.steps[k].travel);
    same_as_other_seed = same_as_other_seed && a.steps[k].landmarks == c.steps[k].landmarks;
  }
  REQUIRE_FALSE(same_as_other_seed);
}

TEST_CASE("walk_landmarks: distinct landmarks, travel is the walked edge length", "[walk]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const RefinableMesh target(sphere);
  const auto start = shapes::random_vertices(8, target.num_vertices(), 3);
  LandmarkWalkOptions options;
  options.steps = 10;
  options.hops_per_step = 2;
  const auto walk = walk_landmarks(target, start, options);
  check_distinct(walk);
  check_travel(sphere, walk);
  // 8 landmarks among 642 vertices of valence 5-6 are never boxed in.
  for (size_t k = 1; k < walk.steps.size(); ++k)
    for (const auto& hops : walk.steps[k].hops) REQUIRE(hops.size() == 2);
  double sum = 0;
  for (double t : walk.steps.back().travel) sum += t;
  REQUIRE(walk.steps.back().mean_travel() == Approx(sum / 8));
}

TEST_CASE("walk_landmarks: a step length is reached with the last edge, not before", "[walk]") {
  const PolygonSoup sphere = shapes::icosphere(8);
  const RefinableMesh target(sphere);
  const auto start = shapes::random_vertices(6, target.num_vertices(), 5);
  LandmarkWalkOptions options;
  options.steps = 5;
  options.step_length = 0.4;  // about three edges of 0.15
  const auto walk = walk_landmarks(target, start, options);
  check_distinct(walk);
  check_travel(sphere, walk);
  for (size_t k = 1; k < walk.steps.size(); ++k)
    for (size_t l = 0; l < start.size(); ++l) {
      const auto& hops = walk.steps[k].hops[l];
      REQUIRE(hops.size() >= 2);
      const double walked = walk.steps[k].travel[l] - walk.steps[k - 1].travel[l];
      const double last = (sphere.points[hops.back()] - sphere.points[hops[hops.size() - 2]]).norm();
      REQUIRE(walked >= options.step_length);
      REQUIRE(walked - last < options.step_length);
    }
}

TEST_CASE("walk_landmarks: on a disk, landmarks stay interior", "[walk]") {
  const PolygonSoup disk = shapes::grid_disk(12, 12);
  const RefinableMesh target(disk);
  const auto start = nearest_vertices(disk, grid_disk_layout());
  LandmarkWalkOptions options;
  options.steps = 40;
  options.hops_per_step = 2;
  const auto walk = walk_landmarks(target, start, options);
  check_distinct(walk);
  check_travel(disk, walk);
  for (const auto& step : walk.steps)
    for (int t_v : step.landmarks) {
      const int i = t_v % 13, j = t_v / 13;  // grid_disk's vertex numbering
      REQUIRE(i > 0);
      REQUIRE(i < 12);
      REQUIRE(j > 0);
      REQUIRE(j < 12);
    }
  // The 9 landmarks move (the disk has 121 interior vertices).
  REQUIRE(walk.steps.back().landmarks != start);
}

TEST_CASE("walk_landmarks: refuses no steps or no motion", "[walk]") {
  const RefinableMesh target(shapes::icosphere(2));
  LandmarkWalkOptions options;
  options.steps = 0;
  REQUIRE_THROWS_AS(walk_landmarks(target, {0, 1}, options), std::invalid_argument);
  options.steps = 1;
  options.hops_per_step = 0;
  REQUIRE_THROWS_AS(walk_landmarks(target, {0, 1}, options), std::invalid_argument);
}

TEST_CASE("uniform_index: rejects the incomplete top range", "[walk]") {
  // 2^64 - 1 is divisible by 3, so for n = 3 it lies in the partial block of
  // residues above the largest multiple of 3 and must be drawn again.
  std::vector<std::uint64_t> values = {~std::uint64_t{0}, 5};
  size_t i = 0;
  auto next = [&] { return values[i++]; };
  REQUIRE(uniform_index(next, 3) == 2);
  REQUIRE(i == 2);
  // For n = 2 the accepted range [0, 2^64 - 2) is whole blocks of 2 (it
  // gives up one full block, which costs nothing but a rare redraw).
  values = {~std::uint64_t{0} - 1, ~std::uint64_t{0} - 2};
  i = 0;
  REQUIRE(uniform_index(next, 2) == 1);
  REQUIRE(i == 2);
}
