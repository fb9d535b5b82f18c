#include "chart_pair.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace map {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygon_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

/// The part of convex polygon `subject` inside the counter-clockwise
/// triangle `clip` (Sutherland-Hodgman, one half-plane per edge).
std::vector<Eigen::Vector2d> clip_to_triangle(std::vector<Eigen::Vector2d> subject,
                                              const std::array<Eigen::Vector2d, 3>& clip) {
  for (int k = 0; k < 3 && !subject.empty(); ++k) {
    const Eigen::Vector2d a = clip[k], edge = clip[(k + 1) % 3] - a;
    auto side = [&](const Eigen::Vector2d& p) { return cross(edge, p - a); };
    std::vector<Eigen::Vector2d> kept;
    for (size_t i = 0; i < subject.size(); ++i) {
      const Eigen::Vector2d& p = subject[i];
      const Eigen::Vector2d& q = subject[(i + 1) % subject.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) kept.push_back(p);
      if ((sp >= 0) != (sq >= 0)) kept.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    subject = std::move(kept);
  }
  return subject;
}

Eigen::Vector3d barycentric(const std::array<Eigen::Vector2d, 3>& c, const Eigen::Vector2d& p) {
  const double det = cross(c[1] - c[0], c[2] - c[0]);
  const double beta = cross(p - c[0], c[2] - c[0]) / det, gamma = cross(c[1] - c[0], p - c[0]) / det;
  return {1 - beta - gamma, beta, gamma};
}

Eigen::Vector3d on_surface(const quad::PatchMesh& patches, const Chart& chart, int triangle,
                           const Eigen::Vector3d& bary) {
  const auto fv = patches.mesh.face_vertices(chart.triangle_faces()[triangle]);
  return bary[0] * patches.mesh.position(fv[0]) + bary[1] * patches.mesh.position(fv[1]) +
         bary[2] * patches.mesh.position(fv[2]);
}

/// Vertices welded by their position on A (the map is a bijection, so equal
/// points on A are one overlay vertex): a hash grid of cell `cell`, looking
/// into the neighbouring cells too.
class Welder {
public:
  explicit Welder(double cell) : cell_(cell) {}
  int find_or_add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Overlay& overlay) {
    const Eigen::Vector3d q = a / cell_;
    const std::int64_t x = std::llround(q.x()), y = std::llround(q.y()), z = std::llround(q.z());
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(x + dx, y + dy, z + dz));
          if (it == cells_.end()) continue;
          for (int v : it->second)
            if ((overlay.on_a[v] - a).norm() <= cell_) return v;
        }
    const int v = static_cast<int>(overlay.on_a.size());
    overlay.on_a.push_back(a);
    overlay.on_b.push_back(b);
    cells_[key(x, y, z)].push_back(v);
    return v;
  }

private:
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto h = [](std::int64_t v) { return static_cast<std::uint64_t>(v) * 0x9E3779B97F4A7C15ull; };
    return h(x) ^ (h(y) >> 21) ^ (h(z) << 21) ^ static_cast<std::uint64_t>(z);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

Eigen::Vector2d centroid(const Chart& chart, int triangle) {
  const auto uv = chart.triangle_uv(triangle);
  return (uv[0] + uv[1] + uv[2]) / 3;
}

}  // namespace

std::vector<Chart::Location> locate_centroids(const Chart& from, const Chart& through) {
  const int num_triangles = static_cast<int>(from.triangle_patch().size());
  std::vector<Chart::Location> located(num_triangles);
  std::vector<int> queue;
  for (int root = 0; root < num_triangles; ++root) {
    if (located[root].triangle >= 0) continue;
    // A root well inside its patch, where the place is not in doubt: the
    // triangle of its patch nearest the mean of that patch's centroids.
    const int patch = from.triangle_patch()[root];
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int count = 0;
    for (int t = 0; t < num_triangles; ++t)
      if (from.triangle_patch()[t] == patch) mean += centroid(from, t), ++count;
    mean /= count;
    int best = root;
    for (int t = 0; t < num_triangles; ++t)
      if (from.triangle_patch()[t] == patch && located[t].triangle < 0 &&
          (centroid(from, t) - mean).squaredNorm() < (centroid(from, best) - mean).squaredNorm())
        best = t;
    const auto start = through.locate(patch, centroid(from, best));
    if (!start) throw std::logic_error("charts: a point of layout face " + std::to_string(patch) + " is off the other");
    located[best] = *start;
    queue.assign(1, best);
    for (size_t next = 0; next < queue.size(); ++next) {
      const int t = queue[next];
      for (int k = 0; k < 3; ++k) {
        const int n = from.neighbour(t, k);
        if (n < 0 || located[n].triangle >= 0) continue;
        // n's centroid in t's chart, walked to from t's location.
        const Chart::Motion back = from.crossing(t, k).inverse();
        const auto found = through.walk(located[t], back.apply(centroid(from, n)));
        if (!found)
          throw std::logic_error("charts: a walk from layout face " + std::to_string(from.triangle_patch()[t]) +
                                 " leaves the other chart");
        located[n] = {found->triangle, found->into_triangle_chart.after(back), found->barycentric};
        queue.push_back(n);
      }
    }
  }
  return located;
}

Overlay make_overlay(const quad::PatchMesh& a_patches, const Chart& a_chart, const quad::PatchMesh& b_patches,
                     const Chart& b_chart, const std::vector<Chart::Location>& a_in_b) {
  Overlay overlay;
  Eigen::AlignedBox3d box;
  for (int v = 0; v < a_patches.mesh.num_vertices(); ++v) box.extend(a_patches.mesh.position(v));
  Welder welder(1e-10 * box.diagonal().norm());
  std::vector<int> visited;  // B triangles tried for the current A triangle
  struct Visit {
    int triangle;
    Chart::Motion into_chart;  ///< from A's patch chart into this B triangle's chart
  };
  std::vector<Visit> queue;
  for (int t = 0; t < static_cast<int>(a_chart.triangle_faces().size()); ++t) {
    const int patch = a_chart.triangle_patch()[t];
    const auto a_uv = a_chart.triangle_uv(t);
    const double a_area = 0.5 * cross(a_uv[1] - a_uv[0], a_uv[2] - a_uv[0]);
    queue.assign(1, {a_in_b[t].triangle, a_in_b[t].into_triangle_chart});
    visited.assign(1, a_in_b[t].triangle);
    double covered = 0;
    // Breadth first through the B triangles that overlap this one: they are
    // connected across edges inside it, so the search stops at its border.
    for (size_t next = 0; next < queue.size(); ++next) {
      const Visit visit = queue[next];
      const auto b_uv = b_chart.triangle_uv(visit.triangle);
      std::array<Eigen::Vector2d, 3> a_here;
      for (int k = 0; k < 3; ++k) a_here[k] = visit.into_chart.apply(a_uv[k]);
      const auto piece = clip_to_triangle({a_here[0], a_here[1], a_here[2]}, b_uv);
      const double area = piece.size() >= 3 ? polygon_area(piece) : 0.0;
      if (!(area > 1e-13 * a_area)) continue;  // round-off along a shared edge
      covered += area;
      std::vector<int> face;
      for (const Eigen::Vector2d& p : piece) {
        const int v = welder.find_or_add(on_surface(a_patches, a_chart, t, barycentric(a_here, p)),
                                         on_surface(b_patches, b_chart, visit.triangle, barycentric(b_uv, p)),
                                         overlay);
        if (face.empty() || (face.back() != v && face.front() != v)) face.push_back(v);
      }
      if (face.size() >= 3) overlay.faces.push_back(std::move(face));
      // Only across an edge that runs through this triangle of A: around a
      // landmark whose cone angle exceeds a full turn, a neighbour met
      // across an edge outside it lies on the cone's other sheet, where it
      // overlaps A's triangle in the plane but not on the surface.
      // Round-off in the clipped points grows with the coordinates, not with
      // the (possibly tiny) triangle.
      const double tolerance = 1e-10 * (std::sqrt(a_area) + b_uv[0].norm());
      for (int k = 0; k < 3; ++k) {
        const int n = b_chart.neighbour(visit.triangle, k);
        if (n < 0 || std::find(visited.begin(), visited.end(), n) != visited.end()) continue;
        const Eigen::Vector2d from = b_uv[(k + 1) % 3], along = (b_uv[(k + 2) % 3] - from).normalized();
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Eigen::Vector2d& p : piece)
          if (std::abs(cross(along, p - from)) <= tolerance) {
            lo = std::min(lo, along.dot(p - from));
            hi = std::max(hi, along.dot(p - from));
          }
        if (!(hi - lo > tolerance)) continue;
        visited.push_back(n);
        queue.push_back({n, b_chart.crossing(visit.triangle, k).after(visit.into_chart)});
      }
    }
    if (std::abs(covered - a_area) > 1e-4 * a_area + 1e-14)  // round-off on tiny triangles
      throw std::logic_error("overlay: B's triangles cover " + std::to_string(covered / a_area) +
                             " of a triangle of A's layout face " + std::to_string(patch));
  }
  return overlay;
}

}  // namespace map
