#pragma once
// Writers for what people open: VTK XML PolyData (ParaView), binary glTF
// (Blender, web viewers), OBJ and JSON. Plain arrays in, files out, so the
// writers do not depend on the embedding's data structures.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace io {

// All writers check their input first and throw std::invalid_argument (naming
// the file and the offending element) for out-of-range point indices, label or
// id arrays of the wrong size, or polylines with fewer than 2 points. Failure
// to write the file throws std::runtime_error naming the path.

/// A triangle surface with one integer label per face (e.g. patch id; -1 = none).
struct LabeledSurface {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> face_labels;  ///< empty, or one per triangle
};

/// Polylines over a shared point array, each with an integer id (e.g. layout edge).
struct LabeledPolylines {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> lines;  ///< point indices, >= 2 each
  std::vector<int> line_ids;            ///< one per line (or empty: no id array)
};

/// VTK XML PolyData (.vtp) with triangle cells and a cell array named `label_name`
/// (omitted when face_labels is empty). Points are stored as doubles; binary
/// appended data, zlib-compressed.
void write_vtp(const std::string& path, const LabeledSurface& surface, const std::string& label_name);
/// VTK XML PolyData (.vtp) with one polyline cell per line and a cell array `id_name`
/// (omitted when line_ids is empty).
void write_vtp(const std::string& path, const LabeledPolylines& lines, const std::string& id_name);
/// Binary glTF 2.0: the surface with per-vertex colours by face label (faces are
/// unwelded so each patch has a flat colour) and the polylines as a LINES primitive.
/// Positions are stored as 32-bit floats, indices as uint32. A primitive with
/// nothing to draw (no triangles / no polyline segments) is omitted.
void write_glb(const std::string& path, const LabeledSurface& surface, const LabeledPolylines& lines);
/// Wavefront OBJ of the triangles (1-based, as OBJ requires); coordinates with
/// 17 significant digits so they read back exactly.
void write_obj(const std::string& path, const LabeledSurface& surface);

/// A distinct, well-separated colour for label i (labels < 0 give grey).
/// Deterministic: golden-ratio hue steps at fixed saturation and value; RGB in [0, 1].
std::array<float, 3> label_color(int label);

}  // namespace io
