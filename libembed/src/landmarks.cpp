#include "embed/landmarks.hpp"

#include "embed/errors.hpp"
#include "embed/polygon_soup.hpp"
#include "embed/refinable_mesh.hpp"
#include "text.hpp"

#include <CGAL/Orthogonal_incremental_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Euclidean_distance.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>
#include <boost/iterator/counting_iterator.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace embed {

namespace {

void check_landmark_count(const std::vector<int>& ids, int num_layout_vertices, const std::string& source) {
  if (num_layout_vertices >= 0 && static_cast<int>(ids.size()) != num_layout_vertices)
    throw InputError(source + ": has " + std::to_string(ids.size()) + " landmarks but the layout has " +
                     std::to_string(num_layout_vertices) + " vertices");
  if (ids.empty()) throw InputError(source + ": contains no landmarks");
}

}  // namespace

std::vector<int> read_landmark_file(const std::string& path, int num_layout_vertices,
                                    int num_target_vertices) {
  detail::require_regular_file(path);
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open landmark file");
  std::vector<int> ids;
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& problem) {
    throw InputError(path + ": line " + std::to_string(line_no) + ": " + problem);
  };
  while (std::getline(in, line)) {
    ++line_no;
    // Everything after '#' is a comment.
    line = line.substr(0, line.find('#'));
    std::istringstream tokens(line);
    std::vector<std::string> words;
    for (std::string w; tokens >> w;) words.push_back(w);
    if (words.empty()) continue;
    size_t first = 0;
    if (words[0] == "lk") {
      if (words.size() != 2) fail("expected 'lk id'");
      first = 1;
    } else if (words.size() != 1 && words.size() != 4) {
      fail("expected 'id', 'id x y z' or 'lk id', found " + std::to_string(words.size()) + " fields");
    }
    // The coordinates of 'id x y z' are informative only and not read.
    const std::string& id_text = words[first];
    long long id = 0;
    size_t used = 0;
    try {
      id = std::stoll(id_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != id_text.size()) fail(detail::excerpt(id_text) + " is not a vertex index");
    if (id < 0 || id >= num_target_vertices)
      fail("vertex index " + std::to_string(id) + " out of range (target has " +
           std::to_string(num_target_vertices) + " vertices)");
    ids.push_back(static_cast<int>(id));
  }
  check_landmark_count(ids, num_layout_vertices, path);
  return ids;
}

void check_landmark_ids(const std::vector<int>& ids, int num_layout_vertices, int num_target_vertices,
                        const std::string& source) {
  check_landmark_count(ids, num_layout_vertices, source);
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] < 0 || ids[i] >= num_target_vertices)
      throw InputError(source + ": landmark " + std::to_string(i) + ": vertex index " + std::to_string(ids[i]) +
                       " out of range (target has " + std::to_string(num_target_vertices) + " vertices)");
}

void check_landmarks(const std::vector<int>& landmarks, const RefinableMesh& target, const std::string& source) {
  std::vector<int> owner(target.num_vertices(), -1);
  for (int i = 0; i < static_cast<int>(landmarks.size()); ++i) {
    const int t_v = landmarks[i];
    if (owner[t_v] >= 0)
      throw InputError(source + ": landmarks " + std::to_string(owner[t_v]) + " and " + std::to_string(i) +
                       " both sit on target vertex " + std::to_string(t_v));
    owner[t_v] = i;
    if (target.is_boundary_vertex(t_v))
      throw InputError(source + ": landmark " + std::to_string(i) + " (target vertex " + std::to_string(t_v) +
                       ") lies on the target boundary; landmarks must be interior");
  }
}

namespace {

/// Nearest-vertex queries on the target (CGAL kd-tree over vertex indices).
class VertexTree {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Point = Kernel::Point_3;
  using PointMap = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<int, PointMap, CGAL::Search_traits_3<Kernel>>;
  using Distance = CGAL::Distance_adapter<int, PointMap, CGAL::Euclidean_distance<CGAL::Search_traits_3<Kernel>>>;
  using Search = CGAL::Orthogonal_incremental_neighbor_search<Traits, Distance>;
  using Tree = Search::Tree;

public:
  explicit VertexTree(const RefinableMesh& target) {
    points_.reserve(target.num_vertices());
    for (int v = 0; v < target.num_vertices(); ++v) {
      const auto& p = target.position(v);
      points_.emplace_back(p.x(), p.y(), p.z());
    }
    map_ = CGAL::make_property_map(points_);
    tree_ = std::make_unique<Tree>(boost::counting_iterator<int>(0),
                                   boost::counting_iterator<int>(target.num_vertices()), Tree::Splitter(),
                                   Traits(map_));
  }
  /// Nearest vertex for which `accept` holds, or -1.
  template <class Accept>
  int nearest(const Eigen::Vector3d& q, Accept accept) const {
    Search search(*tree_, Point(q.x(), q.y(), q.z()), 0.0, true, Distance(map_));
    for (auto it = search.begin(); it != search.end(); ++it)
      if (accept(it->first)) return it->first;
    return -1;
  }

private:
  std::vector<Point> points_;
  PointMap map_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace

SnappedLandmarks snap_landmarks(const std::vector<Eigen::Vector3d>& layout_points,
                                const RefinableMesh& target) {
  const VertexTree tree(target);
  SnappedLandmarks result;
  std::vector<char> taken(target.num_vertices(), 0);
  for (const auto& q : layout_points) {
    const int chosen = tree.nearest(q, [&](int v) { return !taken[v] && !target.is_boundary_vertex(v); });
    if (chosen < 0) throw InputError("layout has more vertices than the target has interior vertices");
    taken[chosen] = 1;
    result.target_vertices.push_back(chosen);
    result.distances.push_back((target.position(chosen) - q).norm());
  }
  return result;
}

std::vector<int> read_landmarks(const std::string& path, const RefinableMesh& target) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  std::vector<int> landmarks;
  if (extension == ".obj" || extension == ".off" || extension == ".ply" || extension == ".stl") {
    const PolygonSoup soup = read_polygon_soup(path);
    if (static_cast<int>(soup.points.size()) > target.num_vertices())
      throw InputError(path + ": has " + std::to_string(soup.points.size()) + " vertices, more than the target's " +
                       std::to_string(target.num_vertices()));
    landmarks = snap_landmarks(soup.points, target).target_vertices;
  } else {
    landmarks = read_landmark_file(path, -1, target.num_vertices());
  }
  check_landmarks(landmarks, target, path);
  return landmarks;
}

std::vector<Eigen::Vector3d> fit_to_target(std::vector<Eigen::Vector3d> points, const RefinableMesh& target) {
  auto box_of = [](auto begin, auto end) {
    Eigen::AlignedBox3d box;
    for (auto it = begin; it != end; ++it) box.extend(*it);
    return box;
  };
  std::vector<Eigen::Vector3d> target_points;
  for (int v = 0; v < target.num_vertices(); ++v) target_points.push_back(target.position(v));
  const auto target_box = box_of(target_points.begin(), target_points.end());
  const auto box = box_of(points.begin(), points.end());
  const double diagonal = box.diagonal().norm();
  if (!(diagonal > 0)) return points;
  const double initial_scale = target_box.diagonal().norm() / diagonal;
  for (auto& p : points) p = target_box.center() + initial_scale * (p - box.center());

  // Refine scale and translation by least squares against the nearest
  // target vertices (ICP restricted to uniform scaling and translation).
  const VertexTree tree(target);
  for (int iteration = 0; iteration < 20; ++iteration) {
    std::vector<Eigen::Vector3d> nearest;
    for (const auto& p : points) nearest.push_back(target.position(tree.nearest(p, [](int) { return true; })));
    Eigen::Vector3d mean_p = Eigen::Vector3d::Zero(), mean_q = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < points.size(); ++i) {
      mean_p += points[i];
      mean_q += nearest[i];
    }
    mean_p /= points.size();
    mean_q /= points.size();
    double num = 0, den = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      num += (points[i] - mean_p).dot(nearest[i] - mean_q);
      den += (points[i] - mean_p).squaredNorm();
    }
    const double scale = den > 0 ? num / den : 1.0;
    if (!(scale > 0)) break;
    double moved = 0;
    for (auto& p : points) {
      const Eigen::Vector3d q = mean_q + scale * (p - mean_p);
      moved = std::max(moved, (q - p).norm());
      p = q;
    }
    if (moved < 1e-9 * target_box.diagonal().norm()) break;
  }
  return points;
}

}  // namespace embed
