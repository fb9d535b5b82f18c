#include "piece_counts.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace quad::detail {

namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

PieceCounts::PieceCounts(const std::vector<FaceSideChains>& faces, const std::vector<double>& chain_length,
                         const std::vector<char>& split_face, const PieceIds& ids) {
  const int num_c = static_cast<int>(chain_length.size());
  chain_split_.assign(num_c, 0);
  for (size_t f = 0; f < faces.size(); ++f)
    if (split_face[f])
      for (int c : faces[f].chain) chain_split_[c] = 1;
  piece_length_.assign(ids.count, 0);
  std::vector<char> used(ids.count, 0);
  for (int c = 0; c < num_c; ++c) {
    if (chain_split_[c]) {
      for (int h : {0, 1}) {
        piece_length_[ids.half(c, h)] = chain_length[c] / 2;
        used[ids.half(c, h)] = 1;
      }
    } else {
      piece_length_[ids.whole(c)] = chain_length[c];
      used[ids.whole(c)] = 1;
    }
  }
  // A side's pieces in the face's direction.
  auto side_pieces = [&](const FaceSideChains& fs, int k) -> std::vector<int> {
    const int c = fs.chain[k];
    if (!chain_split_[c]) return {ids.whole(c)};
    return fs.forward[k] ? std::vector<int>{ids.half(c, 0), ids.half(c, 1)}
                         : std::vector<int>{ids.half(c, 1), ids.half(c, 0)};
  };
  std::vector<int> parent(ids.count);
  std::iota(parent.begin(), parent.end(), 0);
  auto unite = [&](int a, int b) { parent[find_root(parent, a)] = find_root(parent, b); };
  std::vector<std::pair<std::vector<int>, std::vector<int>>> piece_sums;
  for (size_t f = 0; f < faces.size(); ++f) {
    const FaceSideChains& fs = faces[f];
    const int m = static_cast<int>(fs.chain.size());
    if (!split_face[f]) {
      if (m != 4) throw std::logic_error("PieceCounts: an unsplit face is not a quad");
      std::array<std::vector<int>, 4> p;
      for (int k = 0; k < 4; ++k) p[k] = side_pieces(fs, k);
      for (int k : {0, 1}) {
        if (p[k].size() == 1 && p[k + 2].size() == 1) unite(p[k][0], p[k + 2][0]);
        else piece_sums.push_back({p[k], p[k + 2]});
      }
      patch_sides_.push_back({p[0], p[1]});
      continue;
    }
    // Quad k of the split: corner k, split point k, centre, split point k-1.
    // Its sides: a_k (first piece of side k), spoke k, spoke k-1, b_{k-1}
    // (second piece of side k-1); opposite sides equal: a_k = spoke k-1,
    // spoke k = b_{k-1}.
    for (int k = 0; k < m; ++k) {
      const int prev = (k + m - 1) % m;
      const int a_k = side_pieces(fs, k)[0], b_prev = side_pieces(fs, prev)[1];
      used[ids.spoke(static_cast<int>(f), k)] = 1;
      unite(a_k, ids.spoke(static_cast<int>(f), prev));
      unite(ids.spoke(static_cast<int>(f), k), b_prev);
      patch_sides_.push_back({{a_k}, {ids.spoke(static_cast<int>(f), k)}});
    }
  }
  piece_class_.assign(ids.count, -1);
  std::vector<int> root_class(ids.count, -1);
  for (int p = 0; p < ids.count; ++p) {
    if (!used[p]) continue;
    const int r = find_root(parent, p);
    if (root_class[r] < 0) root_class[r] = num_classes_++;
    piece_class_[p] = root_class[r];
  }
  for (const auto& [left, right] : piece_sums) {
    Sum s;
    for (int p : left) s.left.push_back(piece_class_[p]);
    for (int p : right) s.right.push_back(piece_class_[p]);
    sums_.push_back(std::move(s));
  }
}

std::optional<std::vector<int>> PieceCounts::solve(double edge_length) const {
  const int n = num_classes_;
  Eigen::VectorXd target = Eigen::VectorXd::Zero(n), weight = Eigen::VectorXd::Zero(n);
  for (size_t p = 0; p < piece_class_.size(); ++p) {
    if (piece_class_[p] < 0 || piece_length_[p] <= 0) continue;
    target[piece_class_[p]] += piece_length_[p] / edge_length;
    weight[piece_class_[p]] += 1;
  }
  for (int j = 0; j < n; ++j) {
    if (weight[j] > 0) target[j] /= weight[j];
    else target[j] = 1, weight[j] = 1e-3;  // spokes only: no length of its own
  }
  // Doubles first: a tiny edge length must be refused by the caller, not overflow.
  constexpr double kMaxCount = 1e8;
  Eigen::VectorXd x = target;
  if (!sums_.empty()) {
    // Least squares with the sums as equality constraints: x = t - W^-1 B^T (B W^-1 B^T)^+ B t.
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(static_cast<int>(sums_.size()), n);
    for (size_t i = 0; i < sums_.size(); ++i) {
      for (int j : sums_[i].left) b(static_cast<int>(i), j) += 1;
      for (int j : sums_[i].right) b(static_cast<int>(i), j) -= 1;
    }
    const Eigen::MatrixXd b_w = b * weight.cwiseInverse().asDiagonal();
    const Eigen::VectorXd lambda = (b_w * b.transpose()).completeOrthogonalDecomposition().solve(b * target);
    x = target - b_w.transpose() * lambda;
  }
  std::vector<long long> count(n);
  for (int j = 0; j < n; ++j) count[j] = static_cast<long long>(std::clamp(std::round(x[j]), 1.0, kMaxCount));
  if (!sums_.empty()) {
    // Integer solutions: the sums are eliminated (fraction-free, rows kept
    // divided by their gcd), so that every pivot class is minus an integer
    // combination of the free classes divided by its pivot coefficient
    // (mostly 1). The free classes are rounded from x, then moved by +-1
    // steps until every pivot class is a whole number of at least 1.
    const int rows = static_cast<int>(sums_.size());
    std::vector<std::vector<long long>> b(rows, std::vector<long long>(n, 0));
    for (int i = 0; i < rows; ++i) {
      for (int j : sums_[i].left) ++b[i][j];
      for (int j : sums_[i].right) --b[i][j];
    }
    std::vector<int> pivot_row_of(n, -1), pivots;
    for (int i = 0; i < rows; ++i) {
      int pivot = -1;
      for (int j = 0; j < n; ++j)  // the smallest coefficient, a unit if there is one
        if (b[i][j] != 0 && (pivot < 0 || std::abs(b[i][j]) < std::abs(b[i][pivot]))) pivot = j;
      if (pivot < 0) continue;  // implied by the rows before
      if (b[i][pivot] < 0)
        for (auto& c : b[i]) c = -c;
      for (int r = 0; r < rows; ++r) {
        if (r == i || b[r][pivot] == 0) continue;
        const long long factor = b[r][pivot], scale = b[i][pivot];
        long long g = 0;
        for (int j = 0; j < n; ++j) {
          b[r][j] = scale * b[r][j] - factor * b[i][j];
          g = std::gcd(g, std::abs(b[r][j]));
        }
        if (g > 1)
          for (auto& c : b[r]) c /= g;
      }
      pivot_row_of[pivot] = i;
      pivots.push_back(pivot);
    }
    for (int p : pivots)  // later rows may have scaled a pivot's coefficient
      if (b[pivot_row_of[p]][p] > 1000000) return std::nullopt;
    // numerator[p] = -sum over free classes of the row's coefficients times their counts.
    std::vector<long long> numerator(n, 0);
    std::vector<std::vector<std::pair<int, long long>>> pivots_of_free(n);  // free class -> (pivot, d numerator)
    for (int p : pivots)
      for (int j = 0; j < n; ++j)
        if (j != p && pivot_row_of[j] < 0 && b[pivot_row_of[p]][j] != 0) {
          pivots_of_free[j].push_back({p, -b[pivot_row_of[p]][j]});
          numerator[p] -= b[pivot_row_of[p]][j] * count[j];
        }
    auto pivot_deficit = [&](int p, long long num) -> long long {
      const long long c = b[pivot_row_of[p]][p];
      if (num % c != 0) return 1;
      return std::max<long long>(0, 1 - num / c);
    };
    auto cost_of = [&](int j, double c) { return weight[j] * (c - x[j]) * (c - x[j]); };
    long long deficit = 0;
    for (int p : pivots) deficit += pivot_deficit(p, numerator[p]);
    for (int step = 0; deficit > 0 && step < 20 * n + 100; ++step) {
      int best = -1, best_delta = 0;
      long long best_gain = 0;
      double best_cost = 0;
      for (int j = 0; j < n; ++j) {
        if (pivot_row_of[j] >= 0 || pivots_of_free[j].empty()) continue;
        for (int delta : {1, -1}) {
          if (count[j] + delta < 1) continue;
          long long gain = 0;
          double cost = cost_of(j, double(count[j] + delta)) - cost_of(j, double(count[j]));
          for (const auto& [p, d] : pivots_of_free[j]) {
            const double c = double(b[pivot_row_of[p]][p]);
            gain += pivot_deficit(p, numerator[p]) - pivot_deficit(p, numerator[p] + d * delta);
            cost += cost_of(p, (numerator[p] + d * delta) / c) - cost_of(p, numerator[p] / c);
          }
          if (gain > best_gain || (gain == best_gain && gain > 0 && cost < best_cost))
            best = j, best_delta = delta, best_gain = gain, best_cost = cost;
        }
      }
      if (best < 0) break;
      count[best] += best_delta;
      for (const auto& [p, d] : pivots_of_free[best]) numerator[p] += d * best_delta;
      deficit -= best_gain;
    }
    if (deficit > 0) return std::nullopt;
    // Then closer to x, whole and positive throughout.
    for (int step = 0; step < 20 * n + 100; ++step) {
      int best = -1, best_delta = 0;
      double best_cost = -1e-9;
      for (int j = 0; j < n; ++j) {
        if (pivot_row_of[j] >= 0) continue;
        for (int delta : {1, -1}) {
          if (count[j] + delta < 1) continue;
          bool whole = true;
          double cost = cost_of(j, double(count[j] + delta)) - cost_of(j, double(count[j]));
          for (const auto& [p, d] : pivots_of_free[j]) {
            const double c = double(b[pivot_row_of[p]][p]);
            whole = whole && pivot_deficit(p, numerator[p] + d * delta) == 0;
            cost += cost_of(p, (numerator[p] + d * delta) / c) - cost_of(p, numerator[p] / c);
          }
          if (whole && cost < best_cost) best = j, best_delta = delta, best_cost = cost;
        }
      }
      if (best < 0) break;
      count[best] += best_delta;
      for (const auto& [p, d] : pivots_of_free[best]) numerator[p] += d * best_delta;
    }
    for (int p : pivots) count[p] = numerator[p] / b[pivot_row_of[p]][p];
  }
  std::vector<int> result(piece_class_.size(), -1);
  for (size_t p = 0; p < piece_class_.size(); ++p)
    if (piece_class_[p] >= 0) result[p] = static_cast<int>(std::min<long long>(count[piece_class_[p]], 2'000'000'000));
  return result;
}

double PieceCounts::quad_count(const std::vector<int>& counts) const {
  double total = 0;
  for (const auto& [first, second] : patch_sides_) {
    double a = 0, b = 0;
    for (int p : first) a += counts[p];
    for (int p : second) b += counts[p];
    total += a * b;
  }
  return total;
}

}  // namespace quad::detail
