#pragma once
// Candidate paths of the unembedded layout edges and the conflicts between
// them (Sec. 4.3, 4.4.2, Fig. 9): (a) candidates that intersect, (b) wrong
// order inside a sector formed by embedded edges, (c) wrong cyclic order
// around a landmark with no embedded edge. Used by the greedy orders and by
// branch-and-bound alike.
#include "embed/embedding.hpp"
#include "embed/path_search.hpp"

#include <optional>
#include <vector>

namespace embed {

/// One candidate per layout edge (indexed by layout edge); nullopt for
/// embedded edges and for blocked ones (see `blocked`).
struct CandidatePaths {
  std::vector<std::optional<VirtualPath>> paths;
  std::vector<char> blocked;  ///< unembedded edge without any valid path
  double total_length() const;
  bool any_blocked() const;
};

/// Computes candidates for every unembedded edge.
CandidatePaths compute_candidates(const Embedding& embedding, PathSearch& search,
                                  StepWeight* weight = nullptr);

/// After inserting a path, recomputes the candidates that the insertion made
/// invalid: those that conflicted with it (Fig. 9) and, rarely, ones whose
/// steps the refinement changed. A candidate that is still valid is still a
/// shortest valid path, since an insertion only removes options (up to the
/// new midpoints of the refinement; Sec. 4.6 keeps such candidates as well).
/// Clears the inserted edge's candidate. Returns the edges recomputed.
/// stale_candidates() alone tells which ones that will be.
std::vector<int> stale_candidates(const Embedding& embedding, const CandidatePaths& candidates, int inserted_l_edge);
std::vector<int> update_candidates(const Embedding& embedding, PathSearch& search, CandidatePaths& candidates,
                                   int inserted_l_edge, StepWeight* weight = nullptr);

enum class ConflictKind { Intersection, SectorOrder, CyclicOrder };

struct Conflict {
  int l_edge_a, l_edge_b;
  ConflictKind kind;
};

/// Conflict graph over layout edges.
struct ConflictSet {
  std::vector<Conflict> conflicts;   ///< each conflicting pair once, a < b
  std::vector<char> is_conflicting;  ///< per layout edge: in C(s)
  int num_conflicting() const;
};

ConflictSet find_conflicts(const Embedding& embedding, const CandidatePaths& candidates);

}  // namespace embed
