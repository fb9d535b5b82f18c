#pragma once
// The sides of a layout's faces: chains of layout edges between corners,
// through vertices of valence 2 (which are not corners: a face whose sides
// are subdivided, as in the Bunny layout, is still a quad). Numbered in the
// order of their first halfedge, so that a layout without valence-2
// vertices has chain e = edge e.
#include "embed/layout.hpp"

#include <vector>

namespace quad::detail {

inline bool is_corner(const embed::LayoutMesh& layout, OpenMesh::VertexHandle v) {
  return layout.is_boundary(v) || layout.valence(v) != 2;
}

struct SideChains {
  std::vector<std::vector<OpenMesh::HalfedgeHandle>> halfedges;  ///< per chain, in order, corner to corner
  std::vector<int> chain_of_halfedge;  ///< both halfedges of every edge
  std::vector<char> forward;           ///< the halfedge runs along its chain's direction
};

inline SideChains side_chains(const embed::LayoutMesh& layout) {
  SideChains s;
  s.chain_of_halfedge.assign(layout.n_halfedges(), -1);
  s.forward.assign(layout.n_halfedges(), 0);
  for (auto l_h : layout.halfedges()) {
    if (s.chain_of_halfedge[l_h.idx()] != -1 || !is_corner(layout, layout.from_vertex_handle(l_h))) continue;
    std::vector<OpenMesh::HalfedgeHandle> chain;
    auto h = OpenMesh::HalfedgeHandle(l_h);
    while (true) {
      chain.push_back(h);
      const auto v = layout.to_vertex_handle(h);
      if (is_corner(layout, v)) break;
      OpenMesh::HalfedgeHandle next;  // valence 2: on along the other edge
      for (auto g : layout.voh_range(v))
        if (g != layout.opposite_halfedge_handle(h)) next = g;
      h = next;
    }
    const int id = static_cast<int>(s.halfedges.size());
    for (auto g : chain) {
      s.chain_of_halfedge[g.idx()] = id;
      s.forward[g.idx()] = 1;
      s.chain_of_halfedge[layout.opposite_halfedge_handle(g).idx()] = id;
    }
    s.halfedges.push_back(std::move(chain));
  }
  return s;
}

/// Numbers for the pieces a quad layout's sides are cut into, shared by the
/// count solver and the split (quad_layout_refinement.hpp): a whole chain c,
/// half h (0 from the chain's start) of a chain split at one point, and the
/// spoke of a split face f from its centre to the split point of its k-th
/// side (sides in the face's halfedge order, from its first corner).
struct PieceIds {
  PieceIds(const embed::LayoutMesh& layout, const SideChains& sides)
      : num_chains(static_cast<int>(sides.halfedges.size())) {
    int next = 3 * num_chains;
    for (auto f : layout.faces()) {
      first_spoke.push_back(next);
      for (auto h : layout.fh_range(f)) next += is_corner(layout, layout.from_vertex_handle(h));
    }
    count = next;
  }
  int whole(int chain) const { return chain; }
  int half(int chain, int h) const { return num_chains + 2 * chain + h; }
  int spoke(int face, int k) const { return first_spoke[face] + k; }
  int num_chains;
  std::vector<int> first_spoke;
  int count = 0;  ///< all ids are below this
};

}  // namespace quad::detail
