#pragma once
// A (partial) embedding of a layout into a target mesh (Sec. 3, 3.3):
// layout vertices -> target vertices, layout edges -> chains of target edges.
// Paths are inserted as sequences of virtual nodes (target vertices and edge
// midpoints); insertion materialises midpoints by edge splits and can be
// undone exactly, in LIFO order.
#include "embed/layout.hpp"
#include "embed/refinable_mesh.hpp"

#include <vector>

namespace embed {

/// A node of the virtual graph searched for paths: target vertex v is 2v,
/// the midpoint of target edge e is 2e+1. Stable under refinement.
struct VirtualNode {
  static int of_vertex(int t_v) { return 2 * t_v; }
  static int of_edge(int t_e) { return 2 * t_e + 1; }
  static bool is_vertex(int node) { return (node & 1) == 0; }
  static int index(int node) { return node >> 1; }
};

/// A path over virtual nodes from the landmark at from_vertex(halfedge 0 of
/// the layout edge) to the landmark at its to_vertex.
struct VirtualPath {
  std::vector<int> nodes;
  double length = 0;  ///< Euclidean length along the nodes
};

class Embedding {
public:
  /// @param landmarks target vertex of each layout vertex (distinct, interior).
  Embedding(const LayoutMesh& layout, RefinableMesh target, std::vector<int> landmarks);

  const LayoutMesh& layout() const { return *layout_; }
  const RefinableMesh& mesh() const { return mesh_; }
  int num_layout_edges() const { return static_cast<int>(paths_.size()); }

  int landmark(int l_v) const { return landmarks_[l_v]; }
  const std::vector<int>& landmarks() const { return landmarks_; }
  /// Layout vertex at target vertex t_v, or -1.
  int layout_vertex_at(int t_v) const { return t_vertex_landmark_[t_v]; }
  /// Layout edge whose path passes through the interior of t_v, or -1.
  int path_through_vertex(int t_v) const { return t_vertex_path_[t_v]; }
  /// Layout edge whose path runs along t_e, or -1.
  int path_on_edge(int t_e) const { return t_edge_path_[t_e]; }

  bool is_embedded(int l_e) const { return !paths_[l_e].empty(); }
  /// Target vertices of the path of l_e, from landmark(from) to landmark(to)
  /// of its halfedge 0; empty if not embedded.
  const std::vector<int>& path(int l_e) const { return paths_[l_e]; }
  double path_length(int l_e) const { return lengths_[l_e]; }
  double cost() const { return cost_; }
  int num_embedded() const { return static_cast<int>(sequence_.size()); }
  bool is_complete() const { return num_embedded() == num_layout_edges(); }
  /// Layout edges in insertion order.
  const std::vector<int>& insertion_sequence() const { return sequence_; }

  /// A layout edge and the virtual path it was inserted with. Replaying a
  /// list of insertions, in order, on a fresh embedding of the same target
  /// reproduces this embedding exactly.
  struct Insertion {
    int l_edge;
    VirtualPath path;
  };
  std::vector<Insertion> insertions() const;
  /// The most recent insertion. @pre num_embedded() > 0
  const Insertion& last_insertion() const { return records_.back().insertion; }

  /// Nodes next to landmark(from(l_h)) through which a path of the layout
  /// halfedge l_h may leave it without violating the cyclic order (all ring
  /// nodes when no incident edge is embedded). Blocked nodes are included;
  /// the search rejects them.
  std::vector<int> allowed_ring_nodes(OpenMesh::HalfedgeHandle l_h) const;
  /// Target halfedge along which the embedded path of l_h leaves landmark(from(l_h)).
  int outgoing_path_halfedge(OpenMesh::HalfedgeHandle l_h) const;
  /// Ring of a target vertex in counter-clockwise order, starting at
  /// out_halfedge(t_v): vertex node of to(h), then midpoint of the edge
  /// opposite t_v in face(h), for each outgoing h.
  std::vector<int> ring_nodes(int t_v) const;

  /// Whether a path may use this node (not a foreign landmark, not on an
  /// embedded path, not on the target boundary). Landmarks count as blocked.
  bool is_node_free(int node) const { return !node_blocked_[node]; }
  /// Whether `path` is a valid extension for l_e in the current state:
  /// right endpoints and sectors, free and distinct nodes, neighbouring
  /// steps, no two steps in one face.
  bool is_valid_path(int l_e, const VirtualPath& path) const;

  /// Inserts a path for unembedded l_e, splitting the edges whose midpoints it uses.
  void insert_path(int l_e, const VirtualPath& path);
  /// Removes the most recently inserted path and its edge splits.
  void undo_last();

  /// Face whose interior the step between neighbouring nodes a and b
  /// crosses, or kInvalid for a step along an edge.
  int step_face(int a, int b) const;
  /// Whether two steps of the path cross one face. Any two such steps
  /// without a common node cross each other, so a path that does can not be
  /// materialised; Euclidean shortest paths never do.
  bool crosses_itself(const VirtualPath& path) const;

  /// Position of a virtual node on the current mesh.
  Eigen::Vector3d node_position(int node) const;

private:
  struct InsertionRecord {
    Insertion insertion;
    int splits_before;
  };
  const LayoutMesh* layout_;
  RefinableMesh mesh_;
  std::vector<int> landmarks_;
  std::vector<int> t_vertex_landmark_, t_vertex_path_, t_edge_path_;
  /// Per virtual node: landmark, on a path, or on the boundary. Derived from
  /// the arrays above; kept because the path search asks for every step.
  std::vector<unsigned char> node_blocked_;
  void size_node_flags();
  std::vector<std::vector<int>> paths_;
  std::vector<double> lengths_;
  std::vector<int> sequence_;
  std::vector<InsertionRecord> records_;
  double cost_ = 0;
};

}  // namespace embed
