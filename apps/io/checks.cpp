#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <locale>
#include <set>
#include <sstream>
#include <stdexcept>

namespace io::checks {

std::string where(const char* writer, const std::string& path) {
  return std::string(writer) + "('" + path + "'): ";
}

std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}

std::string format_uv(const Eigen::Vector2d& t) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << '(' << t.x() << ", " << t.y() << ')';
  return s.str();
}

bool is_unit_color(const std::array<float, 3>& c) {
  return std::all_of(c.begin(), c.end(),
                     [](float x) { return std::isfinite(x) && x >= 0.0f && x <= 1.0f; });
}

void check_surface(const char* writer, const std::string& path, const LabeledSurface& s) {
  const std::size_t n = s.points.size();
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    for (int v : s.triangles[t]) {
      if (v < 0 || static_cast<std::size_t>(v) >= n) {
        throw std::invalid_argument(where(writer, path) + "triangle " + std::to_string(t) +
                                    " references point " + std::to_string(v) + " but there are " +
                                    std::to_string(n) + " points");
      }
    }
  }
  if (!s.face_labels.empty() && s.face_labels.size() != s.triangles.size()) {
    throw std::invalid_argument(where(writer, path) + std::to_string(s.face_labels.size()) +
                                " face labels for " + std::to_string(s.triangles.size()) +
                                " triangles (need one per triangle, or none)");
  }
}

void check_polylines(const char* writer, const std::string& path, const LabeledPolylines& p) {
  const std::size_t n = p.points.size();
  for (std::size_t l = 0; l < p.lines.size(); ++l) {
    const auto& line = p.lines[l];
    if (line.size() < 2) {
      throw std::invalid_argument(where(writer, path) + "polyline " + std::to_string(l) + " has " +
                                  std::to_string(line.size()) + " points (need at least 2)");
    }
    for (int v : line) {
      if (v < 0 || static_cast<std::size_t>(v) >= n) {
        throw std::invalid_argument(where(writer, path) + "polyline " + std::to_string(l) +
                                    " references point " + std::to_string(v) + " but there are " +
                                    std::to_string(n) + " points");
      }
    }
  }
  if (!p.line_ids.empty() && p.line_ids.size() != p.lines.size()) {
    throw std::invalid_argument(where(writer, path) + std::to_string(p.line_ids.size()) +
                                " line ids for " + std::to_string(p.lines.size()) +
                                " polylines (need one per polyline, or none)");
  }
}

void check_polygon_surface(const std::string& prefix, const PolygonSurface& s) {
  const std::size_t n = s.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!s.points[i].allFinite()) {
      throw std::invalid_argument(prefix + "point " + std::to_string(i) + " is not finite " +
                                  format_point(s.points[i]));
    }
  }
  for (std::size_t f = 0; f < s.polygons.size(); ++f) {
    const auto& polygon = s.polygons[f];
    if (polygon.size() < 3) {
      throw std::invalid_argument(prefix + "polygon " + std::to_string(f) + " has " +
                                  std::to_string(polygon.size()) + " points (need at least 3)");
    }
    for (int v : polygon) {
      if (v < 0 || static_cast<std::size_t>(v) >= n) {
        throw std::invalid_argument(prefix + "polygon " + std::to_string(f) + " references point " +
                                    std::to_string(v) + " but there are " + std::to_string(n) +
                                    " points");
      }
    }
  }

  std::set<std::string> names;
  auto check_array = [&](const char* kind, std::size_t index, const std::string& name,
                         std::size_t size) {
    if (name.empty()) {
      throw std::invalid_argument(prefix + kind + " cell array " + std::to_string(index) +
                                  " has an empty name");
    }
    if (!names.insert(name).second) {
      throw std::invalid_argument(prefix + "cell array name '" + name + "' is used twice");
    }
    if (size != s.polygons.size()) {
      throw std::invalid_argument(prefix + kind + " cell array '" + name + "' has " +
                                  std::to_string(size) + " values for " +
                                  std::to_string(s.polygons.size()) +
                                  " polygons (need one per polygon)");
    }
  };
  for (std::size_t a = 0; a < s.int_cell_data.size(); ++a) {
    check_array("int", a, s.int_cell_data[a].first, s.int_cell_data[a].second.size());
  }
  for (std::size_t a = 0; a < s.double_cell_data.size(); ++a) {
    check_array("double", a, s.double_cell_data[a].first, s.double_cell_data[a].second.size());
  }
}

void check_textured_surface(const std::string& prefix, const TexturedSurface& s) {
  const std::size_t n = s.points.size();
  // glTF stores 32-bit floats; a larger coordinate would become infinite.
  constexpr double float_max = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (!s.points[i].allFinite()) {
      throw std::invalid_argument(prefix + "point " + std::to_string(i) + " is not finite " +
                                  format_point(s.points[i]));
    }
    if (s.points[i].cwiseAbs().maxCoeff() > float_max) {
      throw std::invalid_argument(prefix + "point " + std::to_string(i) + " " +
                                  format_point(s.points[i]) + " does not fit a 32-bit float");
    }
  }
  if (s.texcoords.size() != n) {
    throw std::invalid_argument(prefix + std::to_string(s.texcoords.size()) +
                                " texture coordinates for " + std::to_string(n) +
                                " points (need one per point)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& t = s.texcoords[i];
    if (!t.allFinite()) {
      throw std::invalid_argument(prefix + "texture coordinate " + std::to_string(i) +
                                  " is not finite " + format_uv(t));
    }
    if (t.cwiseAbs().maxCoeff() > float_max || std::abs(1.0 - t.y()) > float_max) {
      throw std::invalid_argument(prefix + "texture coordinate " + std::to_string(i) + " " +
                                  format_uv(t) + " does not fit a 32-bit float");
    }
  }
  if (s.triangles.empty()) {
    throw std::invalid_argument(prefix + "no triangles (need at least one)");
  }
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    for (int v : s.triangles[t]) {
      if (v < 0 || static_cast<std::size_t>(v) >= n) {
        throw std::invalid_argument(prefix + "triangle " + std::to_string(t) +
                                    " references point " + std::to_string(v) + " but there are " +
                                    std::to_string(n) + " points");
      }
    }
  }
}

void check_image(const std::string& prefix, const RgbImage& image) {
  if (image.width < 1 || image.height < 1) {
    throw std::invalid_argument(prefix + "image size " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " (need at least 1 x 1 pixels)");
  }
  const std::size_t expected = static_cast<std::size_t>(image.width) *
                               static_cast<std::size_t>(image.height) * 3;
  if (image.rgb.size() != expected) {
    throw std::invalid_argument(prefix + "image of " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " pixels has " +
                                std::to_string(image.rgb.size()) + " bytes (need " +
                                std::to_string(expected) + ", 3 per pixel)");
  }
}

void check_render_options(const std::string& prefix, const RenderOptions& options) {
  constexpr int max_size = 16384;
  if (options.width < 1 || options.height < 1 || options.width > max_size ||
      options.height > max_size) {
    throw std::invalid_argument(prefix + "image size " + std::to_string(options.width) + " x " +
                                std::to_string(options.height) + " (need 1 to " +
                                std::to_string(max_size) + " pixels each way)");
  }
  for (const auto& [name, v] : {std::pair{"view direction", &options.view_direction}, {"up vector", &options.up}}) {
    if (*v && (!(*v)->allFinite() || !((*v)->norm() > 0.0))) {
      throw std::invalid_argument(prefix + name + " " + format_point(**v) + " is not a finite non-zero vector");
    }
  }
  if (!is_unit_color(options.background)) {
    throw std::invalid_argument(prefix + "background colour components must be in [0, 1]");
  }
  for (std::size_t i = 0; i < options.views.size(); ++i) {
    const View& v = options.views[i];
    const bool unit = v.direction.allFinite() && v.up.allFinite() && std::abs(v.direction.norm() - 1) < 1e-6 &&
                      std::abs(v.up.norm() - 1) < 1e-6 && std::abs(v.direction.dot(v.up)) < 1e-6;
    if (!unit) {
      throw std::invalid_argument(prefix + "view " + std::to_string(i) + " (direction " +
                                  format_point(v.direction) + ", up " + format_point(v.up) +
                                  ") is not a pair of orthogonal unit vectors");
    }
  }
  if (const auto& bar = options.color_bar) {
    if (bar->ramp.empty()) throw std::invalid_argument(prefix + "colour bar without colours");
    const bool colors_ok = std::all_of(bar->ramp.begin(), bar->ramp.end(), is_unit_color) &&
                           std::all_of(bar->swatches.begin(), bar->swatches.end(),
                                       [](const auto& s) { return is_unit_color(s.first); });
    if (!colors_ok) throw std::invalid_argument(prefix + "colour bar: colour components must be in [0, 1]");
    for (const auto& [at, label] : bar->ticks) {
      if (!(at >= 0.0 && at <= 1.0)) {
        std::ostringstream position;
        position.imbue(std::locale::classic());
        position << at;
        throw std::invalid_argument(prefix + "colour bar: tick '" + label + "' at " + position.str() +
                                    " is not in [0, 1]");
      }
    }
  }
}

}  // namespace io::checks
