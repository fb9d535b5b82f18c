#pragma once
// The result of an embedding as plain data: the refined target, and each
// layout edge as a chain of its vertices. Unlike Embedding it may be cut
// anywhere (smoothing re-traces paths across triangles), so everything after
// the embedding search -- smoothing, quad meshing, maps, the writers --
// works on this.
#include "embed/embedding.hpp"

#include <vector>

namespace embed {

struct PathNetwork {
  const LayoutMesh* layout = nullptr;
  RefinableMesh mesh;
  std::vector<int> landmarks;           ///< mesh vertex per layout vertex
  std::vector<std::vector<int>> paths;  ///< per layout edge: from(halfedge 0) .. to(halfedge 0); empty if not embedded
  /// Layout face per mesh face; -1 outside a disk layout, and everywhere
  /// while the embedding is incomplete.
  std::vector<int> face_patch;

  const LayoutMesh& layout_mesh() const { return *layout; }
  bool is_complete() const;
  double path_length(int l_e) const;
  double total_length() const;
  /// Mesh vertices of the path of layout halfedge l_h, from its start to its end.
  std::vector<int> oriented_path(OpenMesh::HalfedgeHandle l_h) const;
  /// The boundary of the patch of layout face l_f, counter-clockwise (the
  /// patch on its left): the paths of the face's halfedges in OpenMesh
  /// order, each without its last vertex; `corner_index`, if given, receives
  /// where each halfedge's path starts in the loop.
  std::vector<int> patch_boundary(int l_f, std::vector<int>* corner_index = nullptr) const;
  /// Per mesh vertex: on some path or at a landmark.
  std::vector<char> vertices_on_paths() const;
  /// Per mesh edge: part of some path.
  std::vector<char> edges_on_paths() const;
};

/// Copies the embedding's current state (patches only when it is complete).
PathNetwork make_path_network(const Embedding& embedding);
/// The network points at the embedding's layout: a temporary would dangle.
PathNetwork make_path_network(Embedding&&) = delete;

}  // namespace embed
