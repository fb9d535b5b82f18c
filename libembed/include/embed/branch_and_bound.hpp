#pragma once
// Branch-and-bound over insertion orders (paper Sec. 4): finds the insertion
// sequence whose shortest-path embedding has minimal total length, up to a
// relative optimality gap, with anytime upper and lower bounds.
#include "embed/embedding.hpp"
#include "embed/greedy.hpp"

#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace embed {

/// Which queued state is expanded next.
enum class SearchPriority {
  /// The two below in turn: finds solutions about as early as the first and
  /// raises the global lower bound about as fast as the second (measured in
  /// docs/BENCHMARKS.md).
  Mixed,
  ConflictsTimesLowerBound,  ///< |C(s)| * lower bound (Sec. 4.5)
  LowerBound,                ///< plain best-first
};

/// "mixed", "conflicts-lb" or "lb"; parse_priority is its inverse.
std::string to_string(SearchPriority priority);
std::optional<SearchPriority> parse_priority(const std::string& name);

enum class LowerBoundKind {
  EmbeddedPlusCandidates,  ///< c(M(s)) + sum of candidate path lengths (Sec. 4.3)
  EmbeddedOnly,            ///< c(M(s)), for ablation
};

/// Bounds and search figures, reported while the search runs.
struct BranchAndBoundProgress {
  double elapsed_s = 0;
  double upper_bound = std::numeric_limits<double>::infinity();
  double lower_bound = 0;
  double gap = 1;  ///< relative: (UB - LB) / UB
  long long nodes = 0;
  std::size_t queue_size = 0;
  double nodes_per_second = 0;
};

struct BranchAndBoundSettings {
  /// Relative optimality gap alpha for termination and pruning.
  double gap = 0.01;
  /// Wall-clock limit for the whole call, greedy initialisation included;
  /// honoured also before any solution is found.
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Limit on the states expanded (for runs that must not depend on the
  /// machine's speed, e.g. comparisons); stops like the time limit.
  long long node_limit = std::numeric_limits<long long>::max();
  /// Cancellation: once `*stop` is true (set from any thread or a signal
  /// handler; it must outlive the call) the search ends as at the time limit
  /// and returns the best embedding so far with `interrupted` set. The greedy
  /// start still runs until its first complete order, so that a stopped run
  /// has an embedding whenever a greedy order finds one.
  const std::atomic<bool>* stop = nullptr;
  /// Worker threads; 0 = all hardware threads.
  int threads = 0;
  /// Start from the best greedy result (all four orders) as incumbent.
  bool greedy_init = true;
  SearchPriority priority = SearchPriority::Mixed;
  LowerBoundKind lower_bound = LowerBoundKind::EmbeddedPlusCandidates;
  /// Skip states whose embedding was seen before (Sec. 4.4.1).
  bool hashing = true;
  /// Branch only on conflicting edges; complete conflict-free states at once (Sec. 4.4.2).
  bool delay_nonconflicting = true;
  /// Called from the calling thread every `progress_interval_s` and at the end.
  std::function<void(const BranchAndBoundProgress&)> progress;
  double progress_interval_s = 0.5;
};

/// A change of the global upper or lower bound.
struct BoundEvent {
  double time_s;
  double upper_bound;
  double lower_bound;
};

struct BranchAndBoundResult {
  bool complete = false;  ///< a complete embedding was found
  double cost = std::numeric_limits<double>::infinity();
  double lower_bound = 0;  ///< global lower bound on the optimal cost
  double gap = 1;          ///< (cost - lower_bound) / cost
  bool proven = false;     ///< gap <= settings.gap
  bool timed_out = false;  ///< stopped by the time or node limit
  bool interrupted = false;  ///< stopped by settings.stop
  double time_to_best_s = 0;
  double seconds = 0;
  double greedy_seconds = 0;
  std::string best_from;  ///< "branch-and-bound" or the greedy order that gave the incumbent
  std::vector<std::pair<std::string, double>> greedy_costs;  ///< complete greedy results
  long long nodes = 0;           ///< states expanded
  long long settled_nodes = 0;   ///< A* nodes settled by the search after the greedy start (a work measure)
  long long states_created = 0;  ///< states put in the queue
  long long duplicates_skipped = 0;
  std::size_t peak_queue = 0;
  std::size_t peak_live_states = 0;
  long peak_rss_mib = 0;  ///< of the whole process, at the end
  std::vector<int> sequence;
  std::vector<BoundEvent> events;
  int threads = 1;
};

/// Runs branch-and-bound on `embedding`, which must have no embedded edge;
/// on return it holds the best embedding found (if any).
BranchAndBoundResult branch_and_bound(Embedding& embedding, const BranchAndBoundSettings& settings = {});

}  // namespace embed
