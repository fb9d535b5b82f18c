#include "embed/shapes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace embed::shapes {

PolygonSoup icosphere(int frequency) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::vector<Eigen::Vector3d> corners = {
      {-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  PolygonSoup soup;
  soup.source = "icosphere(" + std::to_string(frequency) + ")";
  // Points on each face are barycentric lattice points; shared ones are
  // deduplicated by their exact rational coordinates over the corners.
  std::map<std::array<int, 6>, int> index_of;
  auto point = [&](int a, int b, int c, int i, int j) {
    const int k = frequency - i - j;
    std::array<std::pair<int, int>, 3> weights = {{{k ? a : -1, k}, {i ? b : -1, i}, {j ? c : -1, j}}};
    std::sort(weights.begin(), weights.end());
    std::array<int, 6> key{};
    for (int m = 0; m < 3; ++m) {
      key[2 * m] = weights[m].first;
      key[2 * m + 1] = weights[m].second;
    }
    auto [it, inserted] = index_of.emplace(key, static_cast<int>(soup.points.size()));
    if (inserted) {
      const Eigen::Vector3d p = (k * corners[a] + i * corners[b] + j * corners[c]) / frequency;
      soup.points.push_back(p.normalized());
    }
    return it->second;
  };
  for (const auto& f : faces)
    for (int i = 0; i < frequency; ++i)
      for (int j = 0; i + j < frequency; ++j) {
        const int p0 = point(f[0], f[1], f[2], i, j);
        const int p1 = point(f[0], f[1], f[2], i + 1, j);
        const int p2 = point(f[0], f[1], f[2], i, j + 1);
        soup.faces.push_back({p0, p1, p2});
        if (i + j + 2 <= frequency) {
          const int p3 = point(f[0], f[1], f[2], i + 1, j + 1);
          soup.faces.push_back({p1, p3, p2});
        }
      }
  return soup;
}

PolygonSoup cube_layout() {
  PolygonSoup soup;
  soup.source = "cube_layout()";
  const double s = 1.0 / std::sqrt(3.0);
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) soup.points.emplace_back((2 * x - 1) * s, (2 * y - 1) * s, (2 * z - 1) * s);
  // Index = x + 2y + 4z; faces counter-clockwise seen from outside.
  soup.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return soup;
}

PolygonSoup tetrahedron_layout() {
  PolygonSoup soup;
  soup.source = "tetrahedron_layout()";
  const double s = 1.0 / std::sqrt(3.0);
  soup.points = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
  soup.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return soup;
}

PolygonSoup grid_disk(int nx, int ny) {
  PolygonSoup soup;
  soup.source = "grid_disk(" + std::to_string(nx) + "x" + std::to_string(ny) + ")";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) soup.points.emplace_back(i, j, 0.0);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      soup.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return soup;
}

std::vector<int> random_vertices(int count, int num_vertices, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, num_vertices - 1);
  std::set<int> used;
  std::vector<int> out;
  while (static_cast<int>(out.size()) < count) {
    const int v = pick(rng);
    if (used.insert(v).second) out.push_back(v);
  }
  return out;
}

}  // namespace embed::shapes
