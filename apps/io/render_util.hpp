#pragma once
// Private helpers of the offscreen renderers (render.cpp) and the PNG
// encoder (image.cpp): the X connection handed to VTK, VTK error collection,
// the camera, an offscreen window, images as VTK data and in-memory PNG
// encoding.
//
// Not installed. Everything here is inline except
// open_x_display()/close_x_display(), which are defined at the end of
// render.cpp, after <X11/Xlib.h> (whose macros would clash with VTK and Eigen
// names if this header included it).
#include "io/render.hpp"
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
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace io::render_util {

// ---------------------------------------------------------------------------
// X display (defined at the end of render.cpp)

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

/// Points the renderer's camera along view.direction, with view.up up in
/// the image, at everything the renderer shows (zoomed by a fixed 1.2 when
/// `points` is empty), or framing `points`: their projection fills the
/// viewport but for a margin, below `top` (in view coordinates, -1 bottom to
/// 1 top; less than 1 leaves room for a title). For a renderer that is one viewport of a
/// window, add it to the window (with its size set) first, so that the
/// viewport's aspect ratio is known.
inline void aim_camera(vtkRenderer* renderer, const View& view, const std::vector<Eigen::Vector3d>& points = {},
                       double top = 1.0) {
  // ResetCamera keeps the direction and moves the camera back until the
  // bounds of all visible props are in view.
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(-view.direction.x(), -view.direction.y(), -view.direction.z());
  camera->SetViewUp(view.up.x(), view.up.y(), view.up.z());
  camera->OrthogonalizeViewUp();
  renderer->ResetCamera();
  // ResetCamera fits the bounding sphere, which a long shape seen along its
  // length fills only partly, and seen broadside overfills once zoomed by a
  // fixed factor: the projected points decide instead.
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& p : points) {
    renderer->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
    renderer->WorldToView();
    const double* v = renderer->GetViewPoint();
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  }
  if (!(hi[0] > lo[0]) || !(hi[1] > lo[1])) {
    camera->Zoom(1.2);  // no points, or a line seen end-on
    return;
  }
  constexpr double margin = 0.06;
  const double target_lo[2] = {-1.0 + margin, -1.0 + margin}, target_hi[2] = {1.0 - margin, top - margin};
  const double zoom = std::min((target_hi[0] - target_lo[0]) / (hi[0] - lo[0]),
                               (target_hi[1] - target_lo[1]) / (hi[1] - lo[1]));
  camera->Zoom(zoom);
  // Zoom scales view coordinates about the centre; the window centre then
  // moves the points' box to the middle of the target box.
  camera->SetWindowCenter(zoom * 0.5 * (lo[0] + hi[0]) - 0.5 * (target_lo[0] + target_hi[0]),
                          zoom * 0.5 * (lo[1] + hi[1]) - 0.5 * (target_lo[1] + target_hi[1]));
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


// ---------------------------------------------------------------------------
// Images

/// The image as VTK image data: 3 unsigned char components, rows from the
/// bottom (VTK's convention, which vtkPNGWriter flips back and vtkTexture maps
/// to texture coordinate v = 0).
inline vtkSmartPointer<vtkImageData> to_vtk_image(const RgbImage& image) {
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    const std::size_t from = static_cast<std::size_t>(image.height - 1 - y) * row;
    std::memcpy(out + static_cast<std::size_t>(y) * row, image.rgb.data() + from, row);
  }
  return data;
}

}  // namespace io::render_util
