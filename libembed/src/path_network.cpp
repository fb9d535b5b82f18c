#include "embed/path_network.hpp"

#include "embed/patches.hpp"

#include <algorithm>

namespace embed {

bool PathNetwork::is_complete() const {
  return std::none_of(paths.begin(), paths.end(), [](const auto& p) { return p.empty(); });
}

double PathNetwork::path_length(int l_e) const {
  const auto& path = paths[l_e];
  double length = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) length += (mesh.position(path[i + 1]) - mesh.position(path[i])).norm();
  return length;
}

double PathNetwork::total_length() const {
  double length = 0;
  for (size_t l_e = 0; l_e < paths.size(); ++l_e) length += path_length(static_cast<int>(l_e));
  return length;
}

std::vector<int> PathNetwork::oriented_path(OpenMesh::HalfedgeHandle l_h) const {
  std::vector<int> path = paths[layout->edge_handle(l_h).idx()];
  if (l_h.idx() % 2 == 1) std::reverse(path.begin(), path.end());
  return path;
}

std::vector<int> PathNetwork::patch_boundary(int l_f, std::vector<int>* corner_index) const {
  std::vector<int> loop;
  if (corner_index) corner_index->clear();
  for (auto l_h : layout->fh_range(layout->face_handle(l_f))) {
    if (corner_index) corner_index->push_back(static_cast<int>(loop.size()));
    const auto path = oriented_path(l_h);
    loop.insert(loop.end(), path.begin(), path.end() - 1);  // the end is the next side's start
  }
  return loop;
}

std::vector<char> PathNetwork::vertices_on_paths() const {
  std::vector<char> on(mesh.num_vertices(), 0);
  for (const auto& path : paths)
    for (int v : path) on[v] = 1;
  for (int v : landmarks) on[v] = 1;
  return on;
}

std::vector<char> PathNetwork::edges_on_paths() const {
  std::vector<char> on(mesh.num_edges(), 0);
  for (const auto& path : paths)
    for (size_t i = 0; i + 1 < path.size(); ++i)
      on[RefinableMesh::edge_of(mesh.find_halfedge(path[i], path[i + 1]))] = 1;
  return on;
}

PathNetwork make_path_network(const Embedding& embedding) {
  PathNetwork network;
  network.layout = &embedding.layout();
  network.mesh = embedding.mesh();
  network.landmarks = embedding.landmarks();
  for (int l_e = 0; l_e < embedding.num_layout_edges(); ++l_e) network.paths.push_back(embedding.path(l_e));
  network.face_patch = embedding.is_complete() ? compute_patches(embedding).face_patch
                                               : std::vector<int>(embedding.mesh().num_faces(), -1);
  return network;
}

}  // namespace embed
