#include "embed/landmarks.hpp"

#include "embed/errors.hpp"
#include "embed/refinable_mesh.hpp"

#include <CGAL/Orthogonal_incremental_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Euclidean_distance.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>
#include <boost/iterator/counting_iterator.hpp>

#include <fstream>
#include <sstream>

namespace embed {

std::vector<int> read_landmark_file(const std::string& path, int num_layout_vertices,
                                    int num_target_vertices) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open landmark file");
  std::vector<int> ids;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream tokens(line);
    std::string first;
    if (!(tokens >> first) || first[0] == '#') continue;
    std::string id_text = first;
    if (first == "lk" && !(tokens >> id_text))
      throw InputError(path + ": line " + std::to_string(line_no) + ": 'lk' without a vertex index");
    long long id = 0;
    size_t used = 0;
    try {
      id = std::stoll(id_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != id_text.size())
      throw InputError(path + ": line " + std::to_string(line_no) + ": '" + id_text +
                       "' is not a vertex index");
    double coordinate;
    int coordinates = 0;
    while (tokens >> coordinate) ++coordinates;
    if (!tokens.eof() || (coordinates != 0 && coordinates != 3))
      throw InputError(path + ": line " + std::to_string(line_no) +
                       ": expected 'id', 'id x y z' or 'lk id'");
    if (id < 0 || id >= num_target_vertices)
      throw InputError(path + ": line " + std::to_string(line_no) + ": vertex index " +
                       std::to_string(id) + " out of range (target has " +
                       std::to_string(num_target_vertices) + " vertices)");
    ids.push_back(static_cast<int>(id));
  }
  if (static_cast<int>(ids.size()) != num_layout_vertices)
    throw InputError(path + ": has " + std::to_string(ids.size()) + " landmarks but the layout has " +
                     std::to_string(num_layout_vertices) + " vertices");
  return ids;
}

SnappedLandmarks snap_landmarks(const std::vector<Eigen::Vector3d>& layout_points,
                                const RefinableMesh& target) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Point = Kernel::Point_3;
  std::vector<Point> points;
  points.reserve(target.num_vertices());
  for (int v = 0; v < target.num_vertices(); ++v) {
    const auto& p = target.position(v);
    points.emplace_back(p.x(), p.y(), p.z());
  }
  using PointMap = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<int, PointMap, CGAL::Search_traits_3<Kernel>>;
  using Distance = CGAL::Distance_adapter<int, PointMap, CGAL::Euclidean_distance<CGAL::Search_traits_3<Kernel>>>;
  using Search = CGAL::Orthogonal_incremental_neighbor_search<Traits, Distance>;
  using Tree = Search::Tree;
  PointMap point_map = CGAL::make_property_map(points);
  Tree tree(boost::counting_iterator<int>(0), boost::counting_iterator<int>(target.num_vertices()),
            Tree::Splitter(), Traits(point_map));

  SnappedLandmarks result;
  std::vector<char> taken(target.num_vertices(), 0);
  for (const auto& q : layout_points) {
    Search search(tree, Point(q.x(), q.y(), q.z()), 0.0, true, Distance(point_map));
    int chosen = -1;
    for (auto it = search.begin(); it != search.end(); ++it) {
      const int v = it->first;
      if (taken[v] || target.is_boundary_vertex(v)) continue;
      chosen = v;
      break;
    }
    if (chosen < 0) throw InputError("layout has more vertices than the target has interior vertices");
    taken[chosen] = 1;
    result.target_vertices.push_back(chosen);
    result.distances.push_back((target.position(chosen) - q).norm());
  }
  return result;
}

}  // namespace embed
