#include "search_state.hpp"

#include <cstring>

namespace embed::detail {

namespace {

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

}  // namespace

std::uint64_t edge_hash(const Embedding& embedding, int l_e, const VirtualPath& path) {
  std::uint64_t h = mix(static_cast<std::uint64_t>(l_e) + 0x9e3779b97f4a7c15ULL);
  for (int node : path.nodes) {
    const Eigen::Vector3d p = embedding.node_position(node);
    for (int k = 0; k < 3; ++k) {
      std::uint64_t bits;
      static_assert(sizeof(bits) == sizeof(double));
      std::memcpy(&bits, &p[k], sizeof(bits));
      h = mix(h ^ bits);
    }
  }
  return h;
}

void Worker::move_to(int target) {
  if (extra_ >= 0) {
    embedding_.undo_last();
    extra_ = -1;
  }
  const auto& s = *states_;
  int a = at_, b = target;
  std::vector<int> redo;
  while (s[a].depth > s[b].depth) {
    embedding_.undo_last();
    a = s[a].parent;
  }
  while (s[b].depth > s[a].depth) {
    redo.push_back(b);
    b = s[b].parent;
  }
  while (a != b) {
    embedding_.undo_last();
    a = s[a].parent;
    redo.push_back(b);
    b = s[b].parent;
  }
  for (auto it = redo.rbegin(); it != redo.rend(); ++it) embedding_.insert_path(s[*it].l_edge, s[*it].path);
  at_ = target;
}

void Worker::move_to_child(int target, int l_e, const VirtualPath& path) {
  if (at_ == target && extra_ == l_e) return;
  move_to(target);
  embedding_.insert_path(l_e, path);
  extra_ = l_e;
}

CandidatePaths Worker::candidates() const {
  const auto& s = *states_;
  const int n = embedding_.num_layout_edges();
  CandidatePaths c;
  c.paths.resize(n);
  c.blocked.assign(n, 0);
  std::vector<char> found(n, 0);
  for (int x = at_; x != -1; x = s[x].parent)
    for (const auto& [l_e, path] : s[x].candidate_updates)
      if (!found[l_e] && !embedding_.is_embedded(l_e)) {
        found[l_e] = 1;
        c.paths[l_e] = path;
        c.blocked[l_e] = !path;
      }
  return c;
}

}  // namespace embed::detail
