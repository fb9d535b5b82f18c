#include "embed/problem.hpp"

#include "embed/errors.hpp"
#include "embed/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace embed {

namespace {

struct Box {
  Eigen::Vector3d lo, hi;
  double diagonal() const { return (hi - lo).norm(); }
  Eigen::Vector3d center() const { return 0.5 * (lo + hi); }
};

Box bounding_box(const std::vector<Eigen::Vector3d>& points) {
  Box box{points[0], points[0]};
  for (const auto& p : points) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

std::string fixed(double x, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << x;
  return s.str();
}

}  // namespace

double opposed_area_fraction(const LayoutMesh& layout, const RefinableMesh& target,
                             const std::vector<int>& landmarks) {
  double opposed = 0, total = 0;
  for (auto l_f : layout.faces()) {
    std::vector<int> corners;
    for (auto l_v : layout.fv_range(l_f)) corners.push_back(landmarks[l_v.idx()]);
    Eigen::Vector3d area = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < corners.size(); ++i) {
      area += 0.5 * target.position(corners[i]).cross(target.position(corners[(i + 1) % corners.size()]));
      normal += target.vertex_normal(corners[i]).normalized();
    }
    const double a = area.norm();
    total += a;
    if (area.dot(normal) < 0) opposed += a;
  }
  return total > 0 ? opposed / total : 0.0;
}

double opposed_area_fraction_as_used(const Problem& problem) {
  return problem.layout_flipped ? 1 - problem.opposed_area_fraction : problem.opposed_area_fraction;
}

LayoutSnap layout_snap_named(const std::string& name) {
  if (name == "auto") return LayoutSnap::Auto;
  if (name == "vertices") return LayoutSnap::Vertices;
  if (name == "limit") return LayoutSnap::LimitPoints;
  throw InputError("snap must be auto, vertices or limit, got '" + name + "'");
}

Problem load_problem(const ProblemOptions& options) {
  PolygonSoup target = read_polygon_soup(options.target_path);
  return make_problem(std::move(target), read_polygon_soup(options.layout_path), options);
}

Problem make_problem(PolygonSoup target, PolygonSoup layout, const ProblemOptions& options) {
  Problem problem;
  problem.target_soup = std::move(target);
  problem.target_topology = validate_target(problem.target_soup);
  problem.layout_soup = std::move(layout);
  problem.layout_topology = validate_layout(problem.layout_soup);
  const int num_file_vertices = static_cast<int>(problem.layout_soup.points.size());
  std::vector<int> vertex_in_file(num_file_vertices);  // per layout vertex as used
  std::iota(vertex_in_file.begin(), vertex_in_file.end(), 0);
  if (options.drop_valence_two) {
    problem.layout_soup = without_valence_two(problem.layout_soup, vertex_in_file);
    problem.layout_topology = validate_layout(problem.layout_soup);
  }
  // Landmarks given per vertex of the file: those of the vertices kept.
  auto kept_only = [&](std::vector<int> per_file_vertex) {
    std::vector<int> kept;
    for (int v : vertex_in_file) kept.push_back(per_file_vertex[v]);
    return kept;
  };
  const std::string& layout_name = problem.layout_soup.source;
  const std::string& target_name = problem.target_soup.source;

  const SurfaceTopology& t = problem.target_topology;
  const SurfaceTopology& l = problem.layout_topology;
  if (t.euler_characteristic() != l.euler_characteristic() || t.is_closed() != l.is_closed()) {
    auto describe = [](const SurfaceTopology& s) {
      return std::string(s.is_closed() ? "closed" : "a disk") + ", Euler characteristic " +
             std::to_string(s.euler_characteristic());
    };
    throw InputError(layout_name + ": layout is " + describe(l) + " but target " + target_name + " is " +
                     describe(t) + "; they must match");
  }

  problem.target = RefinableMesh(problem.target_soup);
  problem.layout = make_layout_mesh(problem.layout_soup);
  const int num_layout_vertices = static_cast<int>(problem.layout_soup.points.size());
  if (num_layout_vertices > problem.target.num_vertices())
    throw InputError(layout_name + ": layout has " + std::to_string(num_layout_vertices) +
                     " vertices, more than the target's " +
                     std::to_string(problem.target.num_vertices()));

  if (!options.landmarks_path.empty()) {
    problem.landmarks =
        kept_only(read_landmark_file(options.landmarks_path, num_file_vertices, problem.target.num_vertices()));
    check_landmarks(problem.landmarks, problem.target, options.landmarks_path);
  } else if (!options.landmarks.empty()) {
    const std::string source = "landmarks";
    check_landmark_ids(options.landmarks, num_file_vertices, problem.target.num_vertices(), source);
    problem.landmarks = kept_only(options.landmarks);
    check_landmarks(problem.landmarks, problem.target, source);
  } else {
    const Box target_box = bounding_box(problem.target_soup.points);
    std::vector<Eigen::Vector3d> layout_points = problem.layout_soup.points;
    if (options.fit_layout_to_target) layout_points = fit_to_target(layout_points, problem.target);
    SnappedLandmarks snapped = snap_landmarks(layout_points, problem.target);
    if (options.snap != LayoutSnap::Vertices) {
      // A control mesh lies off the surface it stands for (the bundled
      // fish's up to 11% of the diagonal, its limit points at most 2.3%), and
      // landmarks snapped from its vertices give patches of shapes it never
      // had.
      SnappedLandmarks from_limit =
          snap_landmarks(subdivision_limit_points(problem.layout, layout_points), problem.target);
      auto mean = [](const std::vector<double>& d) { return std::accumulate(d.begin(), d.end(), 0.0) / d.size(); };
      if (options.snap == LayoutSnap::LimitPoints || mean(from_limit.distances) < mean(snapped.distances)) {
        snapped = std::move(from_limit);
        problem.snapped_limit_points = true;
      }
    }
    problem.landmarks = snapped.target_vertices;
    // One warning for all far moves, naming the worst few: a layout modelled
    // off the surface moves many vertices, and a page of lines helps no one.
    const double diagonal = target_box.diagonal();
    std::vector<int> far;
    for (int l_v = 0; l_v < num_layout_vertices; ++l_v)
      if (snapped.distances[l_v] > options.far_snap_fraction * diagonal) far.push_back(l_v);
    std::sort(far.begin(), far.end(), [&](int a, int b) { return snapped.distances[a] > snapped.distances[b]; });
    if (!far.empty()) {
      std::string worst;
      for (size_t k = 0; k < std::min<size_t>(far.size(), 5); ++k)
        worst += (k ? ", " : "") + std::to_string(vertex_in_file[far[k]]) + " (" +
                 fixed(100 * snapped.distances[far[k]] / diagonal, 1) + "% to target vertex " +
                 std::to_string(snapped.target_vertices[far[k]]) + ")";
      problem.warnings.push_back(std::to_string(far.size()) + " layout vertices" +
                                 (problem.snapped_limit_points ? "' limit points" : "") + " moved more than " +
                                 fixed(100 * options.far_snap_fraction, 0) +
                                 "% of the target's bounding-box diagonal to their landmarks; farthest: " + worst +
                                 (far.size() > 5 ? ", ..." : ""));
    }
  }

  problem.opposed_area_fraction = opposed_area_fraction(problem.layout, problem.target, problem.landmarks);
  const bool flip = options.orientation == OrientationPolicy::Flip ||
                    (options.orientation == OrientationPolicy::Auto &&
                     problem.opposed_area_fraction >= options.flip_area_fraction);
  if (flip) {
    problem.layout_soup = reversed(problem.layout_soup);
    problem.layout = make_layout_mesh(problem.layout_soup);
    problem.layout_flipped = true;
    if (options.orientation == OrientationPolicy::Auto)
      problem.warnings.push_back(
          "layout orientation reversed: " + fixed(100 * problem.opposed_area_fraction, 0) +
          "% of its face area faces against the target's normals (use --keep-orientation to prevent)");
  }
  // Whatever the policy, a layout used mostly against the target embeds as
  // its mirror image: paths wind the wrong way round the landmarks and come
  // out much longer (a mirrored fish with --keep-orientation: +67%).
  const double opposed_as_used = opposed_area_fraction_as_used(problem);
  if (opposed_as_used > 0.5)
    problem.warnings.push_back(
        fixed(100 * opposed_as_used, 0) + "% of the layout's face area, as used" +
        (options.orientation == OrientationPolicy::Flip   ? " (reversed by --flip-layout)"
         : options.orientation == OrientationPolicy::Keep ? " (kept by --keep-orientation)"
                                                          : " (kept: under the " +
                                                                fixed(100 * options.flip_area_fraction, 0) +
                                                                "% that reverses it)") +
        ", faces against the target's normals: the embedding is then a mirror image, with paths winding the "
        "wrong way round the landmarks; check the layout's orientation");
  return problem;
}

}  // namespace embed
