#include "embed/run.hpp"

namespace embed {

namespace {
const std::pair<Algorithm, const char*> kNames[] = {{Algorithm::BranchAndBound, "bnb"},
                                                    {Algorithm::ShortestFirst, "greedy"},
                                                    {Algorithm::Praun, "praun"},
                                                    {Algorithm::Kraevoy, "kraevoy"},
                                                    {Algorithm::Schreiner, "schreiner"}};
}  // namespace

std::string to_string(Algorithm algorithm) {
  for (const auto& [a, name] : kNames)
    if (a == algorithm) return name;
  return "?";
}

std::optional<Algorithm> parse_algorithm(const std::string& name) {
  for (const auto& [a, n] : kNames)
    if (name == n) return a;
  return std::nullopt;
}

EmbedResult run_embedding(Embedding& embedding, const EmbedSettings& settings) {
  EmbedResult result;
  if (settings.algorithm == Algorithm::BranchAndBound) {
    BranchAndBoundResult r = branch_and_bound(embedding, settings.branch_and_bound);
    result.complete = r.complete;
    result.timed_out = r.timed_out;
    result.interrupted = r.interrupted;
    result.cost = r.cost;
    result.seconds = r.seconds;
    result.branch_and_bound = std::move(r);
  } else {
    GreedyOptions options = settings.greedy;
    options.algorithm = settings.algorithm == Algorithm::ShortestFirst ? GreedyAlgorithm::ShortestFirst
                        : settings.algorithm == Algorithm::Praun       ? GreedyAlgorithm::Praun
                        : settings.algorithm == Algorithm::Kraevoy     ? GreedyAlgorithm::Kraevoy
                                                                       : GreedyAlgorithm::Schreiner;
    GreedyResult r = embed_greedy(embedding, options);
    result.complete = r.complete;
    result.timed_out = r.timed_out;
    result.invalid_patches = r.invalid_patches;
    result.cost = r.cost;
    result.seconds = r.seconds;
    result.greedy = std::move(r);
  }
  for (int l_e = 0; l_e < embedding.num_layout_edges(); ++l_e)
    if (!embedding.is_embedded(l_e)) result.missing_edges.push_back(l_e);
  return result;
}

std::string incomplete_reason(const EmbedResult& r) {
  if (r.complete) return {};
  if (r.invalid_patches)
    return "the embedding puts the target boundary inside a layout face (check the landmarks and the layout's "
           "orientation)";
  if (r.greedy)
    return "no complete embedding: " + std::to_string(r.missing_edges.size()) +
           " layout edges are blocked (try --algo bnb)";
  if (r.interrupted) return "no complete embedding found before the interrupt";
  if (r.timed_out) return "no complete embedding found within the time limit";
  return "no insertion order gives a valid embedding (edges blocked, or the target boundary inside a layout "
         "face): check the landmarks and the layout's orientation";
}

}  // namespace embed
