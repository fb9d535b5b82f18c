#include "embed/path_search.hpp"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cstring>
#include <limits>

namespace embed {

namespace {
bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}
}  // namespace

std::optional<VirtualPath> PathSearch::shortest_path(const Embedding& embedding, int l_e, StepWeight* weight,
                                                     double max_length) {
  // A* estimates bound the Euclidean length only in the Euclidean metric.
  assert(!weight || max_length == std::numeric_limits<double>::infinity());
  auto path = search(embedding, l_e, weight, max_length);
  // A non-Euclidean metric can make a path cross itself inside a triangle
  // (the triangle inequality no longer holds); fall back to the Euclidean
  // path, which cannot.
  if (path && weight && embedding.crosses_itself(*path)) path = search(embedding, l_e, nullptr, max_length);
  if (path && embedding.crosses_itself(*path)) {
    last_lower_bound_ = std::numeric_limits<double>::infinity();
    return std::nullopt;
  }
  return path;
}

// A radix heap (Ahuja et al. 1990): A* with a consistent estimate pops
// nondecreasing f, so an entry is kept in the bucket of the highest bit in
// which its f differs from the last popped one (non-negative doubles order
// as their bit patterns). Each entry moves down at most 64 times, with no
// comparisons between entries except the search for a minimum in the one
// bucket that is split. Pops come in the same (f, node) order as from any
// heap; an f below the last popped one (by rounding) waits in bucket 0.
namespace {
std::uint64_t key_bits(double f) {
  std::uint64_t bits;
  std::memcpy(&bits, &f, sizeof(bits));
  return bits;
}
}  // namespace

void PathSearch::Queue::clear() {
  for (auto& b : buckets_) b.clear();
  last_ = 0;
  size_ = 0;
}

void PathSearch::Queue::push(Entry x) {
  buckets_[bucket(x.f)].push_back(x);
  ++size_;
}

int PathSearch::Queue::bucket(double f) const {
  const std::uint64_t diff = key_bits(std::max(f, last_)) ^ key_bits(last_);
  return diff == 0 ? 0 : 64 - __builtin_clzll(diff);
}

PathSearch::Queue::Entry PathSearch::Queue::pop() {
  if (buckets_[0].empty()) {
    int i = 1;
    while (buckets_[i].empty()) ++i;
    std::vector<Entry>& from = buckets_[i];
    last_ = std::min_element(from.begin(), from.end(), [](const Entry& a, const Entry& b) { return a.f < b.f; })->f;
    for (const Entry& x : from) buckets_[bucket(x.f)].push_back(x);
    from.clear();
  }
  std::vector<Entry>& b = buckets_[0];
  auto least = std::min_element(b.begin(), b.end(), [](const Entry& x, const Entry& y) {
    return x.f < y.f || (x.f == y.f && x.node < y.node);
  });
  const Entry top = *least;
  *least = b.back();
  b.pop_back();
  --size_;
  return top;
}

std::optional<VirtualPath> PathSearch::search(const Embedding& embedding, int l_e, StepWeight* weight,
                                              double max_length) {
  const LayoutMesh& layout = embedding.layout();
  const RefinableMesh& mesh = embedding.mesh();
  const auto l_h = layout.halfedge_handle(layout.edge_handle(l_e), 0);
  const int t_s = embedding.landmark(layout.from_vertex_handle(l_h).idx());
  const int t_t = embedding.landmark(layout.to_vertex_handle(l_h).idx());
  const int source = VirtualNode::of_vertex(t_s);
  const int goal = VirtualNode::of_vertex(t_t);
  const std::vector<int> leave_through = embedding.allowed_ring_nodes(l_h);
  const std::vector<int> arrive_through =
      embedding.allowed_ring_nodes(layout.opposite_halfedge_handle(l_h));

  const size_t num_nodes = 2 * static_cast<size_t>(std::max(mesh.num_vertices(), mesh.num_edges())) + 2;
  if (nodes_.size() < num_nodes) nodes_.resize(num_nodes);
  if (++query_ == 0) {  // wrapped: forget all stamps
    std::fill(nodes_.begin(), nodes_.end(), NodeState{});
    query_ = 1;
  }
  const Eigen::Vector3d goal_pos = mesh.position(t_t);
  queue_.clear();
  // A node's position and estimate are computed when the query first
  // reaches it and reused for its later relaxations.
  auto reach = [&](int node) -> NodeState& {
    NodeState& n = nodes_[node];
    if (n.reached != query_) {
      n.reached = query_;
      n.pos = embedding.node_position(node);
      n.h = (n.pos - goal_pos).norm();
      n.dist = std::numeric_limits<double>::infinity();
    }
    return n;
  };
  auto push = [&](int node, NodeState& n, double g, int parent) {
    n.dist = g;
    n.parent = parent;
    queue_.push({g + n.h, node});
  };
  push(source, reach(source), 0.0, -1);

  auto relax = [&](int u, const NodeState& nu, int w) {
    if (nodes_[w].closed == query_) return;
    if (w == goal) {
      if (!contains(arrive_through, u)) return;
    } else if (!embedding.is_node_free(w)) {
      return;
    }
    if (u == source && !contains(leave_through, w)) return;
    NodeState& n = reach(w);
    double step = (n.pos - nu.pos).norm();
    if (weight) step *= weight->factor(embedding, w, t_s, t_t);
    const double g = nu.dist + step;
    if (g < n.dist) push(w, n, g, u);
  };

  while (!queue_.empty()) {
    const Queue::Entry top = queue_.pop();
    const int u = top.node;
    if (nodes_[u].closed == query_) continue;
    // The estimate is admissible and consistent, so popped estimates never
    // decrease: every path not found yet is at least this long.
    if (top.f > max_length) {
      last_lower_bound_ = top.f;
      return std::nullopt;
    }
    nodes_[u].closed = query_;
    ++settled_;
    if (u == goal) {
      VirtualPath path;
      for (int x = goal; x != -1; x = nodes_[x].parent) path.nodes.push_back(x);
      std::reverse(path.nodes.begin(), path.nodes.end());
      for (size_t i = 0; i + 1 < path.nodes.size(); ++i)
        path.length += (embedding.node_position(path.nodes[i + 1]) -
                        embedding.node_position(path.nodes[i])).norm();
      last_lower_bound_ = path.length;
      return path;
    }
    const NodeState& nu = nodes_[u];
    const int i = VirtualNode::index(u);
    if (VirtualNode::is_vertex(u)) {
      const int start = mesh.out_halfedge(i);
      int h = start;
      do {
        if (embedding.path_on_edge(RefinableMesh::edge_of(h)) == -1)
          relax(u, nu, VirtualNode::of_vertex(mesh.to_vertex(h)));
        if (!mesh.is_boundary_halfedge(h))
          relax(u, nu, VirtualNode::of_edge(RefinableMesh::edge_of(mesh.next(h))));
        h = mesh.cw_rotated(h);
      } while (h != start);
    } else {
      for (int side = 0; side < 2; ++side) {
        const int h = RefinableMesh::halfedge_of(i, side);
        if (mesh.is_boundary_halfedge(h)) continue;
        const int n = mesh.next(h), p = mesh.prev(h);
        relax(u, nu, VirtualNode::of_vertex(mesh.to_vertex(n)));
        relax(u, nu, VirtualNode::of_edge(RefinableMesh::edge_of(n)));
        relax(u, nu, VirtualNode::of_edge(RefinableMesh::edge_of(p)));
      }
    }
  }
  last_lower_bound_ = std::numeric_limits<double>::infinity();
  return std::nullopt;
}

}  // namespace embed
