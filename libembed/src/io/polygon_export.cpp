// Writers for polygon meshes and an offscreen renderer (see embed/io/polygon_export.hpp).
//
// Like the writers in export.cpp, everything is validated before a file is
// touched: std::invalid_argument names the function, the file and the
// offending element; failures to write throw std::runtime_error naming the
// path. The small VTK helpers of export.cpp live in its anonymous namespace,
// so the few needed here have their own (equivalent) versions.
#include "embed/io/polygon_export.hpp"

#include "embed/io/export.hpp"  // label_color

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <locale>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace embed::io {

namespace {

// ---------------------------------------------------------------------------
// Validation

std::string where(const char* function, const std::string& path) {
  return std::string(function) + "('" + path + "'): ";
}

std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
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

bool is_unit_color(const std::array<float, 3>& c) {
  return std::all_of(c.begin(), c.end(),
                     [](float x) { return std::isfinite(x) && x >= 0.0f && x <= 1.0f; });
}

void check_render_input(const std::string& path, const std::vector<RenderLayer>& layers,
                        const RenderOptions& options) {
  const std::string prefix = where("render_png", path);
  constexpr int max_size = 16384;
  if (options.width < 1 || options.height < 1 || options.width > max_size ||
      options.height > max_size) {
    throw std::invalid_argument(prefix + "image size " + std::to_string(options.width) + " x " +
                                std::to_string(options.height) + " (need 1 to " +
                                std::to_string(max_size) + " pixels each way)");
  }
  if (!options.view_direction.allFinite() || !(options.view_direction.norm() > 0.0)) {
    throw std::invalid_argument(prefix + "view direction " + format_point(options.view_direction) +
                                " is not a finite non-zero vector");
  }
  if (!is_unit_color(options.background)) {
    throw std::invalid_argument(prefix + "background colour components must be in [0, 1]");
  }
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
// X display (defined at the end of the file, after <X11/Xlib.h>)

/// An Xlib connection to $DISPLAY (a Display*), or null when none can be opened.
void* open_x_display();
void close_x_display(void* display);

/// Owns a connection from open_x_display().
class XConnection {
public:
  XConnection() : display_(open_x_display()) {}
  ~XConnection() { close_x_display(display_); }
  XConnection(const XConnection&) = delete;
  XConnection& operator=(const XConnection&) = delete;
  void* get() const { return display_; }

private:
  void* display_;
};

// ---------------------------------------------------------------------------
// VTK

/// Collects the text of VTK ErrorEvents so it ends up in our exception rather
/// than only on stderr. VTK formats them as
/// "ERROR: In file, line N\nClass (0x...): text\n\n"; only "text" is kept.
class ErrorMessages : public vtkCommand {
public:
  static ErrorMessages* New() { return new ErrorMessages; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    if (call_data == nullptr) return;
    std::istringstream lines(static_cast<const char*>(call_data));
    std::string line;
    while (std::getline(lines, line)) {
      if (line.empty() || line.rfind("ERROR: In ", 0) == 0) continue;
      const auto colon = line.find("): ");
      if (colon != std::string::npos) line.erase(0, colon + 3);
      if (!text.empty()) text += "; ";
      text += line;
    }
  }
  std::string text;
};

/// Points (as doubles) and polygon cells; no cell data.
vtkSmartPointer<vtkPolyData> make_polygon_polydata(const PolygonSurface& s) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(s.points.size()));
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), s.points[i].x(), s.points[i].y(), s.points[i].z());
  }

  std::size_t connectivity = 0;
  for (const auto& polygon : s.polygons) connectivity += polygon.size();
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(static_cast<vtkIdType>(s.polygons.size()),
                       static_cast<vtkIdType>(connectivity));
  std::vector<vtkIdType> ids;
  for (const auto& polygon : s.polygons) {
    ids.assign(polygon.begin(), polygon.end());
    cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }

  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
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

void write_polydata_file(const std::string& path, vtkPolyData* poly) {
  vtkNew<vtkXMLPolyDataWriter> writer;
  vtkNew<ErrorMessages> errors;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  // The executive repeats a failure as a generic message; the writer's own
  // messages say what went wrong, so this one is swallowed.
  vtkNew<ErrorMessages> pipeline_errors;
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipeline_errors);
  writer->SetFileName(path.c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary, not base64
  writer->SetCompressorTypeToZLib();
  writer->SetHeaderTypeToUInt64();
  const int ok = writer->Write();
  if (ok != 1 || writer->GetErrorCode() != 0 || !errors->text.empty()) {
    std::string message = "write_vtp: cannot write '" + path + "'";
    if (!errors->text.empty()) message += ": " + errors->text;
    throw std::runtime_error(message);
  }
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
  write_polydata_file(path, poly);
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
  const XConnection x_display;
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

  // The camera looks along view_direction; ResetCamera keeps that direction
  // and moves the camera back until the bounds of all layers are in view.
  const Eigen::Vector3d d = options.view_direction.normalized();
  const Eigen::Vector3d up = std::abs(d.y()) < 0.95 ? Eigen::Vector3d(0.0, 1.0, 0.0)
                                                    : Eigen::Vector3d(0.0, 0.0, 1.0);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(-d.x(), -d.y(), -d.z());
  camera->SetViewUp(up.x(), up.y(), up.z());
  camera->OrthogonalizeViewUp();
  renderer->ResetCamera();
  // ResetCamera fits the bounding sphere, which a shape fills only partly.
  camera->Zoom(1.4);

  // Not vtkNew: without a rendering backend the factory returns null.
  auto window = vtkSmartPointer<vtkRenderWindow>::Take(vtkRenderWindow::New());
  if (!window) {
    throw std::runtime_error("render_png: cannot render '" + path +
                             "': VTK has no rendering backend (RenderingOpenGL2 not initialised)");
  }
  vtkNew<ErrorMessages> render_errors;
  window->AddObserver(vtkCommand::ErrorEvent, render_errors);
  window->SetDisplayId(x_display.get());
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetAlphaBitPlanes(translucent ? 1 : 0);
  window->SetSize(options.width, options.height);
  window->AddRenderer(renderer);
  if (!window->SupportsOpenGL()) {
    std::string message = "render_png: cannot render '" + path + "': no usable OpenGL context";
    if (!render_errors->text.empty()) message += ": " + render_errors->text;
    throw std::runtime_error(message);
  }
  window->Render();
  if (!render_errors->text.empty()) {
    throw std::runtime_error("render_png: cannot render '" + path + "': " + render_errors->text);
  }

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();

  // Encoded in memory and written here: VTK's own file output leaks libpng
  // state when the file cannot be opened, and this way a failed write leaves
  // no partial file of ours behind.
  vtkNew<vtkPNGWriter> writer;
  vtkNew<ErrorMessages> errors;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  vtkNew<ErrorMessages> pipeline_errors;  // generic repeats of the above
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipeline_errors);
  writer->WriteToMemoryOn();
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  vtkUnsignedCharArray* png = writer->GetResult();
  if (writer->GetErrorCode() != 0 || !errors->text.empty() || png == nullptr ||
      png->GetNumberOfValues() == 0) {
    std::string message = "render_png: cannot encode the image for '" + path + "'";
    if (!errors->text.empty()) message += ": " + errors->text;
    throw std::runtime_error(message);
  }

  std::error_code ec;
  const bool existed = std::filesystem::exists(path, ec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("render_png: cannot open '" + path + "' for writing");
  out.write(reinterpret_cast<const char*>(png->GetPointer(0)),
            static_cast<std::streamsize>(png->GetNumberOfValues()));
  out.close();
  if (!out) {
    if (!existed) std::filesystem::remove(path, ec);  // no half-written image
    throw std::runtime_error("render_png: error while writing '" + path + "'");
  }
}

}  // namespace embed::io

// ---------------------------------------------------------------------------
// Xlib last: its macros (None, Status, Bool, Success, ...) would clash with
// VTK and Eigen names in the code above.
#include <X11/Xlib.h>

#include <chrono>
#include <thread>

namespace embed::io {

namespace {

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

}  // namespace

bool display_available() {
  void* display = open_x_display();
  close_x_display(display);
  return display != nullptr;
}

}  // namespace embed::io
