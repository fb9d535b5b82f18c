// Writers for polygon meshes and an offscreen renderer (see io/polygon_export.hpp).
//
// Like the writers in export.cpp, everything is validated before a file is
// touched: std::invalid_argument names the function, the file and the
// offending element; failures to write throw std::runtime_error naming the
// path. Helpers shared with the other writers are in writer_util.hpp, those
// shared with the textured renderer (textured_export.cpp) in render_util.hpp.
#include "io/polygon_export.hpp"

#include "io/export.hpp"  // label_color
#include "render_util.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <locale>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

namespace {

using render_util::ErrorMessages;
using render_util::format_point;
using render_util::is_unit_color;

// ---------------------------------------------------------------------------
// Validation

std::string where(const char* function, const std::string& path) {
  return std::string(function) + "('" + path + "'): ";
}

/// Checks a surface; `prefix` is "write_vtp('path'): " or, for a render
/// layer, "render_png('path'): layer 2: ".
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

void check_render_input(const std::string& path, const std::vector<RenderLayer>& layers,
                        const RenderOptions& options) {
  const std::string prefix = where("render_png", path);
  render_util::check_render_options(prefix, options);
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const RenderLayer& layer = layers[l];
    const std::string layer_prefix = prefix + "layer " + std::to_string(l) + ": ";
    check_polygon_surface(layer_prefix, layer.surface);
    if (!layer.labels.empty() && layer.labels.size() != layer.surface.polygons.size()) {
      throw std::invalid_argument(layer_prefix + std::to_string(layer.labels.size()) +
                                  " labels for " + std::to_string(layer.surface.polygons.size()) +
                                  " polygons (need one per polygon, or none)");
    }
    if (!is_unit_color(layer.color) || !is_unit_color(layer.edge_color)) {
      throw std::invalid_argument(layer_prefix + "colour components must be in [0, 1]");
    }
    if (!(layer.opacity >= 0.0f && layer.opacity <= 1.0f)) {
      throw std::invalid_argument(layer_prefix + "opacity " + std::to_string(layer.opacity) +
                                  " is not in [0, 1]");
    }
  }
}

// ---------------------------------------------------------------------------
// VTK

/// Points (as doubles) and polygon cells; no cell data.
vtkSmartPointer<vtkPolyData> make_polygon_polydata(const PolygonSurface& s) {
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(writer_util::make_vtk_points(s.points));
  poly->SetPolys(writer_util::make_cell_array(s.polygons));
  return poly;
}

template <typename ArrayType, typename Value>
void add_cell_array(vtkPolyData* poly, const std::string& name, const std::vector<Value>& values) {
  vtkNew<ArrayType> array;
  array->SetName(name.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  poly->GetCellData()->AddArray(array);
}

unsigned char to_byte(float c) {
  return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

vtkSmartPointer<vtkActor> make_actor(const RenderLayer& layer) {
  vtkSmartPointer<vtkPolyData> poly = make_polygon_polydata(layer.surface);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  if (!layer.labels.empty()) {
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetName("colors");
    colors->SetNumberOfComponents(3);
    colors->SetNumberOfTuples(static_cast<vtkIdType>(layer.labels.size()));
    for (std::size_t i = 0; i < layer.labels.size(); ++i) {
      const auto c = label_color(layer.labels[i]);
      for (int k = 0; k < 3; ++k) {
        colors->SetTypedComponent(static_cast<vtkIdType>(i), k, to_byte(c[k]));
      }
    }
    poly->GetCellData()->SetScalars(colors);
    mapper->ScalarVisibilityOn();
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToDirectScalars();
  } else {
    mapper->ScalarVisibilityOff();
  }
  // Layers drawn over the same surface (patches over a mesh, edges over
  // faces) should not z-fight.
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

}  // namespace

// ---------------------------------------------------------------------------

void write_vtp(const std::string& path, const PolygonSurface& surface) {
  check_polygon_surface(where("write_vtp", path), surface);
  vtkSmartPointer<vtkPolyData> poly = make_polygon_polydata(surface);
  for (const auto& [name, values] : surface.int_cell_data) {
    add_cell_array<vtkIntArray>(poly, name, values);
  }
  for (const auto& [name, values] : surface.double_cell_data) {
    add_cell_array<vtkDoubleArray>(poly, name, values);
  }
  writer_util::write_polydata(path, poly);
}

void write_obj(const std::string& path, const PolygonSurface& surface) {
  check_polygon_surface(where("write_obj", path), surface);

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("write_obj: cannot open '" + path + "' for writing");
  out.imbue(std::locale::classic());  // '.' as decimal point whatever the global locale
  out.precision(17);                  // round-trips every double
  for (const auto& p : surface.points) {
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for (const auto& polygon : surface.polygons) {
    out << 'f';
    for (int v : polygon) out << ' ' << v + 1LL;
    out << '\n';
  }
  out.close();
  if (!out) throw std::runtime_error("write_obj: error while writing '" + path + "'");
}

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
  for (const RenderLayer& layer : layers) {
    renderer->AddActor(make_actor(layer));
    translucent = translucent || layer.opacity < 1.0f;
  }
  if (translucent) {
    renderer->SetUseDepthPeeling(1);
    renderer->SetMaximumNumberOfPeels(8);
  }
  // The camera looks along view_direction at the bounds of all layers.
  render_util::aim_camera(renderer, options.view_direction);

  render_util::OffscreenWindow window("render_png: cannot render '" + path + "'", x_display.get(),
                                      options.width, options.height, translucent);
  window.get()->AddRenderer(renderer);
  const vtkSmartPointer<vtkImageData> pixels = window.render_rgb();

  const vtkSmartPointer<vtkUnsignedCharArray> png =
      render_util::png_bytes("render_png: cannot encode the image for '" + path + "'", pixels);
  render_util::write_bytes("render_png", path, png->GetPointer(0),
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
