#pragma once
// How many quads go along each piece of a quad layout's sides (PieceIds in
// side_chains.hpp), for a layout whose non-quad faces are to be split: the
// opposite sides of every quad patch carry equal counts. A side of a whole
// quad next to split faces is two pieces, so that is a sum: "piece + piece =
// opposite side". Equalities are merged into classes (the chords); the sums
// are met exactly in integers: eliminated with unit pivots, so that some
// classes are integer combinations of the others, which are rounded from
// the least-squares solution (then moved by +-1 steps until every class is
// at least 1); without sums the classes are simply rounded.
#include "side_chains.hpp"

#include <optional>
#include <vector>

namespace quad::detail {

/// A face's sides, from its first corner in halfedge order: the chain of
/// each, and whether it runs along the chain.
struct FaceSideChains {
  std::vector<int> chain;
  std::vector<char> forward;
};

class PieceCounts {
public:
  /// `split_face`: per face; the faces not split must be quads.
  PieceCounts(const std::vector<FaceSideChains>& faces, const std::vector<double>& chain_length,
              const std::vector<char>& split_face, const PieceIds& ids);

  /// Counts per piece id (-1 for ids not used) for quads of about
  /// `edge_length`; nullopt if the sums cannot be met.
  std::optional<std::vector<int>> solve(double edge_length) const;
  /// The quads of all patches (the faces kept and the quads of the split ones).
  double quad_count(const std::vector<int>& counts) const;
  /// Per chain: whether it is cut in two (it borders a split face).
  const std::vector<char>& chain_split() const { return chain_split_; }
  int num_classes() const { return num_classes_; }

private:
  std::vector<int> piece_class_;          ///< per piece id, -1 if unused
  std::vector<double> piece_length_;      ///< model length (0: no target, e.g. spokes)
  std::vector<char> chain_split_;
  int num_classes_ = 0;
  struct Sum {
    std::vector<int> left, right;  ///< classes; sum(left) = sum(right)
  };
  std::vector<Sum> sums_;
  /// Per patch of the result: the pieces along its first side and its second.
  std::vector<std::pair<std::vector<int>, std::vector<int>>> patch_sides_;
};

}  // namespace quad::detail
