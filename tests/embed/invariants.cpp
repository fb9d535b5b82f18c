#include "invariants.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace embed::testing {

namespace {
std::pair<int, int> undirected(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

std::set<std::pair<int, int>> mesh_edges(const RefinableMesh& mesh) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto v = mesh.face_vertices(f);
    for (int k = 0; k < 3; ++k) edges.insert(undirected(v[k], v[(k + 1) % 3]));
  }
  return edges;
}
}  // namespace

std::vector<std::string> check_paths(const PathNetwork& net) {
  std::vector<std::string> problems;
  const RefinableMesh& mesh = net.mesh;
  const LayoutMesh& layout = net.layout_mesh();
  const auto edges = mesh_edges(mesh);
  std::map<int, int> interior_uses;
  std::set<int> landmark_set(net.landmarks.begin(), net.landmarks.end());
  for (auto l_e : layout.edges()) {
    const auto& p = net.paths[l_e.idx()];
    if (p.empty()) continue;
    const auto h = layout.halfedge_handle(l_e, 0);
    const std::string name = "layout edge " + std::to_string(l_e.idx());
    if (p.front() != net.landmarks[layout.from_vertex_handle(h).idx()] ||
        p.back() != net.landmarks[layout.to_vertex_handle(h).idx()])
      problems.push_back(name + ": path does not join its landmarks");
    for (size_t i = 0; i + 1 < p.size(); ++i)
      if (!edges.count(undirected(p[i], p[i + 1])))
        problems.push_back(name + ": consecutive path vertices are not a mesh edge");
    for (size_t i = 1; i + 1 < p.size(); ++i) {
      ++interior_uses[p[i]];
      if (landmark_set.count(p[i])) problems.push_back(name + ": passes through a landmark");
    }
  }
  for (auto [v, uses] : interior_uses)
    if (uses > 1) problems.push_back("target vertex " + std::to_string(v) + " is on several paths");

  // Cyclic order: directions of the first segments, projected to the
  // tangent plane at the landmark, sorted by angle, must follow the layout's
  // counter-clockwise rotation.
  std::vector<Eigen::Vector3d> vertex_normal(mesh.num_vertices(), Eigen::Vector3d::Zero());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto v = mesh.face_vertices(f);
    const Eigen::Vector3d n =
        (mesh.position(v[1]) - mesh.position(v[0])).cross(mesh.position(v[2]) - mesh.position(v[0]));
    for (int k = 0; k < 3; ++k) vertex_normal[v[k]] += n;
  }
  for (auto l_v : layout.vertices()) {
    const int t_v = net.landmarks[l_v.idx()];
    const Eigen::Vector3d n = vertex_normal[t_v].normalized();
    Eigen::Vector3d u = n.unitOrthogonal();
    const Eigen::Vector3d w = n.cross(u);
    std::vector<std::pair<double, int>> by_angle;
    std::vector<int> layout_order;
    for (auto l_h : layout.voh_ccw_range(l_v)) {
      const int l_e = layout.edge_handle(l_h).idx();
      const auto& p = net.paths[l_e];
      if (p.empty()) continue;
      const int next = p.front() == t_v ? p[1] : p[p.size() - 2];
      const Eigen::Vector3d d = mesh.position(next) - mesh.position(t_v);
      by_angle.push_back({std::atan2(d.dot(w), d.dot(u)), l_e});
      layout_order.push_back(l_e);
    }
    std::sort(by_angle.begin(), by_angle.end());
    std::vector<int> target_order;
    for (auto [angle, l_e] : by_angle) target_order.push_back(l_e);
    if (target_order.empty()) continue;
    auto it = std::find(layout_order.begin(), layout_order.end(), target_order.front());
    std::rotate(layout_order.begin(), it, layout_order.end());
    if (layout_order != target_order)
      problems.push_back("layout vertex " + std::to_string(l_v.idx()) +
                         ": cyclic order of paths differs from the layout");
  }
  return problems;
}

double recomputed_cost(const PathNetwork& net) {
  double cost = 0;
  for (int l_e = 0; l_e < static_cast<int>(net.paths.size()); ++l_e) {
    const auto& p = net.paths[l_e];
    for (size_t i = 0; i + 1 < p.size(); ++i)
      cost += (net.mesh.position(p[i + 1]) - net.mesh.position(p[i])).norm();
  }
  return cost;
}

Regions face_regions(const PathNetwork& net) {
  const RefinableMesh& mesh = net.mesh;
  std::set<std::pair<int, int>> cut;
  for (int l_e = 0; l_e < static_cast<int>(net.paths.size()); ++l_e) {
    const auto& p = net.paths[l_e];
    for (size_t i = 0; i + 1 < p.size(); ++i) cut.insert(undirected(p[i], p[i + 1]));
  }
  std::map<std::pair<int, int>, std::vector<int>> faces_of_edge;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto v = mesh.face_vertices(f);
    for (int k = 0; k < 3; ++k) faces_of_edge[undirected(v[k], v[(k + 1) % 3])].push_back(f);
  }
  std::vector<int> region(mesh.num_faces(), -1);
  Regions result;
  for (int seed = 0; seed < mesh.num_faces(); ++seed) {
    if (region[seed] >= 0) continue;
    const int r = result.count++;
    std::vector<int> stack = {seed};
    region[seed] = r;
    std::set<int> verts;
    std::set<std::pair<int, int>> edges;
    int faces = 0;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      ++faces;
      const auto v = mesh.face_vertices(f);
      for (int k = 0; k < 3; ++k) {
        const auto e = undirected(v[k], v[(k + 1) % 3]);
        verts.insert(v[k]);
        edges.insert(e);
        if (cut.count(e)) continue;
        for (int g : faces_of_edge[e])
          if (region[g] < 0) {
            region[g] = r;
            stack.push_back(g);
          }
      }
    }
    result.euler.push_back(static_cast<int>(verts.size()) - static_cast<int>(edges.size()) + faces);
  }
  return result;
}

bool sectors_share_region(const Embedding& embedding, int l_e) {
  const RefinableMesh& mesh = embedding.mesh();
  const LayoutMesh& layout = embedding.layout();
  // Regions of faces, separated by path edges.
  std::vector<int> region(mesh.num_faces(), -1);
  int count = 0;
  for (int seed = 0; seed < mesh.num_faces(); ++seed) {
    if (region[seed] >= 0) continue;
    std::vector<int> stack = {seed};
    region[seed] = count;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      int h = mesh.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
        if (embedding.path_on_edge(RefinableMesh::edge_of(h)) >= 0) continue;
        const int g = mesh.face(RefinableMesh::twin(h));
        if (g >= 0 && region[g] < 0) {
          region[g] = count;
          stack.push_back(g);
        }
      }
    }
    ++count;
  }
  // Faces at a landmark inside the sector: those whose edge opposite the
  // landmark is an allowed first step.
  auto sector_regions = [&](OpenMesh::HalfedgeHandle l_h) {
    std::set<int> out;
    const int t_s = embedding.landmark(layout.from_vertex_handle(l_h).idx());
    for (int node : embedding.allowed_ring_nodes(l_h)) {
      if (VirtualNode::is_vertex(node)) continue;
      for (int side = 0; side < 2; ++side) {
        const int h = RefinableMesh::halfedge_of(VirtualNode::index(node), side);
        if (mesh.face(h) >= 0 && mesh.to_vertex(mesh.next(h)) == t_s) out.insert(region[mesh.face(h)]);
      }
    }
    return out;
  };
  const auto l_h = layout.halfedge_handle(layout.edge_handle(l_e), 0);
  const auto a = sector_regions(l_h);
  const auto b = sector_regions(layout.opposite_halfedge_handle(l_h));
  return std::any_of(a.begin(), a.end(), [&](int r) { return b.count(r) > 0; });
}

}  // namespace embed::testing
