#pragma once
// The search state of branch-and-bound (private to libembed): the states of
// the search tree with their cached paths, the workers that move one
// embedding between them, the queue of open states, and the embedding hash.
// The driver that expands, bounds and prunes them is in branch_and_bound.cpp.
#include "embed/conflicts.hpp"
#include "embed/embedding.hpp"
#include "embed/path_search.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <thread>
#include <utility>
#include <vector>

namespace embed::detail {

/// A node of the search tree (Sec. 4.6): the edge inserted on top of the
/// parent's embedding with the path it got there, and the candidate paths
/// that this insertion made necessary to recompute. The embedding of a state
/// is never stored; workers reach it by undoing and redoing insertions.
struct SearchState {
  int parent = -1;
  int l_edge = -1;
  int depth = 0;
  VirtualPath path;
  std::vector<std::pair<int, std::optional<VirtualPath>>> candidate_updates;
  double lower_bound = 0;
  double priority = 0;
  std::uint64_t hash = 0;
  int live_children = 0;  ///< children queued or not yet released
  bool expanded = false;
  bool released = false;
  bool dominated = false;  ///< a child found to cost at least UB while being made: hash recorded, not queued
};

struct Solution {
  double cost;
  std::vector<Embedding::Insertion> insertions;
};

/// How much tracing candidate `traced` again added to its length after
/// inserting `inserted` (at least; over-budget searches give a bound).
struct Lift {
  int inserted, traced;
  float amount;
};

struct Expansion {
  std::vector<SearchState> children;
  std::vector<Solution> solutions;
  std::vector<Lift> lifts;
  long long duplicates = 0;
};

/// Hash of one embedded edge: its index and the positions along its path
/// (Sec. 4.4.1). The embedding's hash is the sum over edges, so it can be
/// updated per insertion and does not depend on the insertion order. The
/// positions of a virtual path's nodes are those its vertices get when it is
/// inserted, so the hash is known before insertion.
std::uint64_t edge_hash(const Embedding& embedding, int l_e, const VirtualPath& path);

/// One thread's working embedding, moved between states by undo and redo.
/// Aligned to a cache line: workers sit side by side in a vector, and the
/// search queue's counters, written at every step, would otherwise share a
/// line with the next worker's mesh (measured: 35% more CPU per state with
/// two threads).
class alignas(64) Worker {
public:
  Worker(const Embedding& empty, const std::vector<SearchState>& states) : embedding_(empty), states_(&states) {}

  Embedding& embedding() { return embedding_; }
  PathSearch& search() { return search_; }

  /// Puts the worker's embedding at state `target` (no extra insertion).
  void move_to(int target);

  /// Puts the worker at state `target` with l_e inserted on top (a child
  /// that is being made; kept until the next move).
  void move_to_child(int target, int l_e, const VirtualPath& path);

  /// Candidates of the current state: nearest cached update on the way to the root.
  CandidatePaths candidates() const;

private:
  Embedding embedding_;
  PathSearch search_;
  const std::vector<SearchState>* states_;
  int at_ = 0;
  int extra_ = -1;  ///< edge inserted on top of state at_, or -1
};

/// Runs fn(worker, i) for i in [0, n), each i once, spread over the workers
/// (the calling thread is worker 0).
template <class Fn>
void parallel_for(std::vector<Worker>& workers, size_t n, Fn fn) {
  const size_t used = std::min(workers.size(), n);
  std::atomic<size_t> next{0};
  auto work = [&](size_t t) {
    for (size_t i = next++; i < n; i = next++) fn(workers[t], i);
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < used; ++t) pool.emplace_back(work, t);
  if (used > 0) work(0);
  for (auto& t : pool) t.join();
}

/// A child to make: its parent's index in the expanded batch, the edge to
/// insert and the hash of the resulting embedding.
struct ChildDraft {
  size_t source;
  int l_edge;
  std::uint64_t hash;
};

/// The queued states, to be taken by priority or by least lower bound; the
/// least lower bound is also the global one. Each state sits in both heaps;
/// one taken from one heap is skipped when it reaches the other's top.
class OpenStates {
public:
  void push(int id, double priority, double lower_bound) {
    if (static_cast<int>(taken_.size()) <= id) taken_.resize(id + 1, 0);
    taken_[id] = 0;
    by_priority_.push({priority, lower_bound, id});
    by_bound_.push({lower_bound, lower_bound, id});
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  double least_lower_bound() const {
    return by_bound_.empty() ? std::numeric_limits<double>::infinity() : by_bound_.top().lower_bound;
  }
  /// Takes the state of least priority (or least lower bound); ties by lower bound, then id.
  int take(bool by_bound) {
    auto& heap = by_bound ? by_bound_ : by_priority_;
    const int id = heap.top().id;
    heap.pop();
    taken_[id] = 1;
    --size_;
    drop_taken(by_priority_);
    drop_taken(by_bound_);
    return id;
  }

private:
  struct Entry {
    double key, lower_bound;
    int id;
    bool operator>(const Entry& o) const {
      if (key != o.key) return key > o.key;
      if (lower_bound != o.lower_bound) return lower_bound > o.lower_bound;
      return id > o.id;
    }
  };
  using Heap = std::priority_queue<Entry, std::vector<Entry>, std::greater<>>;
  void drop_taken(Heap& heap) {
    while (!heap.empty() && taken_[heap.top().id]) heap.pop();
  }
  Heap by_priority_, by_bound_;
  std::vector<char> taken_;
  std::size_t size_ = 0;
};


}  // namespace embed::detail
