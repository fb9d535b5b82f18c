#include "embed/conflicts.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <tuple>

namespace embed {

double CandidatePaths::total_length() const {
  double sum = 0;
  for (const auto& p : paths)
    if (p) sum += p->length;
  return sum;
}

bool CandidatePaths::any_blocked() const {
  return std::any_of(blocked.begin(), blocked.end(), [](char b) { return b != 0; });
}

CandidatePaths compute_candidates(const Embedding& embedding, PathSearch& search, StepWeight* weight) {
  CandidatePaths c;
  const int n = embedding.num_layout_edges();
  c.paths.resize(n);
  c.blocked.assign(n, 0);
  for (int l_e = 0; l_e < n; ++l_e) {
    if (embedding.is_embedded(l_e)) continue;
    c.paths[l_e] = search.shortest_path(embedding, l_e, weight);
    c.blocked[l_e] = !c.paths[l_e];
  }
  return c;
}

std::vector<int> stale_candidates(const Embedding& embedding, const CandidatePaths& candidates,
                                  int inserted_l_edge) {
  // A candidate can only have become invalid near the inserted path: through
  // a node the path now occupies, a step in a triangle the path crossed or
  // split (all such steps have a node in the one-rings of the path's
  // vertices), a midpoint of an edge the path split (the edge keeps its index
  // for one half, so the node now names another point), or a sector change
  // at a shared landmark. Only those candidates are checked in full.
  const RefinableMesh& mesh = embedding.mesh();
  std::vector<int> split_nodes;
  for (int node : embedding.last_insertion().path.nodes)
    if (!VirtualNode::is_vertex(node)) split_nodes.push_back(node);
  std::sort(split_nodes.begin(), split_nodes.end());
  std::vector<int> near = split_nodes;
  for (int v : embedding.path(inserted_l_edge)) {
    near.push_back(VirtualNode::of_vertex(v));
    const int start = mesh.out_halfedge(v);
    int h = start;
    do {
      near.push_back(VirtualNode::of_vertex(mesh.to_vertex(h)));
      near.push_back(VirtualNode::of_edge(RefinableMesh::edge_of(h)));
      if (!mesh.is_boundary_halfedge(h)) near.push_back(VirtualNode::of_edge(RefinableMesh::edge_of(mesh.next(h))));
      h = mesh.cw_rotated(h);
    } while (h != start);
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  const LayoutMesh& layout = embedding.layout();
  auto endpoints = [&](int l_e) {
    const auto h = layout.halfedge_handle(layout.edge_handle(l_e), 0);
    return std::pair<int, int>(layout.from_vertex_handle(h).idx(), layout.to_vertex_handle(h).idx());
  };
  const auto [ia, ib] = endpoints(inserted_l_edge);
  std::vector<int> stale;
  for (int l_e = 0; l_e < static_cast<int>(candidates.paths.size()); ++l_e) {
    const auto& p = candidates.paths[l_e];
    // Embedded edges have no candidate; blocked ones stay blocked.
    if (l_e == inserted_l_edge || !p) continue;
    const auto [a, b] = endpoints(l_e);
    const bool shares_landmark = a == ia || a == ib || b == ia || b == ib;
    const bool passes_near = std::any_of(p->nodes.begin(), p->nodes.end(), [&](int node) {
      return std::binary_search(near.begin(), near.end(), node);
    });
    if (!shares_landmark && !passes_near) continue;
    const bool uses_split_node = std::any_of(p->nodes.begin(), p->nodes.end(), [&](int node) {
      return std::binary_search(split_nodes.begin(), split_nodes.end(), node);
    });
    if (uses_split_node || !embedding.is_valid_path(l_e, *p)) stale.push_back(l_e);
  }
  return stale;
}

std::vector<int> update_candidates(const Embedding& embedding, PathSearch& search, CandidatePaths& candidates,
                                   int inserted_l_edge, StepWeight* weight) {
  const std::vector<int> stale = stale_candidates(embedding, candidates, inserted_l_edge);
  candidates.paths[inserted_l_edge].reset();
  candidates.blocked[inserted_l_edge] = 0;
  for (int l_e : stale) {
    candidates.paths[l_e] = search.shortest_path(embedding, l_e, weight);
    candidates.blocked[l_e] = !candidates.paths[l_e];
  }
  return stale;
}

int ConflictSet::num_conflicting() const {
  return static_cast<int>(std::count(is_conflicting.begin(), is_conflicting.end(), 1));
}

namespace {

/// Where a step crosses the interior of a triangle: the face and the two
/// boundary positions 0..5 (corner i = 2i, midpoint of the edge after corner i = 2i+1).
struct Chord {
  int face, a, b, l_edge;
};

int position_in_face(const RefinableMesh& mesh, int f, int node) {
  int h = mesh.face_halfedge(f);
  for (int i = 0; i < 3; ++i, h = mesh.next(h)) {
    if (node == VirtualNode::of_vertex(mesh.from_vertex(h))) return 2 * i;
    if (node == VirtualNode::of_edge(RefinableMesh::edge_of(h))) return 2 * i + 1;
  }
  return -1;
}

bool chords_cross(int a, int b, int c, int d) {
  if (a == c || a == d || b == c || b == d) return false;  // shared points are handled as nodes
  if (a > b) std::swap(a, b);
  const bool c_in = a < c && c < b;
  const bool d_in = a < d && d < b;
  return c_in != d_in;
}

/// Whether ring positions r0, r1, r2 appear in this counter-clockwise cyclic order.
bool cyclically_ordered(int r0, int r1, int r2) {
  return (r0 < r1 && r1 < r2) || (r1 < r2 && r2 < r0) || (r2 < r0 && r0 < r1);
}

}  // namespace

ConflictSet find_conflicts(const Embedding& embedding, const CandidatePaths& candidates) {
  const RefinableMesh& mesh = embedding.mesh();
  const LayoutMesh& layout = embedding.layout();
  const int n = embedding.num_layout_edges();
  ConflictSet result;
  result.is_conflicting.assign(n, 0);
  auto add = [&](int a, int b, ConflictKind kind) {
    if (a == b) return;
    result.conflicts.push_back({std::min(a, b), std::max(a, b), kind});
  };

  // (a) Intersections: shared nodes (edges walked along occupy their
  // midpoint), and chords crossing inside one triangle.
  std::vector<std::pair<int, int>> occupied;  // (node, layout edge)
  std::vector<Chord> chords;
  for (int l_e = 0; l_e < n; ++l_e) {
    const auto& p = candidates.paths[l_e];
    if (!p) continue;
    const auto& nodes = p->nodes;
    for (size_t i = 1; i + 1 < nodes.size(); ++i) occupied.push_back({nodes[i], l_e});
    for (size_t i = 0; i + 1 < nodes.size(); ++i) {
      const int a = nodes[i], b = nodes[i + 1];
      const int f = embedding.step_face(a, b);
      if (f >= 0) {
        chords.push_back({f, position_in_face(mesh, f, a), position_in_face(mesh, f, b), l_e});
      } else {
        const int h = mesh.find_halfedge(VirtualNode::index(a), VirtualNode::index(b));
        occupied.push_back({VirtualNode::of_edge(RefinableMesh::edge_of(h)), l_e});
      }
    }
  }
  std::sort(occupied.begin(), occupied.end());
  for (size_t i = 0; i < occupied.size();) {
    size_t j = i;
    while (j < occupied.size() && occupied[j].first == occupied[i].first) ++j;
    for (size_t x = i; x < j; ++x)
      for (size_t y = x + 1; y < j; ++y)
        add(occupied[x].second, occupied[y].second, ConflictKind::Intersection);
    i = j;
  }
  std::sort(chords.begin(), chords.end(),
            [](const Chord& x, const Chord& y) { return x.face < y.face; });
  for (size_t i = 0; i < chords.size();) {
    size_t j = i;
    while (j < chords.size() && chords[j].face == chords[i].face) ++j;
    for (size_t x = i; x < j; ++x)
      for (size_t y = x + 1; y < j; ++y)
        if (chords[x].l_edge != chords[y].l_edge &&
            chords_cross(chords[x].a, chords[x].b, chords[y].a, chords[y].b))
          add(chords[x].l_edge, chords[y].l_edge, ConflictKind::Intersection);
    i = j;
  }

  // (b), (c) Order of candidates around each landmark.
  for (auto l_v : layout.vertices()) {
    const int t_v = embedding.landmark(l_v.idx());
    // Layout halfedges around l_v counter-clockwise, starting at an embedded one if any.
    std::vector<OpenMesh::HalfedgeHandle> around;
    const auto first = layout.halfedge_handle(l_v);
    auto h = first;
    do {
      around.push_back(h);
      h = layout.ccw_rotated_halfedge_handle(h);
    } while (h != first);
    auto embedded = [&](OpenMesh::HalfedgeHandle x) {
      return embedding.is_embedded(layout.edge_handle(x).idx());
    };
    auto rot = std::find_if(around.begin(), around.end(), embedded);
    const bool has_sectors = rot != around.end();
    if (has_sectors) std::rotate(around.begin(), rot, around.end());

    std::vector<int> ring = embedding.ring_nodes(t_v);
    auto ring_index = [&](int node) {
      return static_cast<int>(std::find(ring.begin(), ring.end(), node) - ring.begin());
    };
    const int ring_size = static_cast<int>(ring.size());
    struct Incident {
      int l_edge, sector, ring_pos;
    };
    std::vector<Incident> incident;  // in layout counter-clockwise order
    int sector = -1, sector_start = 0;
    for (auto l_h : around) {
      const int l_e = layout.edge_handle(l_h).idx();
      if (embedding.is_embedded(l_e)) {
        ++sector;
        const int t_h = embedding.outgoing_path_halfedge(l_h);
        sector_start = ring_index(VirtualNode::of_vertex(mesh.to_vertex(t_h)));
        continue;
      }
      const auto& p = candidates.paths[l_e];
      if (!p) continue;
      const bool forward = layout.halfedge_handle(layout.edge_handle(l_h), 0) == l_h;
      const int next_node = forward ? p->nodes[1] : p->nodes[p->nodes.size() - 2];
      const int pos = ring_index(next_node);
      assert(pos < ring_size);
      incident.push_back({l_e, sector, ((pos - sector_start) % ring_size + ring_size) % ring_size});
    }
    const int k = static_cast<int>(incident.size());
    if (has_sectors) {
      for (int x = 0; x < k; ++x)
        for (int y = x + 1; y < k; ++y)
          if (incident[x].sector == incident[y].sector && incident[x].ring_pos > incident[y].ring_pos)
            add(incident[x].l_edge, incident[y].l_edge, ConflictKind::SectorOrder);
    } else {
      // Candidates leaving through the same node already intersect; their
      // relative order is undefined and says nothing about a third edge.
      for (int x = 0; x < k; ++x)
        for (int y = x + 1; y < k; ++y)
          for (int z = y + 1; z < k; ++z)
            if (incident[x].ring_pos != incident[y].ring_pos && incident[y].ring_pos != incident[z].ring_pos &&
                incident[x].ring_pos != incident[z].ring_pos &&
                !cyclically_ordered(incident[x].ring_pos, incident[y].ring_pos, incident[z].ring_pos)) {
              add(incident[x].l_edge, incident[y].l_edge, ConflictKind::CyclicOrder);
              add(incident[y].l_edge, incident[z].l_edge, ConflictKind::CyclicOrder);
              add(incident[x].l_edge, incident[z].l_edge, ConflictKind::CyclicOrder);
            }
    }
  }

  std::sort(result.conflicts.begin(), result.conflicts.end(), [](const Conflict& x, const Conflict& y) {
    return std::tie(x.l_edge_a, x.l_edge_b, x.kind) < std::tie(y.l_edge_a, y.l_edge_b, y.kind);
  });
  result.conflicts.erase(std::unique(result.conflicts.begin(), result.conflicts.end(),
                                     [](const Conflict& x, const Conflict& y) {
                                       return x.l_edge_a == y.l_edge_a && x.l_edge_b == y.l_edge_b;
                                     }),
                         result.conflicts.end());
  for (const auto& c : result.conflicts) result.is_conflicting[c.l_edge_a] = result.is_conflicting[c.l_edge_b] = 1;
  return result;
}

}  // namespace embed
