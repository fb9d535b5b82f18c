// Writers for VTK XML PolyData, binary glTF and OBJ (see io/export.hpp).
//
// All writers validate their input first (index ranges, array sizes) and
// throw std::invalid_argument naming the file and the offending element, so a
// bad call never produces a half-written or silently wrong file. Problems
// writing the file itself throw std::runtime_error naming the path.
#include "io/export.hpp"

#include "writer_util.hpp"

#include <Eigen/Geometry>  // cross()
#include <tiny_gltf.h>  // declarations only; the implementation is in libtinygltf.so

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

namespace {

using writer_util::add_accessor;
using writer_util::make_cell_array;
using writer_util::make_vtk_points;
using writer_util::write_polydata;

// ---------------------------------------------------------------------------
// Validation

std::string where(const char* writer, const std::string& path) {
  return std::string(writer) + "('" + path + "'): ";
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

// ---------------------------------------------------------------------------
// VTK


vtkNew<vtkIntArray> make_int_cell_array(const std::string& name, const std::vector<int>& values) {
  vtkNew<vtkIntArray> array;
  array->SetName(name.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  return array;
}

// ---------------------------------------------------------------------------
// glTF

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

// ---------------------------------------------------------------------------

std::array<float, 3> label_color(int label) {
  if (label < 0) return {0.6f, 0.6f, 0.6f};
  // Golden-ratio hue stepping: consecutive labels land far apart on the hue
  // circle and no two labels share a hue. Fixed saturation and value keep all
  // colours equally bright and clearly distinct from the grey of "no label".
  constexpr double golden = 0.6180339887498949;
  const double hue = std::fmod(0.13 + golden * static_cast<double>(label), 1.0);
  constexpr double saturation = 0.65;
  constexpr double value = 0.92;

  const double h6 = hue * 6.0;
  const int sector = static_cast<int>(h6) % 6;
  const double f = h6 - std::floor(h6);
  const double p = value * (1.0 - saturation);
  const double q = value * (1.0 - saturation * f);
  const double t = value * (1.0 - saturation * (1.0 - f));
  double r = 0.0, g = 0.0, b = 0.0;
  switch (sector) {
    case 0: r = value; g = t; b = p; break;
    case 1: r = q; g = value; b = p; break;
    case 2: r = p; g = value; b = t; break;
    case 3: r = p; g = q; b = value; break;
    case 4: r = t; g = p; b = value; break;
    default: r = value; g = p; b = q; break;
  }
  return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
}

void write_vtp(const std::string& path, const LabeledSurface& surface, const std::string& label_name) {
  check_surface("write_vtp", path, surface);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_vtk_points(surface.points));

  poly->SetPolys(make_cell_array(surface.triangles));

  if (!surface.face_labels.empty()) {
    poly->GetCellData()->AddArray(make_int_cell_array(label_name, surface.face_labels));
  }
  write_polydata(path, poly);
}

void write_vtp(const std::string& path, const LabeledPolylines& lines, const std::string& id_name) {
  check_polylines("write_vtp", path, lines);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_vtk_points(lines.points));

  // Each line is one cell of the Lines array, i.e. a polyline (VTK reports
  // a two-point one as VTK_LINE, which is the same thing).
  poly->SetLines(make_cell_array(lines.lines));

  if (!lines.line_ids.empty()) {
    poly->GetCellData()->AddArray(make_int_cell_array(id_name, lines.line_ids));
  }
  write_polydata(path, poly);
}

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
    primitive.attributes["POSITION"] =
        add_accessor(model, positions, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                     TINYGLTF_TARGET_ARRAY_BUFFER, true);
    primitive.attributes["NORMAL"] =
        add_accessor(model, normals, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                     TINYGLTF_TARGET_ARRAY_BUFFER, false);
    primitive.attributes["COLOR_0"] =
        add_accessor(model, colors, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                     TINYGLTF_TARGET_ARRAY_BUFFER, false);
    primitive.indices =
        add_accessor(model, indices, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                     TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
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
    primitive.attributes["POSITION"] =
        add_accessor(model, positions, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                     TINYGLTF_TARGET_ARRAY_BUFFER, true);
    primitive.indices =
        add_accessor(model, indices, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                     TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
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

void write_obj(const std::string& path, const LabeledSurface& surface) {
  check_surface("write_obj", path, surface);

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("write_obj: cannot open '" + path + "' for writing");
  out.imbue(std::locale::classic());  // '.' as decimal point whatever the global locale
  out.precision(17);                  // round-trips every double
  for (const auto& p : surface.points) {
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for (const auto& t : surface.triangles) {
    out << "f " << t[0] + 1LL << ' ' << t[1] + 1LL << ' ' << t[2] + 1LL << '\n';
  }
  out.close();
  if (!out) throw std::runtime_error("write_obj: error while writing '" + path + "'");
}

}  // namespace io
