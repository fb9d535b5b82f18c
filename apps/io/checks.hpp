#pragma once
// Input checks shared by the writers and the renderer (private to apps/io):
// each throws std::invalid_argument whose message starts with `prefix`, or
// with "FUNCTION('path'): " from where().
#include "io/render.hpp"
#include "io/surfaces.hpp"

#include <Eigen/Core>
#include <array>
#include <string>

namespace io::checks {

/// "FUNCTION('path'): ", the start of every message.
std::string where(const char* function, const std::string& path);
std::string format_point(const Eigen::Vector3d& p);
std::string format_uv(const Eigen::Vector2d& t);
bool is_unit_color(const std::array<float, 3>& c);

void check_surface(const char* writer, const std::string& path, const LabeledSurface& s);
void check_polylines(const char* writer, const std::string& path, const LabeledPolylines& p);
/// `prefix` is "write_vtp('path'): " or, for a render layer,
/// "render_png('path'): layer 2: ".
void check_polygon_surface(const std::string& prefix, const PolygonSurface& s);
/// `prefix` is "write_textured_glb('path'): " or, for a render,
/// "render_textured_png('path'): surface 1: ".
void check_textured_surface(const std::string& prefix, const TexturedSurface& s);
/// `prefix` is e.g. "encode_png: " or "write_textured_glb('path'): ".
void check_image(const std::string& prefix, const RgbImage& image);
/// Image size, view direction and background of `options`; `prefix` is
/// "render_png('path'): " or similar.
void check_render_options(const std::string& prefix, const RenderOptions& options);

}  // namespace io::checks
