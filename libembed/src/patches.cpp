#include "embed/patches.hpp"

#include <algorithm>
#include <cassert>
#include <set>

namespace embed {

Patches compute_patches(const Embedding& embedding) {
  assert(embedding.is_complete());
  const RefinableMesh& mesh = embedding.mesh();
  const LayoutMesh& layout = embedding.layout();
  Patches patches;
  patches.face_patch.assign(mesh.num_faces(), -1);
  std::vector<int> stack;
  for (auto l_f : layout.faces()) {
    // The patch lies to the left of the face's halfedges: seed it with the
    // target face left of the path leaving the start of one of them.
    const auto l_h = layout.halfedge_handle(l_f);
    const int seed = mesh.face(embedding.outgoing_path_halfedge(l_h));
    if (patches.face_patch[seed] != -1) continue;  // reported by check_patches
    patches.face_patch[seed] = l_f.idx();
    stack.push_back(seed);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      int h = mesh.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
        if (embedding.path_on_edge(RefinableMesh::edge_of(h)) != -1) continue;
        const int g = mesh.face(RefinableMesh::twin(h));
        if (g == RefinableMesh::kInvalid || patches.face_patch[g] != -1) continue;
        patches.face_patch[g] = l_f.idx();
        stack.push_back(g);
      }
    }
  }
  return patches;
}

std::vector<std::string> check_patches(const Embedding& embedding, const Patches& patches) {
  const RefinableMesh& mesh = embedding.mesh();
  const LayoutMesh& layout = embedding.layout();
  std::vector<std::string> problems;
  const int num_layout_faces = static_cast<int>(layout.n_faces());
  std::vector<std::vector<int>> faces_of(num_layout_faces);
  int unassigned = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int p = patches.face_patch[f];
    if (p < 0) ++unassigned;
    else faces_of[p].push_back(f);
  }
  const bool layout_is_disk = std::any_of(layout.halfedges_begin(), layout.halfedges_end(),
                                          [&](auto h) { return layout.is_boundary(h); });
  if (!layout_is_disk && unassigned > 0)
    problems.push_back(std::to_string(unassigned) + " target faces belong to no patch");
  for (int p = 0; p < num_layout_faces; ++p) {
    const auto& faces = faces_of[p];
    if (faces.empty()) {
      problems.push_back("layout face " + std::to_string(p) + " has no patch (shares one with another face)");
      continue;
    }
    std::set<int> vertices, edges, boundary;
    for (int f : faces) {
      int h = mesh.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
        vertices.insert(mesh.to_vertex(h));
        const int e = RefinableMesh::edge_of(h);
        edges.insert(e);
        const int g = mesh.face(RefinableMesh::twin(h));
        if (g == RefinableMesh::kInvalid || patches.face_patch[g] != p) boundary.insert(e);
      }
    }
    const int euler = static_cast<int>(vertices.size()) - static_cast<int>(edges.size()) +
                      static_cast<int>(faces.size());
    if (euler != 1)
      problems.push_back("patch of layout face " + std::to_string(p) +
                         " is not a disk (Euler characteristic " + std::to_string(euler) + ")");
    std::set<int> expected;
    for (auto l_h : layout.fh_range(layout.face_handle(p))) {
      const auto& path = embedding.path(layout.edge_handle(l_h).idx());
      for (size_t i = 0; i + 1 < path.size(); ++i)
        expected.insert(RefinableMesh::edge_of(mesh.find_halfedge(path[i], path[i + 1])));
    }
    if (boundary != expected)
      problems.push_back("patch of layout face " + std::to_string(p) +
                         " is not bounded by exactly the paths of its layout edges");
  }
  return problems;
}

bool has_valid_patches(const Embedding& embedding) {
  return check_patches(embedding, compute_patches(embedding)).empty();
}

}  // namespace embed
