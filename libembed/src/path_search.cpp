#include "embed/path_search.hpp"

#include <algorithm>
#include <cassert>
#include <functional>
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
  heap_.clear();
  auto push = [&](int node, const Eigen::Vector3d& pos, double g, int parent) {
    NodeState& n = nodes_[node];
    n.dist = g;
    n.parent = parent;
    n.reached = query_;
    heap_.push_back({g + (pos - goal_pos).norm(), node});
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  };
  push(source, mesh.position(t_s), 0.0, -1);

  auto relax = [&](int u, const Eigen::Vector3d& u_pos, int w) {
    if (w == goal) {
      if (!contains(arrive_through, u)) return;
    } else if (!embedding.is_node_free(w)) {
      return;
    }
    if (u == source && !contains(leave_through, w)) return;
    const NodeState& n = nodes_[w];
    if (n.closed == query_) return;
    const Eigen::Vector3d w_pos = embedding.node_position(w);
    double step = (w_pos - u_pos).norm();
    if (weight) step *= weight->factor(embedding, w, t_s, t_t);
    const double g = nodes_[u].dist + step;
    if (n.reached != query_ || g < n.dist) push(w, w_pos, g, u);
  };

  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const HeapEntry top = heap_.back();
    heap_.pop_back();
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
    const Eigen::Vector3d u_pos = embedding.node_position(u);
    const int i = VirtualNode::index(u);
    if (VirtualNode::is_vertex(u)) {
      const int start = mesh.out_halfedge(i);
      int h = start;
      do {
        if (embedding.path_on_edge(RefinableMesh::edge_of(h)) == -1)
          relax(u, u_pos, VirtualNode::of_vertex(mesh.to_vertex(h)));
        if (!mesh.is_boundary_halfedge(h))
          relax(u, u_pos, VirtualNode::of_edge(RefinableMesh::edge_of(mesh.next(h))));
        h = mesh.cw_rotated(h);
      } while (h != start);
    } else {
      for (int side = 0; side < 2; ++side) {
        const int h = RefinableMesh::halfedge_of(i, side);
        if (mesh.is_boundary_halfedge(h)) continue;
        const int n = mesh.next(h), p = mesh.prev(h);
        relax(u, u_pos, VirtualNode::of_vertex(mesh.to_vertex(n)));
        relax(u, u_pos, VirtualNode::of_edge(RefinableMesh::edge_of(n)));
        relax(u, u_pos, VirtualNode::of_edge(RefinableMesh::edge_of(p)));
      }
    }
  }
  last_lower_bound_ = std::numeric_limits<double>::infinity();
  return std::nullopt;
}

}  // namespace embed
