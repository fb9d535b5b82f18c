#include "embed/embedding.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace embed {

namespace {
constexpr int kNone = -1;
}

Embedding::Embedding(const LayoutMesh& layout, RefinableMesh target, std::vector<int> landmarks)
    : layout_(&layout), mesh_(std::move(target)), landmarks_(std::move(landmarks)) {
  assert(static_cast<int>(landmarks_.size()) == static_cast<int>(layout.n_vertices()));
  t_vertex_landmark_.assign(mesh_.num_vertices(), kNone);
  t_vertex_path_.assign(mesh_.num_vertices(), kNone);
  t_edge_path_.assign(mesh_.num_edges(), kNone);
  size_node_flags();
  for (int l_v = 0; l_v < static_cast<int>(landmarks_.size()); ++l_v) {
    t_vertex_landmark_[landmarks_[l_v]] = l_v;
    node_blocked_[VirtualNode::of_vertex(landmarks_[l_v])] = 1;
  }
  for (int v = 0; v < mesh_.num_vertices(); ++v)
    if (mesh_.is_boundary_vertex(v)) node_blocked_[VirtualNode::of_vertex(v)] = 1;
  for (int e = 0; e < mesh_.num_edges(); ++e)
    if (mesh_.is_boundary_edge(e)) node_blocked_[VirtualNode::of_edge(e)] = 1;
  paths_.resize(layout.n_edges());
  lengths_.assign(layout.n_edges(), 0.0);
}

int Embedding::step_face(int a, int b) const {
  if (VirtualNode::is_vertex(a) && VirtualNode::is_vertex(b)) return RefinableMesh::kInvalid;
  if (VirtualNode::is_vertex(a)) std::swap(a, b);
  const int e = VirtualNode::index(a);
  for (int side = 0; side < 2; ++side) {
    const int h = RefinableMesh::halfedge_of(e, side);
    if (mesh_.is_boundary_halfedge(h)) continue;
    if (VirtualNode::is_vertex(b)) {
      if (VirtualNode::of_vertex(mesh_.to_vertex(mesh_.next(h))) == b) return mesh_.face(h);
    } else {
      const int eb = VirtualNode::index(b);
      if (RefinableMesh::edge_of(mesh_.next(h)) == eb || RefinableMesh::edge_of(mesh_.prev(h)) == eb)
        return mesh_.face(h);
    }
  }
  return RefinableMesh::kInvalid;
}

bool Embedding::crosses_itself(const VirtualPath& path) const {
  std::vector<int> faces;
  for (size_t i = 0; i + 1 < path.nodes.size(); ++i) {
    const int f = step_face(path.nodes[i], path.nodes[i + 1]);
    if (f != RefinableMesh::kInvalid) faces.push_back(f);
  }
  std::sort(faces.begin(), faces.end());
  return std::adjacent_find(faces.begin(), faces.end()) != faces.end();
}

Eigen::Vector3d Embedding::node_position(int node) const {
  const int i = VirtualNode::index(node);
  return VirtualNode::is_vertex(node) ? mesh_.position(i) : mesh_.edge_midpoint(i);
}

void Embedding::size_node_flags() {
  node_blocked_.resize(2 * static_cast<size_t>(std::max(mesh_.num_vertices(), mesh_.num_edges())) + 2, 0);
}

std::vector<int> Embedding::ring_nodes(int t_v) const {
  std::vector<int> ring;
  const int start = mesh_.out_halfedge(t_v);
  int h = start;
  do {
    ring.push_back(VirtualNode::of_vertex(mesh_.to_vertex(h)));
    if (!mesh_.is_boundary_halfedge(h))
      ring.push_back(VirtualNode::of_edge(RefinableMesh::edge_of(mesh_.next(h))));
    h = mesh_.ccw_rotated(h);
  } while (h != start);
  return ring;
}

int Embedding::outgoing_path_halfedge(OpenMesh::HalfedgeHandle l_h) const {
  const int l_e = layout_->edge_handle(l_h).idx();
  const auto& p = paths_[l_e];
  assert(p.size() >= 2);
  const bool forward = layout_->halfedge_handle(layout_->edge_handle(l_h), 0) == l_h;
  const int a = forward ? p[0] : p[p.size() - 1];
  const int b = forward ? p[1] : p[p.size() - 2];
  return mesh_.find_halfedge(a, b);
}

std::vector<int> Embedding::allowed_ring_nodes(OpenMesh::HalfedgeHandle l_h) const {
  const int t_s = landmarks_[layout_->from_vertex_handle(l_h).idx()];
  auto embedded = [&](OpenMesh::HalfedgeHandle h) {
    return is_embedded(layout_->edge_handle(h).idx());
  };
  // Nearest embedded neighbours clockwise (e_prev) and counter-clockwise (e_next).
  OpenMesh::HalfedgeHandle l_prev = layout_->cw_rotated_halfedge_handle(l_h);
  while (l_prev != l_h && !embedded(l_prev)) l_prev = layout_->cw_rotated_halfedge_handle(l_prev);
  if (l_prev == l_h) return ring_nodes(t_s);
  OpenMesh::HalfedgeHandle l_next = layout_->ccw_rotated_halfedge_handle(l_h);
  while (!embedded(l_next)) l_next = layout_->ccw_rotated_halfedge_handle(l_next);

  const int t_prev = outgoing_path_halfedge(l_prev);
  const int t_next = outgoing_path_halfedge(l_next);
  std::vector<int> allowed;
  int h = t_prev;
  for (;;) {
    // Landmarks are interior vertices, so every outgoing halfedge has a face.
    allowed.push_back(VirtualNode::of_edge(RefinableMesh::edge_of(mesh_.next(h))));
    h = mesh_.ccw_rotated(h);
    if (h == t_next) break;
    allowed.push_back(VirtualNode::of_vertex(mesh_.to_vertex(h)));
  }
  return allowed;
}

bool Embedding::is_valid_path(int l_e, const VirtualPath& path) const {
  if (is_embedded(l_e) || path.nodes.size() < 2) return false;
  const auto l_h = layout_->halfedge_handle(layout_->edge_handle(l_e), 0);
  const int s = VirtualNode::of_vertex(landmarks_[layout_->from_vertex_handle(l_h).idx()]);
  const int t = VirtualNode::of_vertex(landmarks_[layout_->to_vertex_handle(l_h).idx()]);
  const auto& n = path.nodes;
  if (n.front() != s || n.back() != t) return false;
  for (size_t i = 1; i + 1 < n.size(); ++i)
    if (!is_node_free(n[i])) return false;
  std::vector<int> sorted(n.begin(), n.end());
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  auto contains = [](const std::vector<int>& v, int x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  if (!contains(allowed_ring_nodes(l_h), n[1])) return false;
  if (!contains(allowed_ring_nodes(layout_->opposite_halfedge_handle(l_h)), n[n.size() - 2]))
    return false;
  // Consecutive nodes must be neighbours in the virtual graph of this mesh:
  // an edge between two vertices, otherwise a face both lie on.
  for (size_t i = 0; i + 1 < n.size(); ++i) {
    const int a = n[i], b = n[i + 1];
    const bool along_edge = VirtualNode::is_vertex(a) && VirtualNode::is_vertex(b);
    if (along_edge ? mesh_.find_halfedge(VirtualNode::index(a), VirtualNode::index(b)) == RefinableMesh::kInvalid
                   : step_face(a, b) == RefinableMesh::kInvalid)
      return false;
  }
  return !crosses_itself(path);
}

void Embedding::insert_path(int l_e, const VirtualPath& path) {
  assert(!is_embedded(l_e));
  if (crosses_itself(path)) throw std::logic_error("insert_path: path crosses itself inside a triangle");
  records_.push_back({{l_e, path}, mesh_.num_splits()});
  std::vector<int> vertices;
  vertices.reserve(path.nodes.size());
  for (int node : path.nodes) {
    if (VirtualNode::is_vertex(node)) {
      vertices.push_back(VirtualNode::index(node));
      continue;
    }
    const int v = mesh_.split_edge(VirtualNode::index(node));
    t_vertex_landmark_.push_back(kNone);
    t_vertex_path_.push_back(kNone);
    t_edge_path_.resize(mesh_.num_edges(), kNone);
    size_node_flags();
    vertices.push_back(v);
  }
  double length = 0;
  for (size_t i = 0; i + 1 < vertices.size(); ++i) {
    const int h = mesh_.find_halfedge(vertices[i], vertices[i + 1]);
    if (h == RefinableMesh::kInvalid)
      throw std::logic_error("insert_path: path nodes are not adjacent after refinement");
    t_edge_path_[RefinableMesh::edge_of(h)] = l_e;
    node_blocked_[VirtualNode::of_edge(RefinableMesh::edge_of(h))] = 1;
    length += mesh_.edge_length(RefinableMesh::edge_of(h));
  }
  for (size_t i = 1; i + 1 < vertices.size(); ++i) {
    t_vertex_path_[vertices[i]] = l_e;
    node_blocked_[VirtualNode::of_vertex(vertices[i])] = 1;
  }
  paths_[l_e] = std::move(vertices);
  lengths_[l_e] = length;
  cost_ += length;
  sequence_.push_back(l_e);
}

std::vector<Embedding::Insertion> Embedding::insertions() const {
  std::vector<Insertion> out;
  out.reserve(records_.size());
  for (const auto& r : records_) out.push_back(r.insertion);
  return out;
}

void Embedding::undo_last() {
  assert(!records_.empty());
  const int l_e = records_.back().insertion.l_edge;
  const int splits_before = records_.back().splits_before;
  records_.pop_back();
  sequence_.pop_back();
  auto& p = paths_[l_e];
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const int e = RefinableMesh::edge_of(mesh_.find_halfedge(p[i], p[i + 1]));
    t_edge_path_[e] = kNone;
    node_blocked_[VirtualNode::of_edge(e)] = 0;  // path edges are interior edges
  }
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    t_vertex_path_[p[i]] = kNone;
    node_blocked_[VirtualNode::of_vertex(p[i])] = 0;  // neither landmark nor boundary
  }
  p.clear();
  lengths_[l_e] = 0;
  // Re-summed in insertion order so that undo restores the cost bit for bit.
  cost_ = 0;
  for (int l : sequence_) cost_ += lengths_[l];
  while (mesh_.num_splits() > splits_before) mesh_.undo_split();
  t_vertex_landmark_.resize(mesh_.num_vertices());
  t_vertex_path_.resize(mesh_.num_vertices());
  t_edge_path_.resize(mesh_.num_edges());
  // Flags of removed elements are all clear again: a split creates interior
  // elements only, and the path's own were just cleared above.
}

}  // namespace embed
