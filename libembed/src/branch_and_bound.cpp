// The branch-and-bound driver (paper Sec. 4): takes states from the queue,
// expands them over the workers, bounds, prunes and merges the children. The
// states, their caches and the workers are in search_state.hpp.
#include "embed/branch_and_bound.hpp"

#include "embed/conflicts.hpp"
#include "embed/patches.hpp"
#include "embed/path_search.hpp"
#include "search_state.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iterator>
#include <optional>
#include <thread>
#include <unordered_map>
#include <unordered_set>

namespace embed {

namespace {

using detail::ChildDraft;
using detail::edge_hash;
using detail::Expansion;
using detail::Lift;
using detail::OpenStates;
using detail::parallel_for;
using detail::SearchState;
using detail::Solution;
using detail::Worker;
using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

class BranchAndBound {
public:
  BranchAndBound(Embedding& embedding, const BranchAndBoundSettings& settings)
      : embedding_(embedding), settings_(settings), t0_(Clock::now()) {}

  BranchAndBoundResult run();

private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  double remaining() const { return settings_.time_limit_s - elapsed(); }
  bool stop_requested() const { return settings_.stop && settings_.stop->load(std::memory_order_relaxed); }
  void run_greedy();
  void make_root(Worker& worker);
  std::vector<Expansion> expand(std::vector<Worker>& workers, const std::vector<int>& batch) const;
  void make_child(Worker& worker, int parent, const CandidatePaths& parent_candidates, const ChildDraft& draft,
                  Expansion& out) const;
  std::optional<Solution> complete_with_candidates(Worker& worker, CandidatePaths candidates) const;
  void offer(Solution solution, const std::string& from);
  void push(SearchState state);
  void release(int id);
  double global_lower_bound() const;
  void note_bounds();
  BranchAndBoundProgress progress() const;

  Embedding& embedding_;
  const BranchAndBoundSettings& settings_;
  const Clock::time_point t0_;
  BranchAndBoundResult result_;

  std::vector<SearchState> states_;
  OpenStates queue_;
  long long pops_ = 0;
  std::unordered_set<std::uint64_t> seen_;
  /// Per (inserted, traced) pair of layout edges seen so far, the latest
  /// Lift (a map: layouts can have thousands of edges); written between batches only.
  std::unordered_map<std::int64_t, float> last_lift_;
  std::int64_t lift_key(int inserted, int traced) const {
    return static_cast<std::int64_t>(inserted) * embedding_.num_layout_edges() + traced;
  }
  double pruned_lower_bound_ = kInfinity;  ///< least lower bound of states pruned by the gap
  double upper_bound_ = kInfinity;
  std::vector<Embedding::Insertion> incumbent_;
  std::size_t live_states_ = 0;
  double last_event_ub_ = kInfinity, last_event_lb_ = -1;
};

void BranchAndBound::run_greedy() {
  const auto t = Clock::now();
  const GreedyAlgorithm orders[] = {GreedyAlgorithm::ShortestFirst, GreedyAlgorithm::Praun, GreedyAlgorithm::Kraevoy,
                                    GreedyAlgorithm::Schreiner};
  const int num_orders = static_cast<int>(std::size(orders));
  for (int k = 0; k < num_orders; ++k) {
    if (remaining() <= 0) break;
    if (upper_bound_ < kInfinity && stop_requested()) {
      result_.interrupted = true;
      break;
    }
    const GreedyAlgorithm algo = orders[k];
    Embedding trial = embedding_;
    GreedyOptions options;
    options.algorithm = algo;
    // An equal share of what is left, so that one slow order cannot use up
    // the limit before the others have run (Praun's weighted searches took
    // 5 s of a 4 s limit on sphere20k under the sanitizers, where Kraevoy
    // needed 0.7 s).
    options.time_limit_s = remaining() / (num_orders - k);
    const GreedyResult r = embed_greedy(trial, options);
    if (!r.complete) continue;
    result_.greedy_costs.push_back({to_string(algo), r.cost});
    offer({r.cost, trial.insertions()}, to_string(algo));
  }
  result_.greedy_seconds = std::chrono::duration<double>(Clock::now() - t).count();
}

void BranchAndBound::offer(Solution solution, const std::string& from) {
  if (!(solution.cost < upper_bound_)) return;
  upper_bound_ = solution.cost;
  incumbent_ = std::move(solution.insertions);
  result_.best_from = from;
  result_.time_to_best_s = elapsed();
}

std::optional<Solution> BranchAndBound::complete_with_candidates(Worker& worker, CandidatePaths candidates) const {
  // No conflicts: every remaining candidate can be inserted as it is, in any
  // order (Sec. 4.4.2). Refinement can, rarely, invalidate a candidate's
  // steps; such a candidate is traced again.
  Embedding& e = worker.embedding();
  int inserted = 0;
  std::optional<Solution> solution;
  bool ok = true;
  for (int l_e = 0; l_e < e.num_layout_edges() && ok; ++l_e) {
    if (e.is_embedded(l_e)) continue;
    auto& p = candidates.paths[l_e];
    if (!p || !e.is_valid_path(l_e, *p)) p = worker.search().shortest_path(e, l_e);
    if (!p) {
      ok = false;
      break;
    }
    e.insert_path(l_e, *p);
    ++inserted;
  }
  // A disk layout can close with the target boundary inside a face: not a solution.
  if (ok && has_valid_patches(e)) solution = Solution{e.cost(), e.insertions()};
  for (int k = 0; k < inserted; ++k) e.undo_last();
  return solution;
}

void BranchAndBound::make_child(Worker& worker, int parent, const CandidatePaths& parent_candidates,
                                const ChildDraft& draft, Expansion& out) const {
  const int l_e = draft.l_edge;
  const VirtualPath& path = *parent_candidates.paths[l_e];
  worker.move_to_child(parent, l_e, path);
  Embedding& e = worker.embedding();
  SearchState child;
  child.parent = parent;
  child.l_edge = l_e;
  child.depth = states_[parent].depth + 1;
  child.path = path;
  child.hash = draft.hash;
  // The candidates this insertion made invalid are traced again. Until they
  // are, each one's length in the parent bounds it from below (an insertion
  // only removes paths, up to the refinement's hair noted at
  // update_candidates()), so `bound` is a lower bound of the child's all
  // along; a search only has to tell whether the child stays under the
  // incumbent's cost, and a child that does not is dropped with the bound
  // reached. The budget is UB, not the
  // pruning threshold (1-α)·UB: a child in between is still made in full, so
  // it is completed if it has no conflicts (and may improve the incumbent)
  // or pruned with its exact bound, as without budgets.
  const bool with_candidates = settings_.lower_bound == LowerBoundKind::EmbeddedPlusCandidates;
  const double threshold = upper_bound_;
  CandidatePaths candidates = parent_candidates;
  candidates.paths[l_e].reset();
  // Most of the search work goes into children that end over budget
  // (docs/BENCHMARKS.md), so the candidates that grew most the last time
  // this edge was inserted are traced first: the budget is then exceeded
  // before the others are traced in full. The order does not change a kept
  // child's paths.
  std::vector<int> stale = stale_candidates(e, candidates, l_e);
  auto last_lift = [&](int x) {
    const auto it = last_lift_.find(lift_key(l_e, x));
    return it == last_lift_.end() ? 0.0f : it->second;
  };
  std::stable_sort(stale.begin(), stale.end(), [&](int x, int y) { return last_lift(x) > last_lift(y); });
  auto before = [&](int x) { return parent_candidates.paths[x]->length; };
  for (int x : stale) candidates.paths[x].reset();
  double bound = e.cost();
  if (with_candidates) {
    bound += candidates.total_length();
    for (int x : stale) bound += before(x);
  }
  auto prune = [&](double lower_bound) {
    // Kept as a state so that push() records its hash: a duplicate is then
    // skipped before any search.
    child.lower_bound = std::max(states_[parent].lower_bound, lower_bound);
    child.dominated = true;
    child.path = VirtualPath();
    out.children.push_back(std::move(child));
  };
  for (int x : stale) {
    if (bound >= threshold) return prune(bound);
    const double others = with_candidates ? bound - before(x) : bound;
    auto fresh = worker.search().shortest_path(e, x, nullptr, with_candidates ? threshold - others : kInfinity);
    if (!fresh) {
      if (worker.search().last_lower_bound() == kInfinity) return;  // dead end (Sec. 4.3)
      out.lifts.push_back({l_e, x, static_cast<float>(worker.search().last_lower_bound() - before(x))});
      return prune(others + worker.search().last_lower_bound());
    }
    out.lifts.push_back({l_e, x, static_cast<float>(fresh->length - before(x))});
    if (with_candidates) bound = others + fresh->length;
    child.candidate_updates.push_back({x, fresh});
    candidates.paths[x] = std::move(fresh);
  }
  // Summed again in edge order, so that the bound does not depend on the
  // order of the searches above to the last bit (ties in the queue would).
  if (with_candidates) bound = e.cost() + candidates.total_length();
  // A child's bound is at least its parent's: insertions only remove
  // options. (Refinement can shorten a recomputed candidate by a hair; the
  // parent's bound is kept then, as branch-and-bound bounds are inherited.)
  child.lower_bound = std::max(states_[parent].lower_bound, bound);
  const int remaining = e.num_layout_edges() - e.num_embedded();
  const int conflicting = find_conflicts(e, candidates).num_conflicting();
  if (remaining == 0 || (settings_.delay_nonconflicting && conflicting == 0)) {
    if (auto s = complete_with_candidates(worker, candidates)) out.solutions.push_back(std::move(*s));
    return;
  }
  const int branching = settings_.delay_nonconflicting ? conflicting : remaining;
  child.priority = settings_.priority == SearchPriority::LowerBound ? child.lower_bound : branching * child.lower_bound;
  out.children.push_back(std::move(child));
}

std::vector<Expansion> BranchAndBound::expand(std::vector<Worker>& workers, const std::vector<int>& batch) const {
  // Each state's candidates and conflicts, and the children to make.
  std::vector<CandidatePaths> candidates(batch.size());
  std::vector<std::vector<ChildDraft>> drafts_of(batch.size());
  std::vector<Expansion> out(batch.size());
  parallel_for(workers, batch.size(), [&](Worker& w, size_t b) {
    const int state_id = batch[b];
    w.move_to(state_id);
    candidates[b] = w.candidates();
    const ConflictSet conflicts = find_conflicts(w.embedding(), candidates[b]);
    for (int l_e = 0; l_e < w.embedding().num_layout_edges(); ++l_e) {
      if (w.embedding().is_embedded(l_e) || !candidates[b].paths[l_e]) continue;
      if (settings_.delay_nonconflicting && !conflicts.is_conflicting[l_e]) continue;
      // Known embeddings are skipped before any search; the set is only
      // written between expansions.
      const std::uint64_t hash = states_[state_id].hash + edge_hash(w.embedding(), l_e, *candidates[b].paths[l_e]);
      if (settings_.hashing && seen_.count(hash)) {
        ++out[b].duplicates;
        continue;
      }
      drafts_of[b].push_back({b, l_e, hash});
    }
  });
  std::vector<ChildDraft> drafts;
  for (auto& d : drafts_of) drafts.insert(drafts.end(), d.begin(), d.end());
  // The children of all states together, spread over the workers: one
  // state's children alone are too few and too uneven to share out. A
  // child's searches run in turn, as each tightens the next one's budget.
  std::vector<Expansion> per_child(drafts.size());
  parallel_for(workers, drafts.size(), [&](Worker& w, size_t i) {
    make_child(w, batch[drafts[i].source], candidates[drafts[i].source], drafts[i], per_child[i]);
  });
  for (size_t i = 0; i < drafts.size(); ++i) {
    Expansion& e = out[drafts[i].source];
    for (auto& c : per_child[i].children) e.children.push_back(std::move(c));
    e.lifts.insert(e.lifts.end(), per_child[i].lifts.begin(), per_child[i].lifts.end());
    for (auto& x : per_child[i].solutions) e.solutions.push_back(std::move(x));
  }
  return out;
}

void BranchAndBound::make_root(Worker& worker) {
  SearchState root;
  const CandidatePaths candidates = compute_candidates(worker.embedding(), worker.search());
  for (int l_e = 0; l_e < worker.embedding().num_layout_edges(); ++l_e)
    root.candidate_updates.push_back({l_e, candidates.paths[l_e]});
  root.lower_bound =
      settings_.lower_bound == LowerBoundKind::EmbeddedPlusCandidates ? candidates.total_length() : 0.0;
  states_.push_back(std::move(root));
  if (candidates.any_blocked()) return;  // some edge has no path at all: no embedding exists
  const int conflicting = find_conflicts(worker.embedding(), candidates).num_conflicting();
  if (settings_.delay_nonconflicting && conflicting == 0) {
    if (auto s = complete_with_candidates(worker, candidates)) offer(std::move(*s), "branch-and-bound");
    return;
  }
  states_[0].priority = settings_.priority == SearchPriority::LowerBound ? states_[0].lower_bound
                                                                       : conflicting * states_[0].lower_bound;
  seen_.insert(0);
  queue_.push(0, states_[0].priority, states_[0].lower_bound);
  live_states_ = 1;
}

void BranchAndBound::push(SearchState state) {
  if (settings_.hashing && !seen_.insert(state.hash).second) {
    ++result_.duplicates_skipped;
    return;
  }
  if (state.dominated || state.lower_bound >= (1 - settings_.gap) * upper_bound_) {
    if (state.lower_bound < upper_bound_) pruned_lower_bound_ = std::min(pruned_lower_bound_, state.lower_bound);
    return;
  }
  const int id = static_cast<int>(states_.size());
  ++states_[state.parent].live_children;
  queue_.push(id, state.priority, state.lower_bound);
  states_.push_back(std::move(state));
  ++result_.states_created;
  ++live_states_;
  result_.peak_queue = std::max(result_.peak_queue, queue_.size());
  result_.peak_live_states = std::max(result_.peak_live_states, live_states_);
}

void BranchAndBound::release(int id) {
  // A state whose subtree has nothing left to explore gives its caches back;
  // parent, edge and depth stay so workers can still undo through it.
  while (id >= 0 && states_[id].expanded && states_[id].live_children == 0 && !states_[id].released) {
    SearchState& s = states_[id];
    s.released = true;
    VirtualPath().nodes.swap(s.path.nodes);
    std::vector<std::pair<int, std::optional<VirtualPath>>>().swap(s.candidate_updates);
    --live_states_;
    id = s.parent;
    if (id >= 0) --states_[id].live_children;
  }
}

double BranchAndBound::global_lower_bound() const {
  double lb = std::min(upper_bound_, pruned_lower_bound_);
  lb = std::min(lb, queue_.least_lower_bound());
  return lb;
}

void BranchAndBound::note_bounds() {
  const double lb = global_lower_bound();
  if (upper_bound_ != last_event_ub_ || lb > last_event_lb_) {
    result_.events.push_back({elapsed(), upper_bound_, lb});
    last_event_ub_ = upper_bound_;
    last_event_lb_ = lb;
  }
}

BranchAndBoundProgress BranchAndBound::progress() const {
  BranchAndBoundProgress p;
  p.elapsed_s = elapsed();
  p.upper_bound = upper_bound_;
  p.lower_bound = global_lower_bound();
  p.gap = upper_bound_ < kInfinity && upper_bound_ > 0 ? (upper_bound_ - p.lower_bound) / upper_bound_ : 1.0;
  p.nodes = result_.nodes;
  p.queue_size = queue_.size();
  p.nodes_per_second = p.elapsed_s > 0 ? result_.nodes / p.elapsed_s : 0;
  return p;
}

BranchAndBoundResult BranchAndBound::run() {
  const int threads =
      settings_.threads > 0 ? settings_.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  result_.threads = threads;
  if (settings_.greedy_init) run_greedy();

  std::vector<Worker> workers;
  workers.reserve(threads);
  for (int t = 0; t < threads; ++t) workers.emplace_back(embedding_, states_);
  make_root(workers[0]);
  note_bounds();

  double last_progress = elapsed();
  std::vector<int> batch;
  while (!queue_.empty()) {
    if (remaining() <= 0 || result_.nodes >= settings_.node_limit) {
      result_.timed_out = true;
      break;
    }
    if (stop_requested()) {
      result_.interrupted = true;
      break;
    }
    if (upper_bound_ < kInfinity && (upper_bound_ - global_lower_bound()) <= settings_.gap * upper_bound_) break;
    // One state per thread; states the incumbent has overtaken since they
    // were queued are pruned.
    batch.clear();
    while (!queue_.empty() && static_cast<int>(batch.size()) < threads) {
      // Mixed: every other state is the one of least lower bound, which
      // raises the global bound; the others come by |C(s)| x lower bound.
      const bool by_bound = settings_.priority == SearchPriority::Mixed && pops_++ % 2 == 1;
      const int id = queue_.take(by_bound);
      SearchState& state = states_[id];
      state.expanded = true;
      if (state.lower_bound >= (1 - settings_.gap) * upper_bound_) {
        if (state.lower_bound < upper_bound_) pruned_lower_bound_ = std::min(pruned_lower_bound_, state.lower_bound);
        release(id);
        continue;
      }
      batch.push_back(id);
    }
    if (batch.empty()) continue;
    // Merged in batch order: the result depends on the thread count (the
    // batch size) but not on timing.
    std::vector<Expansion> expansions = expand(workers, batch);
    for (size_t b = 0; b < batch.size(); ++b) {
      ++result_.nodes;
      result_.duplicates_skipped += expansions[b].duplicates;
      for (auto& s : expansions[b].solutions) offer(std::move(s), "branch-and-bound");
      for (auto& c : expansions[b].children) push(std::move(c));
      for (const Lift& l : expansions[b].lifts) last_lift_[lift_key(l.inserted, l.traced)] = l.amount;
      release(batch[b]);
    }
    note_bounds();
    if (settings_.progress && elapsed() - last_progress >= settings_.progress_interval_s) {
      settings_.progress(progress());
      last_progress = elapsed();
    }
  }

  result_.seconds = elapsed();
  for (Worker& w : workers) result_.settled_nodes += w.search().settled_nodes();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  result_.peak_rss_mib = usage.ru_maxrss / 1024;
  result_.complete = upper_bound_ < kInfinity;
  result_.cost = upper_bound_;
  // An empty queue means every state was explored or pruned: the bound is
  // then the least lower bound among the pruned ones (or the optimum itself).
  result_.lower_bound = result_.complete ? global_lower_bound() : (queue_.empty() ? kInfinity : global_lower_bound());
  result_.gap = result_.complete && upper_bound_ > 0 ? (upper_bound_ - result_.lower_bound) / upper_bound_ : 1.0;
  result_.proven = result_.complete && result_.gap <= settings_.gap + 1e-12;
  note_bounds();
  if (settings_.progress) settings_.progress(progress());

  for (const auto& insertion : incumbent_) {
    embedding_.insert_path(insertion.l_edge, insertion.path);
    result_.sequence.push_back(insertion.l_edge);
  }
  return result_;
}

}  // namespace

std::string to_string(SearchPriority priority) {
  switch (priority) {
    case SearchPriority::Mixed: return "mixed";
    case SearchPriority::ConflictsTimesLowerBound: return "conflicts-lb";
    case SearchPriority::LowerBound: return "lb";
  }
  return "?";
}

std::optional<SearchPriority> parse_priority(const std::string& name) {
  for (auto p : {SearchPriority::Mixed, SearchPriority::ConflictsTimesLowerBound, SearchPriority::LowerBound})
    if (to_string(p) == name) return p;
  return std::nullopt;
}

BranchAndBoundResult branch_and_bound(Embedding& embedding, const BranchAndBoundSettings& settings) {
  return BranchAndBound(embedding, settings).run();
}

}  // namespace embed
