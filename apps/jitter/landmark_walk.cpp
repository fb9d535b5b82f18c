#include "jitter/landmark_walk.hpp"

#include "embed/refinable_mesh.hpp"

#include <cassert>
#include <random>
#include <stdexcept>

namespace jitter {

double LandmarkWalkStep::mean_travel() const {
  if (travel.empty()) return 0;
  double sum = 0;
  for (double t : travel) sum += t;
  return sum / static_cast<double>(travel.size());
}

std::vector<double> LandmarkWalkStep::step_travel(const LandmarkWalkStep& previous) const {
  std::vector<double> d(travel.size());
  for (size_t l = 0; l < travel.size(); ++l) d[l] = travel[l] - previous.travel[l];
  return d;
}

LandmarkWalkResult walk_landmarks(const embed::RefinableMesh& target, const std::vector<int>& landmarks,
                                  const LandmarkWalkOptions& options) {
  if (options.steps < 1) throw std::invalid_argument("landmark walk: steps must be at least 1");
  const bool by_length = options.step_length > 0;
  if (!by_length && options.hops_per_step < 1)
    throw std::invalid_argument("landmark walk: give hops_per_step >= 1 or step_length > 0");

  const int n = static_cast<int>(landmarks.size());
  std::vector<char> occupied(target.num_vertices(), 0);
  for (int t_v : landmarks) {
    assert(!occupied[t_v] && !target.is_boundary_vertex(t_v));
    occupied[t_v] = 1;
  }
  std::mt19937_64 rng(options.seed);
  LandmarkWalkResult result;
  LandmarkWalkStep current{landmarks, std::vector<double>(n, 0.0), std::vector<std::vector<int>>(n)};
  result.steps.push_back(current);
  std::vector<int> came_from(n, -1);
  std::vector<int> free_neighbours, forward;

  // One edge for landmark l; false if it has no free neighbour.
  auto hop = [&](int l) {
    const int t_v = current.landmarks[l];
    free_neighbours.clear();
    forward.clear();
    // Landmarks are interior, so the rotation closes on itself.
    const int h0 = target.out_halfedge(t_v);
    int h = h0;
    do {
      const int t_w = target.to_vertex(h);
      if (!occupied[t_w] && !target.is_boundary_vertex(t_w)) {
        free_neighbours.push_back(t_w);
        if (t_w != came_from[l]) forward.push_back(t_w);
      }
      h = target.ccw_rotated(h);
    } while (h != h0);
    const std::vector<int>& choices = forward.empty() ? free_neighbours : forward;
    if (choices.empty()) return false;
    const int t_w = choices[uniform_index(rng, choices.size())];
    current.travel[l] += (target.position(t_w) - target.position(t_v)).norm();
    current.hops[l].push_back(t_w);
    occupied[t_v] = 0;
    occupied[t_w] = 1;
    came_from[l] = t_v;
    current.landmarks[l] = t_w;
    return true;
  };

  for (int k = 1; k <= options.steps; ++k) {
    for (auto& h : current.hops) h.clear();
    const std::vector<double> start = current.travel;
    // Rounds interleave the landmarks so that none gets to roam first
    // through the space the others would want.
    for (int round = 0;; ++round) {
      bool any_active = false, any_moved = false;
      for (int l = 0; l < n; ++l) {
        const bool active = by_length ? current.travel[l] - start[l] < options.step_length
                                      : round < options.hops_per_step;
        if (!active) continue;
        any_active = true;
        any_moved = hop(l) || any_moved;
      }
      // Stop when done, or when every walking landmark is boxed in (it
      // would stay so: nobody else moves in this step either).
      if (!any_active || !any_moved) break;
    }
    result.steps.push_back(current);
  }
  return result;
}

}  // namespace jitter
