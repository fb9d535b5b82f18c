// The offscreen renderers (see io/render.hpp). Everything is validated
// before a file is touched (std::invalid_argument naming the function, the
// file and the offending element); failures to render or write throw
// std::runtime_error naming the path. The X display handling, camera,
// offscreen window and PNG encoding shared by both are in render_util.hpp.
#include "io/render.hpp"

#include "checks.hpp"
#include "render_util.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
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

}  // namespace

void render_png(const std::string& path, const std::vector<RenderLayer>& layers,
                const RenderOptions& options) {
  check_render_input(path, layers, options);
  // Debian's VTK renders through X and aborts the process when it cannot
  // open a display. So the display is opened here and handed to VTK, which
  // then opens none itself; the connection also stays open until the window
  // is gone, so the server cannot reset under VTK's feet. Declared first so
  // that it is closed last.
  const render_util::XConnection x_display;
  if (x_display.get() == nullptr) {
    throw std::runtime_error("render_png: cannot render '" + path +
                             "': no X display (set DISPLAY or run under xvfb-run -a)");
  }

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(options.background[0], options.background[1], options.background[2]);
  bool translucent = false;
  std::vector<Eigen::Vector3d> all_points;
  for (const RenderLayer& layer : layers) {
    renderer->AddActor(make_actor(layer));
    if (auto segments = make_segment_actor(layer)) renderer->AddActor(segments);
    translucent = translucent || layer.opacity < 1.0f;
    all_points.insert(all_points.end(), layer.surface.points.begin(), layer.surface.points.end());
  }
  if (translucent) {
    renderer->SetUseDepthPeeling(1);
    renderer->SetMaximumNumberOfPeels(8);
  }
  render_util::aim_camera(renderer, default_view(all_points, options.view_direction, options.up));

  render_util::OffscreenWindow window("render_png: cannot render '" + path + "'", x_display.get(),
                                      options.width, options.height, translucent);
  window.get()->AddRenderer(renderer);
  const vtkSmartPointer<vtkImageData> pixels = window.render_rgb();

  const vtkSmartPointer<vtkUnsignedCharArray> png =
      render_util::png_bytes("render_png: cannot encode the image for '" + path + "'", pixels);
  writer_util::write_bytes("render_png", path, png->GetPointer(0),
                           static_cast<std::size_t>(png->GetNumberOfValues()));
}

void render_textured_png(const std::string& path, const std::vector<TexturedSurface>& surfaces,
                         const RgbImage& image, const RenderOptions& options) {
  const std::string prefix = where("render_textured_png", path);
  checks::check_render_options(prefix, options);
  if (surfaces.empty()) throw std::invalid_argument(prefix + "no surfaces (need at least one)");
  if (surfaces.size() > static_cast<std::size_t>(options.width)) {
    throw std::invalid_argument(prefix + std::to_string(surfaces.size()) +
                                " surfaces side by side in an image " +
                                std::to_string(options.width) +
                                " pixels wide (need at least one pixel column each)");
  }
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    check_textured_surface(prefix + "surface " + std::to_string(i) + ": ", surfaces[i]);
  }
  if (!options.titles.empty() && options.titles.size() != surfaces.size()) {
    throw std::invalid_argument(prefix + std::to_string(options.titles.size()) + " titles for " +
                                std::to_string(surfaces.size()) + " surfaces (need one each, or none)");
  }
  check_image(prefix, image);

  // See render_png: the display is opened here and handed to VTK (which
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
  const double n = static_cast<double>(surfaces.size());
  std::vector<vtkSmartPointer<vtkRenderer>> renderers;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    auto renderer = vtkSmartPointer<vtkRenderer>::New();
    renderer->SetViewport(static_cast<double>(i) / n, 0.0, static_cast<double>(i + 1) / n, 1.0);
    renderer->SetBackground(options.background[0], options.background[1], options.background[2]);
    renderer->AddActor(make_textured_actor(surfaces[i], texture));
    if (!options.titles.empty()) {
      vtkNew<vtkTextActor> title;
      title->SetInput(options.titles[i].c_str());
      title->GetTextProperty()->SetFontSize(std::max(12, options.height / 30));
      title->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
      title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
      title->GetPositionCoordinate()->SetValue(0.03, 0.94);
      title->GetTextProperty()->SetVerticalJustificationToTop();
      renderer->AddActor2D(title);
    }
    // In the window before the camera is aimed, so that ResetCamera knows
    // the viewport's aspect ratio.
    window.get()->AddRenderer(renderer);
    render_util::aim_camera(renderer, default_view(surfaces[i].points, options.view_direction, options.up));
    renderers.push_back(renderer);
  }
  const vtkSmartPointer<vtkImageData> pixels = window.render_rgb();

  const vtkSmartPointer<vtkUnsignedCharArray> png = render_util::png_bytes(
      "render_textured_png: cannot encode the image for '" + path + "'", pixels);
  writer_util::write_bytes("render_textured_png", path, png->GetPointer(0),
                           static_cast<std::size_t>(png->GetNumberOfValues()));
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
