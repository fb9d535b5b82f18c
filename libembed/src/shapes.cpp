#include "embed/shapes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <Eigen/Geometry>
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

PolygonSoup octahedron_layout() {
  PolygonSoup soup;
  soup.source = "octahedron_layout()";
  soup.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  // Each face (x, y, z) with x in {0, 1}, y in {2, 3}, z in {4, 5}, turned
  // so that it faces away from the origin.
  for (int x : {0, 1})
    for (int y : {2, 3})
      for (int z : {4, 5}) {
        const bool outward = soup.points[x].cross(soup.points[y]).dot(soup.points[z]) > 0;
        soup.faces.push_back(outward ? std::vector<int>{x, y, z} : std::vector<int>{x, z, y});
      }
  return soup;
}

PolygonSoup icosahedron_layout() {
  PolygonSoup soup = icosphere(1);
  soup.source = "icosahedron_layout()";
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

namespace {

/// Uniform in [0, 1) from the generator's raw bits, the same on every
/// platform (std::uniform_real_distribution is implementation-defined).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

PolygonSoup smooth_deformation(const PolygonSoup& soup, std::uint64_t seed, double strength) {
  std::mt19937_64 rng(seed);
  Eigen::AlignedBox3d box;
  for (const auto& p : soup.points) box.extend(p);
  const double diagonal = box.diagonal().norm();
  const Eigen::Vector3d centre = box.center();

  // Rotation from a random unit quaternion (uniform by normalising four
  // coordinates drawn in the unit ball), then axis scaling.
  Eigen::Vector4d q;
  do {
    for (int i = 0; i < 4; ++i) q[i] = 2 * uniform01(rng) - 1;
  } while (q.squaredNorm() > 1 || q.squaredNorm() < 1e-6);
  const Eigen::Matrix3d rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  Eigen::Vector3d scale;
  for (int i = 0; i < 3; ++i) scale[i] = 1 + 0.3 * strength * (2 * uniform01(rng) - 1);
  const Eigen::Matrix3d linear = rotation.transpose() * scale.asDiagonal() * rotation;

  struct Bump {
    Eigen::Vector3d centre, displacement;
    double sigma;
  };
  // |grad| of d exp(-r^2 / 2 sigma^2) peaks at |d| / sigma * e^(-1/2). With
  // each bump's peak at most 0.15 the bumps' gradient stays below 0.6, less
  // than the linear part's smallest factor 0.7: then p -> L p + B(p) is a
  // diffeomorphism (L^-1 (y - B(p)) is a contraction in p).
  std::vector<Bump> bumps(4);
  for (auto& b : bumps) {
    b.centre = soup.points[static_cast<std::size_t>(uniform01(rng) * soup.points.size())];
    b.sigma = (0.2 + 0.2 * uniform01(rng)) * diagonal;
    Eigen::Vector3d direction;
    do {
      for (int i = 0; i < 3; ++i) direction[i] = 2 * uniform01(rng) - 1;
    } while (direction.squaredNorm() > 1 || direction.squaredNorm() < 1e-6);
    const double max_length = 0.15 * b.sigma / std::exp(-0.5);
    b.displacement = direction.normalized() * strength * max_length * (0.5 + 0.5 * uniform01(rng));
  }
  PolygonSoup out = soup;
  out.source = soup.source + " deformed (seed " + std::to_string(seed) + ")";
  out.corner_normals.clear();  // they were the undeformed surface's
  for (auto& p : out.points) {
    Eigen::Vector3d moved = centre + linear * (p - centre);
    for (const auto& b : bumps)
      moved += b.displacement * std::exp(-(p - b.centre).squaredNorm() / (2 * b.sigma * b.sigma));
    p = moved;
  }
  return out;
}

}  // namespace embed::shapes
