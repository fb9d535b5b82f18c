// The offscreen renderers (see io/render.hpp). Everything is validated
// before a file is touched (std::invalid_argument naming the function, the
// file and the offending element); failures to render or write throw
// std::runtime_error naming the path. The X display handling, camera,
// offscreen window and PNG encoding shared by both are in render_util.hpp.
#include "io/render.hpp"

#include "checks.hpp"
#include "render_util.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTexture.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

namespace {

using checks::check_image;
using checks::check_polygon_surface;
using checks::check_textured_surface;
using checks::is_unit_color;
using checks::where;
using render_util::to_vtk_image;
using writer_util::make_polygon_polydata;
using writer_util::vertex_normals;

void check_render_input(const std::string& path, const std::vector<RenderLayer>& layers,
                        const RenderOptions& options) {
  const std::string prefix = where("render_png", path);
  checks::check_render_options(prefix, options);
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const RenderLayer& layer = layers[l];
    const std::string layer_prefix = prefix + "layer " + std::to_string(l) + ": ";
    check_polygon_surface(layer_prefix, layer.surface);
    if (!layer.colors.empty() && layer.colors.size() != layer.surface.polygons.size()) {
      throw std::invalid_argument(layer_prefix + std::to_string(layer.colors.size()) +
                                  " colours for " + std::to_string(layer.surface.polygons.size()) +
                                  " polygons (need one per polygon, or none)");
    }
    const bool colors_ok = std::all_of(layer.colors.begin(), layer.colors.end(), is_unit_color);
    if (!colors_ok || !is_unit_color(layer.color) || !is_unit_color(layer.edge_color) ||
        !is_unit_color(layer.segment_color)) {
      throw std::invalid_argument(layer_prefix + "colour components must be in [0, 1]");
    }
    for (std::size_t i = 0; i < layer.segments.size(); ++i) {
      for (int v : layer.segments[i]) {
        if (v < 0 || static_cast<std::size_t>(v) >= layer.surface.points.size()) {
          throw std::invalid_argument(layer_prefix + "segment " + std::to_string(i) + " references point " +
                                      std::to_string(v) + " but there are " +
                                      std::to_string(layer.surface.points.size()) + " points");
        }
      }
    }
    if (!(layer.line_width > 0.0f && layer.line_width <= 100.0f)) {
      throw std::invalid_argument(layer_prefix + "line width " + std::to_string(layer.line_width) +
                                  " is not in (0, 100]");
    }
    if (!(layer.ambient >= 0.0f && layer.ambient < 1.0f)) {
      throw std::invalid_argument(layer_prefix + "ambient " + std::to_string(layer.ambient) + " is not in [0, 1)");
    }
    if (!(layer.opacity >= 0.0f && layer.opacity <= 1.0f)) {
      throw std::invalid_argument(layer_prefix + "opacity " + std::to_string(layer.opacity) +
                                  " is not in [0, 1]");
    }
  }
}

unsigned char to_byte(float c) {
  return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

vtkSmartPointer<vtkActor> make_actor(const RenderLayer& layer) {
  vtkSmartPointer<vtkPolyData> poly = make_polygon_polydata(layer.surface);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  if (!layer.colors.empty()) {
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetName("colors");
    colors->SetNumberOfComponents(3);
    colors->SetNumberOfTuples(static_cast<vtkIdType>(layer.colors.size()));
    for (std::size_t i = 0; i < layer.colors.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        colors->SetTypedComponent(static_cast<vtkIdType>(i), k, to_byte(layer.colors[i][k]));
      }
    }
    poly->GetCellData()->SetScalars(colors);
    mapper->ScalarVisibilityOn();
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToDirectScalars();
  } else {
    mapper->ScalarVisibilityOff();
  }
  // Layers drawn over the same surface (patches over a mesh, edges and
  // segments over faces) should not z-fight: polygons are pushed back.
  mapper->SetResolveCoincidentTopologyToPolygonOffset();

  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  vtkProperty* property = actor->GetProperty();
  property->SetColor(layer.color[0], layer.color[1], layer.color[2]);
  property->SetOpacity(layer.opacity);
  if (layer.ambient > 0.0f) {
    property->SetAmbient(layer.ambient);
    property->SetDiffuse(1.0f - layer.ambient);
  }
  property->SetEdgeVisibility(layer.show_edges ? 1 : 0);
  property->SetEdgeColor(layer.edge_color[0], layer.edge_color[1], layer.edge_color[2]);
  property->SetLineWidth(1.0f);
  return actor;
}

/// The layer's segments as wide lines (null without segments).
vtkSmartPointer<vtkActor> make_segment_actor(const RenderLayer& layer) {
  if (layer.segments.empty()) return nullptr;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const auto& p : layer.surface.points) points->InsertNextPoint(p.x(), p.y(), p.z());
  vtkNew<vtkCellArray> lines;
  for (const auto& s : layer.segments) {
    const vtkIdType ids[2] = {s[0], s[1]};
    lines->InsertNextCell(2, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  vtkProperty* property = actor->GetProperty();
  property->SetColor(layer.segment_color[0], layer.segment_color[1], layer.segment_color[2]);
  property->SetOpacity(layer.opacity);
  property->SetLineWidth(layer.line_width);
  property->LightingOff();
  return actor;
}

vtkSmartPointer<vtkActor> make_textured_actor(const TexturedSurface& s, vtkTexture* texture) {
  const std::vector<Eigen::Vector3d> normals = vertex_normals(s);
  const auto n = static_cast<vtkIdType>(s.points.size());

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetName("texcoords");
  tcoords->SetNumberOfComponents(2);
  tcoords->SetNumberOfTuples(n);
  vtkNew<vtkFloatArray> point_normals;
  point_normals->SetName("normals");
  point_normals->SetNumberOfComponents(3);
  point_normals->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = s.points[i];
    points->SetPoint(i, p.x(), p.y(), p.z());
    tcoords->SetTypedTuple(i, std::array<float, 2>{static_cast<float>(s.texcoords[i].x()),
                                                   static_cast<float>(s.texcoords[i].y())}
                                  .data());
    point_normals->SetTypedTuple(i, normals[i].cast<float>().eval().data());
  }

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(writer_util::make_cell_array(s.triangles));
  poly->GetPointData()->SetTCoords(tcoords);
  poly->GetPointData()->SetNormals(point_normals);

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();

  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetTexture(texture);
  actor->GetProperty()->SetColor(1.0, 1.0, 1.0);  // the texture's colours unchanged
  return actor;
}

/// Fraction of the image height the colour bar's strip takes (0 without one).
double color_bar_fraction(const RenderOptions& options) {
  if (!options.color_bar) return 0.0;
  return std::min(0.5, std::max(0.1, 70.0 / options.height));
}

/// Viewport i of n, left to right, above the colour bar's strip.
void set_panel_viewport(vtkRenderer* renderer, std::size_t i, std::size_t n, const RenderOptions& options) {
  const double w = static_cast<double>(n);
  renderer->SetViewport(static_cast<double>(i) / w, color_bar_fraction(options), static_cast<double>(i + 1) / w, 1.0);
  renderer->SetBackground(options.background[0], options.background[1], options.background[2]);
}

vtkSmartPointer<vtkTextActor> make_text(const std::string& text, int font_size, double x, double y) {
  auto actor = vtkSmartPointer<vtkTextActor>::New();
  actor->SetInput(text.c_str());
  actor->GetTextProperty()->SetFontSize(font_size);
  actor->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  actor->GetPositionCoordinate()->SetValue(x, y);
  return actor;
}

/// Top of the models' room in each viewport (view coordinates): below the
/// titles' lines, which start at the top.
double title_top(const RenderOptions& options) {
  std::size_t lines = 0;
  for (const auto& t : options.titles) lines = std::max<std::size_t>(lines, 1 + std::count(t.begin(), t.end(), '\n'));
  if (lines == 0) return 1.0;
  // Font size height / 30 pixels; a line is about 1.2 of it, and the panel
  // is (1 - colour bar) of the height, 2 view units tall.
  const double line = 1.2 * std::max(12, options.height / 30) / (options.height * (1.0 - color_bar_fraction(options)));
  // Many lines on a small image: the models keep at least the lower half.
  return std::max(0.0, 1.0 - 2.0 * (0.06 + line * static_cast<double>(lines)));
}

void add_title(vtkRenderer* renderer, const RenderOptions& options, std::size_t i) {
  if (options.titles.empty()) return;
  auto title = make_text(options.titles[i], std::max(12, options.height / 30), 0.03, 0.94);
  title->GetTextProperty()->SetVerticalJustificationToTop();
  renderer->AddActor2D(title);
}

/// Rectangles in normalized viewport coordinates, one colour each.
vtkSmartPointer<vtkActor2D> make_rectangles(const std::vector<std::array<double, 4>>& boxes,
                                            const std::vector<std::array<float, 3>>& colors) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkUnsignedCharArray> scalars;
  scalars->SetNumberOfComponents(3);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto [x0, y0, x1, y1] = boxes[i];
    const vtkIdType first = points->GetNumberOfPoints();
    points->InsertNextPoint(x0, y0, 0.0);
    points->InsertNextPoint(x1, y0, 0.0);
    points->InsertNextPoint(x1, y1, 0.0);
    points->InsertNextPoint(x0, y1, 0.0);
    const vtkIdType quad[4] = {first, first + 1, first + 2, first + 3};
    cells->InsertNextCell(4, quad);
    const unsigned char rgb[3] = {to_byte(colors[i][0]), to_byte(colors[i][1]), to_byte(colors[i][2])};
    scalars->InsertNextTypedTuple(rgb);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(cells);
  poly->GetCellData()->SetScalars(scalars);
  vtkNew<vtkCoordinate> coordinate;
  coordinate->SetCoordinateSystemToNormalizedViewport();
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(poly);
  mapper->SetTransformCoordinate(coordinate);
  mapper->ScalarVisibilityOn();
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  auto actor = vtkSmartPointer<vtkActor2D>::New();
  actor->SetMapper(mapper);
  return actor;
}

/// The strip along the bottom: caption over the ramp, tick labels under
/// it, swatches with their labels to its right.
vtkSmartPointer<vtkRenderer> make_color_bar_renderer(const ColorBar& bar, const RenderOptions& options) {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetViewport(0.0, 0.0, 1.0, color_bar_fraction(options));
  renderer->SetBackground(options.background[0], options.background[1], options.background[2]);
  const int strip_px = std::max(1, static_cast<int>(color_bar_fraction(options) * options.height));
  const int font = std::max(10, std::min(options.height / 40, strip_px / 4));
  // The ramp spans the left half of the strip, the swatches follow it.
  const double x0 = 0.03, x1 = 0.5, y0 = 0.35, y1 = 0.6;
  std::vector<std::array<double, 4>> boxes;
  std::vector<std::array<float, 3>> colors;
  const double step = (x1 - x0) / static_cast<double>(bar.ramp.size());
  for (std::size_t i = 0; i < bar.ramp.size(); ++i) {
    boxes.push_back({x0 + step * static_cast<double>(i), y0, x0 + step * static_cast<double>(i + 1), y1});
    colors.push_back(bar.ramp[i]);
  }
  double x = x1 + 0.04;
  for (const auto& [color, label] : bar.swatches) {
    boxes.push_back({x, y0, x + 0.025, y1});
    colors.push_back(color);
    auto text = make_text(label, font, x + 0.032, 0.5 * (y0 + y1));
    text->GetTextProperty()->SetVerticalJustificationToCentered();
    renderer->AddActor2D(text);
    // Room for the label: about 0.6 font sizes per character.
    x += 0.06 + 0.6 * font * static_cast<double>(label.size()) / options.width;
  }
  renderer->AddActor2D(make_rectangles(boxes, colors));
  if (!bar.caption.empty()) {
    auto caption = make_text(bar.caption, font, x0, y1 + 0.08);
    renderer->AddActor2D(caption);
  }
  for (const auto& [at, label] : bar.ticks) {
    auto tick = make_text(label, font, x0 + at * (x1 - x0), y0 - 0.06);
    tick->GetTextProperty()->SetJustificationToCentered();
    tick->GetTextProperty()->SetVerticalJustificationToTop();
    renderer->AddActor2D(tick);
  }
  return renderer;
}

/// Titles, views and colour bar that fit `panels` viewports.
void check_panel_options(const std::string& prefix, const RenderOptions& options, std::size_t panels,
                         const char* what) {
  if (!options.titles.empty() && options.titles.size() != panels) {
    throw std::invalid_argument(prefix + std::to_string(options.titles.size()) + " titles for " +
                                std::to_string(panels) + " " + what + " (need one each, or none)");
  }
  if (!options.views.empty() && options.views.size() != panels) {
    throw std::invalid_argument(prefix + std::to_string(options.views.size()) + " views for " +
                                std::to_string(panels) + " " + what + " (need one each, or none)");
  }
  if (panels > static_cast<std::size_t>(options.width)) {
    throw std::invalid_argument(prefix + std::to_string(panels) + " " + what + " side by side in an image " +
                                std::to_string(options.width) +
                                " pixels wide (need at least one pixel column each)");
  }
}

View panel_view(const RenderOptions& options, std::size_t i, const std::vector<Eigen::Vector3d>& points) {
  if (!options.views.empty()) return options.views[i];
  return default_view(points, options.view_direction, options.up);
}

void write_png(const char* function, const std::string& path, render_util::OffscreenWindow& window) {
  const vtkSmartPointer<vtkImageData> pixels = window.render_rgb();
  const vtkSmartPointer<vtkUnsignedCharArray> png = render_util::png_bytes(
      std::string(function) + ": cannot encode the image for '" + path + "'", pixels);
  writer_util::write_bytes(function, path, png->GetPointer(0), static_cast<std::size_t>(png->GetNumberOfValues()));
}

/// render_png and render_side_by_side_png, checked.
void render_panels(const char* function, const std::string& path, const std::vector<std::vector<RenderLayer>>& panels,
                   const RenderOptions& options, bool fit_points) {
  // Debian's VTK renders through X and aborts the process when it cannot
  // open a display. So the display is opened here and handed to VTK, which
  // then opens none itself; the connection also stays open until the window
  // is gone, so the server cannot reset under VTK's feet. Declared first so
  // that it is closed last.
  const render_util::XConnection x_display;
  if (x_display.get() == nullptr) {
    throw std::runtime_error(std::string(function) + ": cannot render '" + path +
                             "': no X display (set DISPLAY or run under xvfb-run -a)");
  }
  bool translucent = false;
  for (const auto& layers : panels)
    for (const RenderLayer& layer : layers) translucent = translucent || layer.opacity < 1.0f;
  render_util::OffscreenWindow window(std::string(function) + ": cannot render '" + path + "'", x_display.get(),
                                      options.width, options.height, translucent);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    vtkNew<vtkRenderer> renderer;
    set_panel_viewport(renderer, i, panels.size(), options);
    std::vector<Eigen::Vector3d> all_points;
    for (const RenderLayer& layer : panels[i]) {
      renderer->AddActor(make_actor(layer));
      if (auto segments = make_segment_actor(layer)) renderer->AddActor(segments);
      all_points.insert(all_points.end(), layer.surface.points.begin(), layer.surface.points.end());
    }
    if (translucent) {
      renderer->SetUseDepthPeeling(1);
      renderer->SetMaximumNumberOfPeels(8);
    }
    add_title(renderer, options, i);
    // In the window before the camera is aimed, so that ResetCamera knows
    // the viewport's aspect ratio.
    window.get()->AddRenderer(renderer);
    // render_png keeps its framing (quadmesh's and embed's pictures); side
    // by side, titles would cover shapes that fill their bounding sphere.
    if (fit_points) render_util::aim_camera(renderer, panel_view(options, i, all_points), all_points, title_top(options));
    else render_util::aim_camera(renderer, panel_view(options, i, all_points));
  }
  if (options.color_bar) window.get()->AddRenderer(make_color_bar_renderer(*options.color_bar, options));
  write_png(function, path, window);
}

}  // namespace

void render_png(const std::string& path, const std::vector<RenderLayer>& layers,
                const RenderOptions& options) {
  check_render_input(path, layers, options);
  check_panel_options(where("render_png", path), options, 1, "image");
  render_panels("render_png", path, {layers}, options, false);
}

void render_side_by_side_png(const std::string& path, const std::vector<std::vector<RenderLayer>>& panels,
                             const RenderOptions& options) {
  const std::string prefix = where("render_side_by_side_png", path);
  if (panels.empty()) throw std::invalid_argument(prefix + "no panels (need at least one)");
  checks::check_render_options(prefix, options);
  check_panel_options(prefix, options, panels.size(), "panels");
  for (std::size_t i = 0; i < panels.size(); ++i) {
    try {
      check_render_input(path, panels[i], options);
    } catch (const std::invalid_argument& e) {
      // "render_png('path'): layer 1: ..." -> "render_side_by_side_png('path'): panel 0: layer 1: ..."
      const std::string what = e.what();
      const std::string inner = where("render_png", path);
      throw std::invalid_argument(prefix + "panel " + std::to_string(i) + ": " +
                                  (what.rfind(inner, 0) == 0 ? what.substr(inner.size()) : what));
    }
  }
  render_panels("render_side_by_side_png", path, panels, options, true);
}

void render_textured_png(const std::string& path, const std::vector<TexturedSurface>& surfaces,
                         const RgbImage& image, const RenderOptions& options) {
  const std::string prefix = where("render_textured_png", path);
  checks::check_render_options(prefix, options);
  if (surfaces.empty()) throw std::invalid_argument(prefix + "no surfaces (need at least one)");
  check_panel_options(prefix, options, surfaces.size(), "surfaces");
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    check_textured_surface(prefix + "surface " + std::to_string(i) + ": ", surfaces[i]);
  }
  check_image(prefix, image);

  // See render_panels: the display is opened here and handed to VTK (which
  // would abort the process without one), and closed after everything else.
  const render_util::XConnection x_display;
  if (x_display.get() == nullptr) {
    throw std::runtime_error("render_textured_png: cannot render '" + path +
                             "': no X display (set DISPLAY or run under xvfb-run -a)");
  }

  vtkNew<vtkTexture> texture;
  texture->SetInputData(to_vtk_image(image));
  texture->InterpolateOn();
  texture->RepeatOn();

  render_util::OffscreenWindow window("render_textured_png: cannot render '" + path + "'",
                                      x_display.get(), options.width, options.height, false);
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    vtkNew<vtkRenderer> renderer;
    set_panel_viewport(renderer, i, surfaces.size(), options);
    renderer->AddActor(make_textured_actor(surfaces[i], texture));
    add_title(renderer, options, i);
    // In the window before the camera is aimed, so that ResetCamera knows
    // the viewport's aspect ratio.
    window.get()->AddRenderer(renderer);
    render_util::aim_camera(renderer, panel_view(options, i, surfaces[i].points), surfaces[i].points,
                            title_top(options));
  }
  if (options.color_bar) window.get()->AddRenderer(make_color_bar_renderer(*options.color_bar, options));
  write_png("render_textured_png", path, window);
}

}  // namespace io

// ---------------------------------------------------------------------------
// Xlib last: its macros (None, Status, Bool, Success, ...) would clash with
// VTK and Eigen names in the code above.
#include <X11/Xlib.h>

#include <chrono>
#include <thread>

namespace io {

namespace render_util {

void* open_x_display() {
  const char* name = std::getenv("DISPLAY");
  if (name == nullptr || *name == '\0') return nullptr;
  // An X server resets itself when its last client disconnects and refuses
  // connections for a few milliseconds meanwhile (e.g. right after another
  // program's, or our own display_available()'s, connection closed), so a
  // failure is retried for a short while before we say there is no display.
  constexpr int attempts = 25;
  for (int i = 0; i < attempts; ++i) {
    if (Display* display = XOpenDisplay(name)) return display;
    if (i + 1 < attempts) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return nullptr;
}

void close_x_display(void* display) {
  if (display != nullptr) XCloseDisplay(static_cast<Display*>(display));
}

}  // namespace render_util

bool display_available() {
  void* display = render_util::open_x_display();
  render_util::close_x_display(display);
  return display != nullptr;
}

}  // namespace io
