#include "embed/greedy.hpp"

#include "embed/conflicts.hpp"
#include "embed/patches.hpp"
#include "disjoint_sets.hpp"
#include "embed/path_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace embed {

std::string to_string(GreedyAlgorithm algorithm) {
  switch (algorithm) {
    case GreedyAlgorithm::ShortestFirst: return "greedy";
    case GreedyAlgorithm::Praun: return "praun";
    case GreedyAlgorithm::Kraevoy: return "kraevoy";
    case GreedyAlgorithm::Schreiner: return "schreiner";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;

using detail::DisjointSets;

/// Praun's vertex-repulsive metric: steps near a landmark other than the
/// path's own endpoints get longer, so paths keep clear of landmarks they
/// might otherwise wrap around. Landmarks are binned in a uniform grid of
/// cell size = cut-off radius, so a step looks at 27 cells.
class LandmarkRepulsion : public StepWeight {
public:
  LandmarkRepulsion(const Embedding& embedding, double radius, double strength)
      : radius_(radius), strength_(strength), cell_(3 * radius) {
    for (int l_v = 0; l_v < static_cast<int>(embedding.landmarks().size()); ++l_v) {
      const Eigen::Vector3d& p = embedding.mesh().position(embedding.landmark(l_v));
      grid_[cell_key(p)].push_back(embedding.landmark(l_v));
    }
  }
  double factor(const Embedding& embedding, int node, int t_s, int t_t) override {
    const Eigen::Vector3d x = embedding.node_position(node);
    const Eigen::Vector3i c = cell_of(x);
    double sum = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid_.end()) continue;
          for (int t_v : it->second) {
            if (t_v == t_s || t_v == t_t) continue;
            const double d2 = (embedding.mesh().position(t_v) - x).squaredNorm();
            sum += std::exp(-d2 / (radius_ * radius_));
          }
        }
    return 1.0 + strength_ * std::min(sum, 1.0);
  }

private:
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static long long key(const Eigen::Vector3i& c) {
    return (static_cast<long long>(c.x() & 0xfffff) << 40) | (static_cast<long long>(c.y() & 0xfffff) << 20) |
           static_cast<long long>(c.z() & 0xfffff);
  }
  long long cell_key(const Eigen::Vector3d& p) const { return key(cell_of(p)); }
  double radius_, strength_, cell_;
  std::unordered_map<long long, std::vector<int>> grid_;
};

/// Surface normal at a virtual node: at a vertex its vertex normal, at an
/// edge midpoint the sum of the two faces' normals.
Eigen::Vector3d node_normal(const Embedding& embedding, int node) {
  const RefinableMesh& mesh = embedding.mesh();
  const int i = VirtualNode::index(node);
  if (VirtualNode::is_vertex(node)) return mesh.vertex_normal(i);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int side = 0; side < 2; ++side) {
    const int h = RefinableMesh::halfedge_of(i, side);
    if (!mesh.is_boundary_halfedge(h)) n += mesh.face_area_normal(mesh.face(h));
  }
  return n;
}

/// Praun's swirl test: the layout vertices next to the edge in its left and
/// right faces must lie on the left and right of the candidate path, judged
/// at the path node closest to each of them.
bool looks_swirled(const Embedding& embedding, int l_e, const VirtualPath& path) {
  const LayoutMesh& layout = embedding.layout();
  const auto l_h = layout.halfedge_handle(layout.edge_handle(l_e), 0);
  auto side_of = [&](int t_w) {
    const Eigen::Vector3d w = embedding.mesh().position(t_w);
    size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < path.nodes.size(); ++i) {
      const double d = (embedding.node_position(path.nodes[i]) - w).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    const size_t a = best == 0 ? 0 : best - 1;
    const size_t b = std::min(best + 1, path.nodes.size() - 1);
    const Eigen::Vector3d p = embedding.node_position(path.nodes[best]);
    const Eigen::Vector3d tangent =
        embedding.node_position(path.nodes[b]) - embedding.node_position(path.nodes[a]);
    return node_normal(embedding, path.nodes[best]).dot(tangent.cross(w - p));
  };
  // The path runs along l_h: the face of l_h must be on its left (positive
  // side), the face of the opposite halfedge on its right.
  for (const auto h : {l_h, layout.opposite_halfedge_handle(l_h)}) {
    if (layout.is_boundary(h)) continue;
    const auto l_w = layout.to_vertex_handle(layout.next_halfedge_handle(h));
    if (l_w == layout.from_vertex_handle(h)) continue;
    const double side = side_of(embedding.landmark(l_w.idx()));
    if (h == l_h ? side < 0 : side > 0) return true;
  }
  return false;
}

/// Mean geodesic (mesh-graph Dijkstra) distance from each landmark to the
/// others, normalised to mean 1: Schreiner's "extremal vertex" measure.
std::vector<double> landmark_extremality(const Embedding& embedding) {
  const RefinableMesh& mesh = embedding.mesh();
  const int nl = static_cast<int>(embedding.landmarks().size());
  std::vector<double> mean(nl, 0.0);
  std::vector<double> dist(mesh.num_vertices());
  using Entry = std::pair<double, int>;
  for (int l = 0; l < nl; ++l) {
    std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    const int s = embedding.landmark(l);
    dist[s] = 0;
    queue.push({0.0, s});
    int found = 0;
    double sum = 0;
    while (!queue.empty() && found < nl) {
      auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      if (embedding.layout_vertex_at(v) >= 0) {
        ++found;
        sum += d;
      }
      const int start = mesh.out_halfedge(v);
      int h = start;
      do {
        const int w = mesh.to_vertex(h);
        const double nd = d + mesh.edge_length(RefinableMesh::edge_of(h));
        if (nd < dist[w]) {
          dist[w] = nd;
          queue.push({nd, w});
        }
        h = mesh.cw_rotated(h);
      } while (h != start);
    }
    mean[l] = nl > 1 ? sum / (nl - 1) : 1.0;
  }
  const double overall = std::accumulate(mean.begin(), mean.end(), 0.0) / nl;
  for (double& m : mean) m = overall > 0 ? m / overall : 1.0;
  return mean;
}

double median_layout_edge_length(const Embedding& embedding) {
  const LayoutMesh& layout = embedding.layout();
  std::vector<double> lengths;
  for (auto l_e : layout.edges()) {
    const auto h = layout.halfedge_handle(l_e, 0);
    lengths.push_back((embedding.mesh().position(embedding.landmark(layout.from_vertex_handle(h).idx())) -
                       embedding.mesh().position(embedding.landmark(layout.to_vertex_handle(h).idx())))
                          .norm());
  }
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return lengths[lengths.size() / 2];
}

}  // namespace

GreedyResult embed_greedy(Embedding& embedding, const GreedyOptions& options) {
  const auto t0 = Clock::now();
  const LayoutMesh& layout = embedding.layout();
  const int n = embedding.num_layout_edges();
  const GreedyAlgorithm algo = options.algorithm;
  const bool use_tree = algo == GreedyAlgorithm::Praun || algo == GreedyAlgorithm::Schreiner;
  const bool use_swirl = use_tree;

  PathSearch search;
  std::unique_ptr<LandmarkRepulsion> repulsion;
  if (algo == GreedyAlgorithm::Praun)
    repulsion = std::make_unique<LandmarkRepulsion>(
        embedding, options.repulsion_radius * median_layout_edge_length(embedding),
        options.repulsion_strength);
  StepWeight* weight = repulsion.get();
  std::vector<double> extremality;
  if (algo == GreedyAlgorithm::Schreiner) extremality = landmark_extremality(embedding);

  CandidatePaths candidates = compute_candidates(embedding, search, weight);
  DisjointSets components(static_cast<int>(layout.n_vertices()));
  int num_components = static_cast<int>(layout.n_vertices());

  auto endpoints = [&](int l_e) {
    const auto h = layout.halfedge_handle(layout.edge_handle(l_e), 0);
    return std::pair<int, int>(layout.from_vertex_handle(h).idx(), layout.to_vertex_handle(h).idx());
  };
  auto sort_key = [&](int l_e) {
    double key = candidates.paths[l_e]->length;
    if (algo == GreedyAlgorithm::Schreiner) {
      auto [a, b] = endpoints(l_e);
      key /= 0.5 * (extremality[a] + extremality[b]);
    }
    return key;
  };

  bool timed_out = false;
  while (embedding.num_embedded() < n) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > options.time_limit_s) {
      timed_out = true;
      break;
    }
    // Candidates in preference order; ties broken by edge index for determinism.
    std::vector<int> order;
    for (int l_e = 0; l_e < n; ++l_e)
      if (!embedding.is_embedded(l_e) && candidates.paths[l_e]) order.push_back(l_e);
    if (order.empty()) break;
    std::vector<double> keys(n, 0.0);
    for (int l_e : order) keys[l_e] = sort_key(l_e);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return keys[a] < keys[b]; });

    // Heuristic filters, relaxed in turn when nothing passes.
    auto closes_cycle = [&](int l_e) {
      auto [a, b] = endpoints(l_e);
      return num_components > 1 && components.find(a) == components.find(b);
    };
    std::vector<int> preferred;
    for (int l_e : order) {
      if (use_tree && closes_cycle(l_e)) continue;
      if (use_swirl && looks_swirled(embedding, l_e, *candidates.paths[l_e])) continue;
      preferred.push_back(l_e);
    }
    if (preferred.empty() && use_tree)
      for (int l_e : order)
        if (!closes_cycle(l_e)) preferred.push_back(l_e);
    if (preferred.empty()) preferred = order;

    int chosen = -1;
    if (algo == GreedyAlgorithm::Kraevoy) {
      // Try candidates in order; keep the first whose insertion leaves every
      // remaining edge with some valid path.
      for (int l_e : preferred) {
        CandidatePaths trial = candidates;
        embedding.insert_path(l_e, *trial.paths[l_e]);
        update_candidates(embedding, search, trial, l_e, weight);
        if (!trial.any_blocked()) {
          chosen = l_e;
          candidates = std::move(trial);
          break;
        }
        embedding.undo_last();
      }
      if (chosen < 0) {
        chosen = preferred.front();
        embedding.insert_path(chosen, *candidates.paths[chosen]);
        update_candidates(embedding, search, candidates, chosen, weight);
      }
    } else {
      chosen = preferred.front();
      embedding.insert_path(chosen, *candidates.paths[chosen]);
      update_candidates(embedding, search, candidates, chosen, weight);
    }
    auto [a, b] = endpoints(chosen);
    if (components.unite(a, b)) --num_components;
  }

  GreedyResult result;
  result.complete = embedding.is_complete();
  if (result.complete && !has_valid_patches(embedding)) {
    result.complete = false;
    result.invalid_patches = true;
  }
  result.timed_out = timed_out;
  result.cost = embedding.cost();
  result.sequence = embedding.insertion_sequence();
  for (int l_e = 0; l_e < n; ++l_e)
    if (!embedding.is_embedded(l_e)) result.missing_edges.push_back(l_e);
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.settled_nodes = search.settled_nodes();
  return result;
}

}  // namespace embed
