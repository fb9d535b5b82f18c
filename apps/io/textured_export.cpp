// Textured surfaces: a binary glTF with the texture embedded and an offscreen
// render of several surfaces side by side (see io/textured_export.hpp).
//
// Like the other writers, everything is validated before a file is touched:
// std::invalid_argument names the function, the file and the offending
// element; failures to write throw std::runtime_error naming the path. The
// glTF is assembled in memory (tinygltf) and written in one go, so a failed
// write leaves no partial file of ours behind. The renderer shares its X
// display handling, camera, offscreen window and PNG encoding with
// render_png (render_util.hpp).
#include "io/textured_export.hpp"

#include "render_util.hpp"

#include <Eigen/Geometry>  // cross()
#include <tiny_gltf.h>     // declarations only; the implementation is in libtinygltf.so

#include <vtkActor.h>
#include <vtkCellArray.h>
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
#include <vtkTexture.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

namespace {

using writer_util::add_accessor;
using writer_util::add_buffer_view;

using render_util::format_point;

// ---------------------------------------------------------------------------
// Validation

std::string where(const char* function, const std::string& path) {
  return std::string(function) + "('" + path + "'): ";
}

std::string format_uv(const Eigen::Vector2d& t) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << '(' << t.x() << ", " << t.y() << ')';
  return s.str();
}

/// `prefix` is e.g. "encode_png: " or "write_textured_glb('path'): ".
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

/// `prefix` is "write_textured_glb('path'): " or, for a render,
/// "render_textured_png('path'): surface 1: ".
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

// ---------------------------------------------------------------------------
// Geometry and images

/// Area-weighted vertex normals (the sum of the adjacent faces' cross
/// products, normalised); a point without one (unused, or only on
/// degenerate faces) gets (0, 0, 1), as glTF wants unit normals.
std::vector<Eigen::Vector3d> vertex_normals(const TexturedSurface& s) {
  std::vector<Eigen::Vector3d> normals(s.points.size(), Eigen::Vector3d::Zero());
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d& a = s.points[t[0]];
    const Eigen::Vector3d& b = s.points[t[1]];
    const Eigen::Vector3d& c = s.points[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);  // twice the area times the unit normal
    for (int v : t) normals[v] += n;
  }
  for (Eigen::Vector3d& n : normals) {
    const double length = n.norm();
    if (length > 0.0 && std::isfinite(length)) {
      n /= length;
    } else {
      n = Eigen::Vector3d(0.0, 0.0, 1.0);
    }
  }
  return normals;
}

/// The image as VTK image data: 3 unsigned char components, rows from the
/// bottom (VTK's convention, which vtkPNGWriter flips back and vtkTexture maps
/// to texture coordinate v = 0).
vtkSmartPointer<vtkImageData> to_vtk_image(const RgbImage& image) {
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

// ---------------------------------------------------------------------------
// glTF

// ---------------------------------------------------------------------------
// Rendering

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

// ---------------------------------------------------------------------------

RgbImage checkerboard_image(int size, int squares) {
  constexpr int max_size = 16384;
  if (size < 1 || size > max_size) {
    throw std::invalid_argument("checkerboard_image: size " + std::to_string(size) +
                                " (need 1 to " + std::to_string(max_size) + " pixels)");
  }
  if (squares < 1) {
    throw std::invalid_argument("checkerboard_image: " + std::to_string(squares) +
                                " squares (need at least 1)");
  }
  // Near-white and a saturated blue: far apart in brightness and hue, so
  // each stays recognisable in a shaded, filtered render.
  constexpr std::uint8_t light[3] = {242, 242, 242};
  constexpr std::uint8_t dark[3] = {25, 70, 215};

  RgbImage image;
  image.width = size;
  image.height = size;
  image.rgb.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 3);
  for (int y = 0; y < size; ++y) {
    const long long row_square = static_cast<long long>(y) * squares / size;
    for (int x = 0; x < size; ++x) {
      const long long column_square = static_cast<long long>(x) * squares / size;
      const std::uint8_t* c = (row_square + column_square) % 2 == 0 ? light : dark;
      std::uint8_t* pixel =
          image.rgb.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(size) +
                              static_cast<std::size_t>(x)) * 3;
      std::copy(c, c + 3, pixel);
    }
  }
  return image;
}

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
  check_image("encode_png: ", image);
  const vtkSmartPointer<vtkUnsignedCharArray> png =
      render_util::png_bytes("encode_png: cannot encode the image", to_vtk_image(image));
  const unsigned char* bytes = png->GetPointer(0);
  return std::vector<std::uint8_t>(bytes, bytes + png->GetNumberOfValues());
}

void write_textured_glb(const std::string& path, const TexturedSurface& surface,
                        const RgbImage& image) {
  const std::string prefix = where("write_textured_glb", path);
  check_textured_surface(prefix, surface);
  check_image(prefix, image);
  // GLB stores lengths as uint32 and we use uint32 indices: stay well below.
  const double geometry_bytes = 32.0 * static_cast<double>(surface.points.size()) +
                                12.0 * static_cast<double>(surface.triangles.size());
  if (geometry_bytes > 3.5e9) {
    throw std::invalid_argument(prefix + "mesh too large for a .glb file (" +
                                std::to_string(surface.points.size()) + " points, " +
                                std::to_string(surface.triangles.size()) + " triangles)");
  }
  std::vector<std::uint8_t> png;
  try {
    png = encode_png(image);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(prefix + e.what());
  }
  if (geometry_bytes + static_cast<double>(png.size()) > 3.9e9) {
    throw std::invalid_argument(prefix + "mesh and image too large for a .glb file");
  }

  const std::size_t n = surface.points.size();
  const std::vector<Eigen::Vector3d> normals = vertex_normals(surface);
  std::vector<float> positions, normal_values, texcoords;
  positions.reserve(3 * n);
  normal_values.reserve(3 * n);
  texcoords.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = surface.points[i];
    positions.insert(positions.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z())});
    normal_values.insert(normal_values.end(),
                         {static_cast<float>(normals[i].x()), static_cast<float>(normals[i].y()),
                          static_cast<float>(normals[i].z())});
    // glTF's texture origin is the top left of the image, ours the bottom left.
    texcoords.insert(texcoords.end(), {static_cast<float>(surface.texcoords[i].x()),
                                       static_cast<float>(1.0 - surface.texcoords[i].y())});
  }
  std::vector<std::uint32_t> indices;
  indices.reserve(3 * surface.triangles.size());
  for (const auto& t : surface.triangles) {
    for (int v : t) indices.push_back(static_cast<std::uint32_t>(v));
  }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "embed";
  model.buffers.emplace_back();
  model.buffers.front().data.reserve(static_cast<std::size_t>(geometry_bytes) + png.size() + 64);

  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] =
      add_accessor(model, positions, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                   TINYGLTF_TARGET_ARRAY_BUFFER, true);
  primitive.attributes["NORMAL"] =
      add_accessor(model, normal_values, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                   TINYGLTF_TARGET_ARRAY_BUFFER, false);
  primitive.attributes["TEXCOORD_0"] =
      add_accessor(model, texcoords, 2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2,
                   TINYGLTF_TARGET_ARRAY_BUFFER, false);
  primitive.indices =
      add_accessor(model, indices, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                   TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
  primitive.material = 0;

  // The PNG in a buffer view (a data URI would make the validator complain).
  tinygltf::Image gltf_image;
  gltf_image.name = "texture";
  gltf_image.mimeType = "image/png";
  gltf_image.bufferView = add_buffer_view(model, png.data(), png.size(), 0);
  model.images.push_back(gltf_image);

  tinygltf::Sampler sampler;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT;
  sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  model.samplers.push_back(sampler);

  tinygltf::Texture texture;
  texture.sampler = 0;
  texture.source = 0;
  model.textures.push_back(texture);

  tinygltf::Material material;
  material.name = "textured";
  material.pbrMetallicRoughness.baseColorTexture.index = 0;
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 1.0;
  material.doubleSided = false;
  model.materials.push_back(material);

  tinygltf::Mesh mesh;
  mesh.name = "surface";
  mesh.primitives.push_back(primitive);
  model.meshes.push_back(mesh);

  tinygltf::Node node;
  node.name = "surface";
  node.mesh = 0;
  model.nodes.push_back(node);

  tinygltf::Scene scene;
  scene.name = "surface";
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream glb(std::ios::binary);
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToStream(&model, glb, /*prettyPrint=*/false, /*writeBinary=*/true) ||
      !glb) {
    throw std::runtime_error("write_textured_glb: cannot encode '" + path + "'");
  }
  const std::string bytes = glb.str();
  render_util::write_bytes("write_textured_glb", path, bytes.data(), bytes.size());
}

void render_textured_png(const std::string& path, const std::vector<TexturedSurface>& surfaces,
                         const RgbImage& image, const RenderOptions& options) {
  const std::string prefix = where("render_textured_png", path);
  render_util::check_render_options(prefix, options);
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
    // In the window before the camera is aimed, so that ResetCamera knows
    // the viewport's aspect ratio.
    window.get()->AddRenderer(renderer);
    render_util::aim_camera(renderer, options.view_direction);
    renderers.push_back(renderer);
  }
  const vtkSmartPointer<vtkImageData> pixels = window.render_rgb();

  const vtkSmartPointer<vtkUnsignedCharArray> png = render_util::png_bytes(
      "render_textured_png: cannot encode the image for '" + path + "'", pixels);
  render_util::write_bytes("render_textured_png", path, png->GetPointer(0),
                           static_cast<std::size_t>(png->GetNumberOfValues()));
}

}  // namespace io
