#include "jitter/jitter_experiment.hpp"

#include <chrono>

namespace jitter {

using embed::Algorithm;
using embed::EmbedResult;
using embed::EmbedSettings;
using embed::Embedding;

JitterResult run_jitter_experiment(const embed::LayoutMesh& layout, const embed::RefinableMesh& target,
                                   const std::vector<int>& landmarks, const JitterOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const LandmarkWalkResult walk = walk_landmarks(target, landmarks, options.walk);
  std::vector<int> degrees;
  for (auto l_v : layout.vertices()) degrees.push_back(static_cast<int>(layout.valence(l_v)));

  JitterResult result;
  const int num_steps = static_cast<int>(walk.steps.size()) - 1;
  for (int k = 0; k <= num_steps; ++k) {
    const LandmarkWalkStep& w = walk.steps[k];
    JitterStep step;
    step.landmarks = w.landmarks;
    step.travel = w.travel;
    step.mean_travel = w.mean_travel();
    if (k > 0) step.motion_bound = motion_bound(degrees, w.step_travel(walk.steps[k - 1]));
    for (Algorithm algorithm : options.algorithms) {
      EmbedSettings settings = options.settings;
      settings.algorithm = algorithm;
      Embedding embedding(layout, target, w.landmarks);
      const EmbedResult r = embed::run_embedding(embedding, settings);
      JitterRun run;
      run.algorithm = algorithm;
      run.complete = r.complete;
      run.cost = r.cost;
      run.seconds = r.seconds;
      if (r.branch_and_bound) {
        run.lower_bound = r.branch_and_bound->lower_bound;
        run.proven = r.branch_and_bound->proven;
      }
      step.runs.push_back(run);
      if (options.progress) options.progress({k, num_steps, &step.runs.back()});
    }
    result.steps.push_back(std::move(step));
  }

  std::vector<double> bounds;
  for (int k = 1; k <= num_steps; ++k) bounds.push_back(result.steps[k].motion_bound);
  for (size_t a = 0; a < options.algorithms.size(); ++a) {
    std::vector<std::optional<double>> costs;
    for (const auto& step : result.steps)
      costs.push_back(step.runs[a].complete ? std::optional<double>(step.runs[a].cost) : std::nullopt);
    result.jumps.push_back(find_jumps(costs, bounds, options.criterion));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace jitter
