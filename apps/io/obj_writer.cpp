// Wavefront OBJ writers (see io/obj_writer.hpp).
#include "io/obj_writer.hpp"

#include "checks.hpp"

#include <fstream>
#include <locale>
#include <stdexcept>
#include <ostream>
#include <string>
#include <vector>

namespace io {

using checks::check_polygon_surface;
using checks::check_surface;
using checks::where;

namespace {

/// Writes the `v` lines of `points`, then `write_faces(out)`, into `path`.
template <class WriteFaces>
void write_obj_file(const std::string& path, const std::vector<Eigen::Vector3d>& points, WriteFaces write_faces) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("write_obj: cannot open '" + path + "' for writing");
  out.imbue(std::locale::classic());  // '.' as decimal point whatever the global locale
  out.precision(17);                  // round-trips every double
  for (const auto& p : points) {
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  write_faces(out);
  out.close();
  if (!out) throw std::runtime_error("write_obj: error while writing '" + path + "'");
}

}  // namespace

void write_obj(const std::string& path, const LabeledSurface& surface) {
  check_surface("write_obj", path, surface);
  write_obj_file(path, surface.points, [&](std::ostream& out) {
    for (const auto& t : surface.triangles) {
      out << "f " << t[0] + 1LL << ' ' << t[1] + 1LL << ' ' << t[2] + 1LL << '\n';
    }
  });
}

void write_obj(const std::string& path, const PolygonSurface& surface) {
  check_polygon_surface(where("write_obj", path), surface);
  write_obj_file(path, surface.points, [&](std::ostream& out) {
    for (const auto& polygon : surface.polygons) {
      out << 'f';
      for (int v : polygon) out << ' ' << v + 1LL;
      out << '\n';
    }
  });
}

}  // namespace io
