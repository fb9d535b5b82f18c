#include "embed/path_search.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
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

// A bucket queue: A* with a consistent estimate pops nondecreasing f, so
// entries are binned by f in steps of a small fraction of the start's
// estimate and only the current bin is searched for its least (f, node).
// Binning is monotone in f, so pops come in the same order as from a heap;
// an f below the current bin (by rounding) joins the current bin.
void PathSearch::Queue::reset(double f0) {
  for (int k = current_; k <= used_; ++k) buckets_[k].clear();
  f0_ = f0;
  width_ = std::max(f0, std::numeric_limits<double>::min()) / kBucketsPerStart;
  current_ = 0;
  used_ = -1;
  size_ = 0;
}

void PathSearch::Queue::push(Entry x) {
  const double k = std::floor((x.f - f0_) / width_);
  const int b = std::max(current_, static_cast<int>(std::min(k, static_cast<double>(kMaxBuckets - 1))));
  if (b >= static_cast<int>(buckets_.size())) buckets_.resize(b + 1);
  buckets_[b].push_back(x);
  used_ = std::max(used_, b);
  ++size_;
}

PathSearch::Queue::Entry PathSearch::Queue::pop() {
  while (buckets_[current_].empty()) ++current_;
  std::vector<Entry>& b = buckets_[current_];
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
  queue_.reset((mesh.position(t_s) - goal_pos).norm());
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
