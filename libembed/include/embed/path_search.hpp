#pragma once
// Shortest valid paths for unembedded layout edges (Sec. 3.1, 3.3): A* over
// the virtual graph of target vertices and edge midpoints, with the
// straight-line distance as the (admissible) heuristic. Search buffers are
// timestamped, so a query only touches what it explores.
#include "embed/embedding.hpp"

#include <limits>
#include <optional>
#include <vector>

namespace embed {

/// Multiplies the length of each step; must be >= 1 everywhere so that the
/// straight-line heuristic stays admissible.
class StepWeight {
public:
  virtual ~StepWeight() = default;
  /// Factor for a step ending at `node` on a path between landmarks t_s and t_t.
  virtual double factor(const Embedding& embedding, int node, int t_s, int t_t) = 0;
};

class PathSearch {
public:
  /// Shortest valid path for unembedded layout edge l_e in the current
  /// state, or nullopt if it is blocked. `weight` (optional) changes the
  /// metric; the returned length is always the Euclidean length.
  /// With `max_length` (Euclidean metric only) the search gives up, with
  /// nullopt, once every valid path is known to be longer: a caller that
  /// prunes on length need not flood the mesh to learn an exact value.
  std::optional<VirtualPath> shortest_path(const Embedding& embedding, int l_e, StepWeight* weight = nullptr,
                                           double max_length = std::numeric_limits<double>::infinity());

  /// Lower bound on the length of any valid path of the last query's edge:
  /// the path's length if one was found, infinity if the edge is blocked,
  /// otherwise (over max_length) the least A* estimate left in the queue.
  double last_lower_bound() const { return last_lower_bound_; }

  /// Number of nodes settled by all queries so far (a work measure).
  long long settled_nodes() const { return settled_; }

private:
  std::optional<VirtualPath> search(const Embedding& embedding, int l_e, StepWeight* weight, double max_length);
  /// Priority queue of (f, node) for monotone pops (see path_search.cpp).
  class Queue {
  public:
    struct Entry {
      double f;
      int node;
    };
    /// Empties the queue for a query whose start has estimate f0.
    void reset(double f0);
    bool empty() const { return size_ == 0; }
    void push(Entry x);
    Entry pop();

  private:
    static constexpr int kBucketsPerStart = 2048;
    static constexpr int kMaxBuckets = 1 << 16;  ///< farther entries share the last bin
    std::vector<std::vector<Entry>> buckets_;
    double f0_ = 0, width_ = 1;
    int current_ = 0, used_ = -1;
    std::size_t size_ = 0;
  };

  /// Search state of one virtual node, valid for the query whose number the
  /// stamps hold (so nothing is cleared between queries). One struct per
  /// node keeps a relaxation to one cache line.
  struct alignas(64) NodeState {
    Eigen::Vector3d pos = Eigen::Vector3d::Zero();
    double h = 0;  ///< straight-line distance to the goal
    double dist = 0;
    int parent = -1;
    unsigned reached = 0, closed = 0;
  };
  std::vector<NodeState> nodes_;
  Queue queue_;
  unsigned query_ = 0;
  long long settled_ = 0;
  double last_lower_bound_ = 0;
};

}  // namespace embed
