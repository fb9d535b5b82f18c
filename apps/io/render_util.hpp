#pragma once
// Private helpers shared by the offscreen renderers of polygon_export.cpp
// (render_png) and textured_export.cpp (render_textured_png): option checks,
// the X connection handed to VTK, VTK error collection, the camera, an
// offscreen window, in-memory PNG encoding and writing the bytes to a file.
//
// Not installed; only the two .cpp files above include it. Everything here is
// inline except open_x_display()/close_x_display(), which are defined at the
// end of polygon_export.cpp, after <X11/Xlib.h> (whose macros would clash
// with VTK and Eigen names if this header included it).
#include "io/polygon_export.hpp"  // RenderOptions
#include "writer_util.hpp"

#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>

namespace io::render_util {

// ---------------------------------------------------------------------------
// Validation

inline std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}

inline bool is_unit_color(const std::array<float, 3>& c) {
  return std::all_of(c.begin(), c.end(),
                     [](float x) { return std::isfinite(x) && x >= 0.0f && x <= 1.0f; });
}

/// Image size, view direction and background of `options`; `prefix` is
/// "render_png('path'): " or similar.
inline void check_render_options(const std::string& prefix, const RenderOptions& options) {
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
}

// ---------------------------------------------------------------------------
// X display (defined at the end of polygon_export.cpp)

/// An Xlib connection to $DISPLAY (a Display*), or null when none can be
/// opened; a refused connection is retried for a short while (an X server
/// resets itself when its last client disconnects).
void* open_x_display();
void close_x_display(void* display);

/// Owns a connection from open_x_display(). Debian's VTK renders through X
/// and aborts the process when it cannot open a display, so the renderers
/// open it themselves and hand it to VTK. Declare it before the VTK objects
/// so that it is closed after them.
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

using writer_util::ErrorMessages;

/// Points the renderer's camera along `view_direction` (finite, non-zero) at
/// everything the renderer shows. For a renderer that is one viewport of a
/// window, add it to the window (with its size set) first, so that the
/// viewport's aspect ratio is known.
inline void aim_camera(vtkRenderer* renderer, const Eigen::Vector3d& view_direction) {
  // ResetCamera keeps the direction and moves the camera back until the
  // bounds of all visible props are in view.
  const Eigen::Vector3d d = view_direction.normalized();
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
}

/// An offscreen render window on a display from XConnection. Failures throw
/// std::runtime_error starting with `context` (e.g. "render_png: cannot
/// render 'path'").
class OffscreenWindow {
public:
  OffscreenWindow(std::string context, void* display, int width, int height, bool alpha)
      : context_(std::move(context)) {
    // Not vtkNew: without a rendering backend the factory returns null.
    window_ = vtkSmartPointer<vtkRenderWindow>::Take(vtkRenderWindow::New());
    if (!window_) {
      throw std::runtime_error(context_ +
                               ": VTK has no rendering backend (RenderingOpenGL2 not initialised)");
    }
    window_->AddObserver(vtkCommand::ErrorEvent, errors_);
    window_->SetDisplayId(display);
    window_->SetOffScreenRendering(1);
    window_->SetMultiSamples(0);
    window_->SetAlphaBitPlanes(alpha ? 1 : 0);
    window_->SetSize(width, height);
  }

  vtkRenderWindow* get() const { return window_; }

  /// Renders and returns the window's RGB pixels (rows from the bottom).
  vtkSmartPointer<vtkImageData> render_rgb() {
    if (!window_->SupportsOpenGL()) {
      std::string message = context_ + ": no usable OpenGL context";
      if (!errors_->text.empty()) message += ": " + errors_->text;
      throw std::runtime_error(message);
    }
    window_->Render();
    if (!errors_->text.empty()) throw std::runtime_error(context_ + ": " + errors_->text);

    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window_);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    // A copy, so that it outlives the filter and the window.
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->DeepCopy(grab->GetOutput());
    return image;
  }

private:
  std::string context_;
  vtkSmartPointer<vtkRenderWindow> window_;
  vtkNew<ErrorMessages> errors_;
};

/// PNG bytes of `image` (unsigned char scalars, rows from the bottom as VTK
/// keeps them), encoded in memory: VTK's own file output leaks libpng state
/// when the file cannot be opened, and this way a failed write leaves no
/// partial file of ours behind. @throw std::runtime_error starting with
/// `context` (e.g. "render_png: cannot encode the image for 'path'").
inline vtkSmartPointer<vtkUnsignedCharArray> png_bytes(const std::string& context,
                                                       vtkImageData* image) {
  vtkNew<vtkPNGWriter> writer;
  vtkNew<ErrorMessages> errors;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  vtkNew<ErrorMessages> pipeline_errors;  // generic repeats of the above
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipeline_errors);
  writer->WriteToMemoryOn();
  writer->SetInputData(image);
  writer->Write();
  vtkSmartPointer<vtkUnsignedCharArray> png = writer->GetResult();
  if (writer->GetErrorCode() != 0 || !errors->text.empty() || png == nullptr ||
      png->GetNumberOfValues() == 0) {
    std::string message = context;
    if (!errors->text.empty()) message += ": " + errors->text;
    throw std::runtime_error(message);
  }
  return png;
}

/// Writes `size` bytes to `path`, replacing the file. A new file that could
/// not be written completely is removed again. @throw std::runtime_error
/// "FUNCTION: cannot open 'path' for writing" or "FUNCTION: error while
/// writing 'path'".
inline void write_bytes(const char* function, const std::string& path, const void* data,
                        std::size_t size) {
  std::error_code ec;
  const bool existed = std::filesystem::exists(path, ec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw std::runtime_error(std::string(function) + ": cannot open '" + path + "' for writing");
  }
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    if (!existed) std::filesystem::remove(path, ec);  // no half-written file
    throw std::runtime_error(std::string(function) + ": error while writing '" + path + "'");
  }
}

}  // namespace io::render_util
