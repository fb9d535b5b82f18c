#pragma once
// Private helpers shared by the writers and the renderer: VTK error
// collection, VTK points and cells and the one way .vtp files are written,
// glTF buffer views and accessors, vertex normals, and writing bytes to a
// file. Not installed.
#include "io/surfaces.hpp"

#include <tiny_gltf.h>  // declarations only; the implementation is in libtinygltf.so

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace io::writer_util {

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

/// VTK points, stored as doubles to keep full precision.
inline vtkSmartPointer<vtkPoints> make_vtk_points(const std::vector<Eigen::Vector3d>& points) {
  auto vtk_points = vtkSmartPointer<vtkPoints>::New();
  vtk_points->SetDataTypeToDouble();
  vtk_points->SetNumberOfPoints(static_cast<vtkIdType>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
    vtk_points->SetPoint(static_cast<vtkIdType>(i), points[i].x(), points[i].y(), points[i].z());
  return vtk_points;
}

/// One VTK cell per entry of `cells` (any range of point-index ranges:
/// triangles as std::array<int, 3>, polygons or polylines as std::vector<int>).
template <typename Cells>
vtkSmartPointer<vtkCellArray> make_cell_array(const Cells& cells) {
  std::size_t connectivity = 0;
  for (const auto& c : cells) connectivity += c.size();
  auto array = vtkSmartPointer<vtkCellArray>::New();
  array->AllocateExact(static_cast<vtkIdType>(cells.size()), static_cast<vtkIdType>(connectivity));
  std::vector<vtkIdType> ids;
  for (const auto& c : cells) {
    ids.assign(c.begin(), c.end());
    array->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  return array;
}

/// Writes binary appended, zlib-compressed VTK XML PolyData.
/// @throw std::runtime_error naming the path (and VTK's reason).
inline void write_polydata(const std::string& path, vtkPolyData* poly) {
  vtkNew<vtkXMLPolyDataWriter> writer;
  vtkNew<ErrorMessages> errors;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  // The pipeline repeats a failure as a long generic message; the writer's
  // own messages say what went wrong, so this one is dropped.
  vtkNew<ErrorMessages> pipeline_errors;
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipeline_errors);
  writer->SetFileName(path.c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary, not base64
  writer->SetCompressorTypeToZLib();
  writer->SetHeaderTypeToUInt64();  // large meshes: block sizes beyond 4 GiB
  const int ok = writer->Write();
  if (ok != 1 || writer->GetErrorCode() != 0 || !errors->text.empty()) {
    std::string message = "write_vtp: cannot write '" + path + "'";
    if (!errors->text.empty()) message += ": " + errors->text;
    throw std::runtime_error(message);
  }
}

/// Appends raw little-endian data to a glTF buffer, 4-byte aligned, and
/// returns the offset where it starts.
inline std::size_t append_bytes(std::vector<unsigned char>& data, const void* bytes, std::size_t size) {
  while (data.size() % 4 != 0) data.push_back(0);
  const std::size_t offset = data.size();
  data.resize(offset + size);
  if (size > 0) std::memcpy(data.data() + offset, bytes, size);
  return offset;
}

/// Adds a view over `size` bytes of buffer 0; returns its index.
inline int add_buffer_view(tinygltf::Model& model, const void* bytes, std::size_t size, int target) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = append_bytes(model.buffers.front().data, bytes, size);
  view.byteLength = size;
  view.target = target;  // 0: none (an image's view must not have one)
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

/// Adds a buffer view over `values` and an accessor for it; returns the accessor index.
template <typename T>
int add_accessor(tinygltf::Model& model, const std::vector<T>& values, int components, int component_type,
                 int accessor_type, int target, bool with_min_max) {
  tinygltf::Accessor accessor;
  accessor.bufferView = add_buffer_view(model, values.data(), values.size() * sizeof(T), target);
  accessor.byteOffset = 0;
  accessor.componentType = component_type;
  accessor.type = accessor_type;
  accessor.count = values.size() / static_cast<std::size_t>(components);
  if (with_min_max && !values.empty()) {
    accessor.minValues.assign(components, std::numeric_limits<double>::infinity());
    accessor.maxValues.assign(components, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const auto c = i % static_cast<std::size_t>(components);
      accessor.minValues[c] = std::min(accessor.minValues[c], static_cast<double>(values[i]));
      accessor.maxValues[c] = std::max(accessor.maxValues[c], static_cast<double>(values[i]));
    }
  }
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

/// Points (as doubles) and polygon cells; no cell data.
inline vtkSmartPointer<vtkPolyData> make_polygon_polydata(const PolygonSurface& s) {
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(make_vtk_points(s.points));
  poly->SetPolys(make_cell_array(s.polygons));
  return poly;
}

/// Area-weighted vertex normals (the sum of the adjacent faces' cross
/// products, normalised); a point without one (unused, or only on
/// degenerate faces) gets (0, 0, 1), as glTF wants unit normals.
inline std::vector<Eigen::Vector3d> vertex_normals(const TexturedSurface& s) {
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

}  // namespace io::writer_util
