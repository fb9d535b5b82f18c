// Binary glTF writers (see io/gltf_writer.hpp). The textured one assembles
// the file in memory (tinygltf) and writes it in one go, so a failed write
// leaves no partial file of ours behind.
#include "io/gltf_writer.hpp"

#include "checks.hpp"
#include "io/image.hpp"
#include "writer_util.hpp"

#include <Eigen/Geometry>  // cross()
#include <tiny_gltf.h>     // declarations only; the implementation is in libtinygltf.so

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

namespace {

using checks::check_image;
using checks::check_polylines;
using checks::check_surface;
using checks::check_textured_surface;
using checks::where;
using writer_util::add_accessor;
using writer_util::add_buffer_view;
using writer_util::vertex_normals;

/// A float vertex attribute, 2 or 3 components per vertex.
int add_attribute(tinygltf::Model& model, const std::vector<float>& values, int components,
                  bool with_min_max = false) {
  return add_accessor(model, values, components, TINYGLTF_COMPONENT_TYPE_FLOAT,
                      components == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER,
                      with_min_max);
}

int add_indices(tinygltf::Model& model, const std::vector<std::uint32_t>& indices) {
  return add_accessor(model, indices, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                      TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
}

int add_material(tinygltf::Model& model, const std::string& name, double grey, double roughness) {
  tinygltf::Material material;
  material.name = name;
  material.pbrMetallicRoughness.baseColorFactor = {grey, grey, grey, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = roughness;
  material.doubleSided = true;
  model.materials.push_back(material);
  return static_cast<int>(model.materials.size()) - 1;
}

std::array<float, 3> flat_normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double length = n.norm();
  // glTF requires unit normals; degenerate faces get an arbitrary one.
  if (!(length > 0.0) || !std::isfinite(length)) return {0.0f, 0.0f, 1.0f};
  return {static_cast<float>(n.x() / length), static_cast<float>(n.y() / length),
          static_cast<float>(n.z() / length)};
}

/// Reads the GLB header back and compares its declared length with the file
/// size: tinygltf does not report failures to open or write the file.
void verify_glb_file(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  unsigned char header[12] = {};
  if (ec || !in || !in.read(reinterpret_cast<char*>(header), sizeof header)) {
    throw std::runtime_error("write_glb: cannot write '" + path + "'");
  }
  const std::uint32_t length = std::uint32_t(header[8]) | (std::uint32_t(header[9]) << 8) |
                               (std::uint32_t(header[10]) << 16) | (std::uint32_t(header[11]) << 24);
  if (std::memcmp(header, "glTF", 4) != 0 || length != size) {
    throw std::runtime_error("write_glb: '" + path + "' was not written completely (" +
                             std::to_string(size) + " of " + std::to_string(length) + " bytes)");
  }
}

}  // namespace

void write_glb(const std::string& path, const LabeledSurface& surface, const LabeledPolylines& lines) {
  check_surface("write_glb", path, surface);
  check_polylines("write_glb", path, lines);

  const std::size_t n_vertices = 3 * surface.triangles.size();
  std::size_t n_segments = 0;
  for (const auto& line : lines.lines) n_segments += line.size() - 1;
  // GLB stores lengths as uint32 and we use uint32 indices: stay well below.
  const double bytes = 36.0 * static_cast<double>(n_vertices) + 4.0 * n_vertices +
                       12.0 * static_cast<double>(lines.points.size()) + 8.0 * n_segments;
  if (bytes > 4.0e9) {
    throw std::invalid_argument(where("write_glb", path) + "mesh too large for a .glb file (" +
                                std::to_string(surface.triangles.size()) + " triangles)");
  }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "embed";
  model.buffers.emplace_back();
  model.buffers.front().data.reserve(static_cast<std::size_t>(bytes) + 64);

  tinygltf::Mesh mesh;
  mesh.name = "embedding";

  if (!surface.triangles.empty()) {
    // Unwelded: three fresh vertices per triangle, so normals and colours are flat.
    std::vector<float> positions, normals, colors;
    positions.reserve(3 * n_vertices);
    normals.reserve(3 * n_vertices);
    colors.reserve(3 * n_vertices);
    for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
      const auto& tri = surface.triangles[t];
      const auto normal = flat_normal(surface.points[tri[0]], surface.points[tri[1]],
                                      surface.points[tri[2]]);
      const auto color = label_color(surface.face_labels.empty() ? -1 : surface.face_labels[t]);
      for (int v : tri) {
        const Eigen::Vector3d& p = surface.points[v];
        positions.insert(positions.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                           static_cast<float>(p.z())});
        normals.insert(normals.end(), normal.begin(), normal.end());
        colors.insert(colors.end(), color.begin(), color.end());
      }
    }
    std::vector<std::uint32_t> indices(n_vertices);
    for (std::size_t i = 0; i < n_vertices; ++i) indices[i] = static_cast<std::uint32_t>(i);

    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.attributes["POSITION"] = add_attribute(model, positions, 3, true);
    primitive.attributes["NORMAL"] = add_attribute(model, normals, 3);
    primitive.attributes["COLOR_0"] = add_attribute(model, colors, 3);
    primitive.indices = add_indices(model, indices);
    // White base colour: the vertex colours show unchanged.
    primitive.material = add_material(model, "surface", 1.0, 0.8);
    mesh.primitives.push_back(primitive);
  }

  if (n_segments > 0) {
    std::vector<float> positions;
    positions.reserve(3 * lines.points.size());
    for (const auto& p : lines.points) {
      positions.insert(positions.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                         static_cast<float>(p.z())});
    }
    std::vector<std::uint32_t> indices;
    indices.reserve(2 * n_segments);
    for (const auto& line : lines.lines) {
      for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        indices.push_back(static_cast<std::uint32_t>(line[i]));
        indices.push_back(static_cast<std::uint32_t>(line[i + 1]));
      }
    }

    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_LINE;
    primitive.attributes["POSITION"] = add_attribute(model, positions, 3, true);
    primitive.indices = add_indices(model, indices);
    primitive.material = add_material(model, "polylines", 0.05, 1.0);
    mesh.primitives.push_back(primitive);
  }

  tinygltf::Scene scene;
  scene.name = "embedding";  // also keeps an empty scene a JSON object, not null
  if (!mesh.primitives.empty()) {
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = "embedding";
    node.mesh = 0;
    model.nodes.push_back(node);
    scene.nodes.push_back(0);
  } else {
    model.buffers.clear();  // glTF forbids empty buffers
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  {
    // tinygltf ignores failures to open the file; detect them here.
    std::ofstream probe(path, std::ios::binary | std::ios::trunc);
    if (!probe) throw std::runtime_error("write_glb: cannot open '" + path + "' for writing");
  }
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToFile(&model, path, /*embedImages=*/true, /*embedBuffers=*/true,
                                 /*prettyPrint=*/false, /*writeBinary=*/true)) {
    throw std::runtime_error("write_glb: cannot write '" + path + "'");
  }
  verify_glb_file(path);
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
  primitive.attributes["POSITION"] = add_attribute(model, positions, 3, true);
  primitive.attributes["NORMAL"] = add_attribute(model, normal_values, 3);
  primitive.attributes["TEXCOORD_0"] = add_attribute(model, texcoords, 2);
  primitive.indices = add_indices(model, indices);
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
  writer_util::write_bytes("write_textured_glb", path, bytes.data(), bytes.size());
}

}  // namespace io
