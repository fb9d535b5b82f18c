#pragma once
// Small helpers shared by the tests: temporary files and soups on disk.
#include "embed/polygon_soup.hpp"
#include "embed/shapes.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace embed::testing {

/// A fresh directory under the system temp dir, removed at scope exit.
class TempDir {
public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("le-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

inline std::string write_obj(const std::string& path, const PolygonSoup& soup) {
  std::ofstream out(path);
  out.precision(17);
  for (const auto& p : soup.points) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& f : soup.faces) {
    out << 'f';
    for (int v : f) out << ' ' << v + 1;
    out << '\n';
  }
  return path;
}

/// Exit code and combined stdout/stderr of a shell command line.
struct CommandResult {
  int exit_code;
  std::string output;
};
inline CommandResult run_command(const std::string& command_line, const TempDir& dir) {
  const std::string log = dir.file("log.txt");
  const int status = std::system((command_line + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

inline std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// A disk layout of 2 x 2 quads with corners at (2 + 4i, 2 + 4j), for
/// shapes::grid_disk(12, 12): every layout edge is a run of 4 grid edges.
inline PolygonSoup grid_disk_layout() {
  PolygonSoup layout;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) layout.points.emplace_back(2 + 4 * i, 2 + 4 * j, 0);
  auto id = [](int i, int j) { return j * 3 + i; };
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) layout.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return layout;
}

/// The cube layout with a vertex of valence 2 at the middle of every edge
/// (octagons), all vertices on the unit sphere.
inline PolygonSoup octagon_cube() {
  const PolygonSoup cube = shapes::cube_layout();
  PolygonSoup s;
  s.source = "octagons.obj";
  s.points = cube.points;
  std::map<std::pair<int, int>, int> middle;
  for (const auto& f : cube.faces) {
    std::vector<int> octagon;
    for (size_t k = 0; k < f.size(); ++k) {
      const int a = f[k], b = f[(k + 1) % f.size()];
      const auto key = std::minmax(a, b);
      if (!middle.count(key)) {
        middle[key] = static_cast<int>(s.points.size());
        s.points.push_back((cube.points[a] + cube.points[b]).normalized());
      }
      octagon.push_back(a);
      octagon.push_back(middle[key]);
    }
    s.faces.push_back(octagon);
  }
  return s;
}

/// Path of a file in ../shared/data. Throws (the test fails) when it is not
/// there: CI always has the data, and a silent skip would pass unseen.
inline std::string shared_data(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(LE_SHARED_DATA) / relative;
  if (!std::filesystem::exists(p))
    throw std::runtime_error("shared test data " + p.string() + " not found (the tests need ../shared/data)");
  return p.string();
}

/// Each layout vertex on the nearest target vertex, by brute force (an
/// independent check of landmark snapping, and a way to place landmarks).
inline std::vector<int> nearest_vertices(const PolygonSoup& target, const PolygonSoup& layout) {
  std::vector<int> out;
  for (const auto& q : layout.points) {
    int best = 0;
    for (int v = 0; v < static_cast<int>(target.points.size()); ++v)
      if ((target.points[v] - q).norm() < (target.points[best] - q).norm()) best = v;
    out.push_back(best);
  }
  return out;
}

}  // namespace embed::testing
