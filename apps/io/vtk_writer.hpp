#pragma once
// VTK XML PolyData (.vtp, ParaView): binary appended data, zlib-compressed,
// points as doubles.
// Every writer checks its input first and throws std::invalid_argument
// (naming the function, the file and the offending element) for out-of-range
// point indices, arrays of the wrong size and the like, so a bad call never
// produces a half-written or silently wrong file; failing to write the file
// throws std::runtime_error naming the path.
#include "io/surfaces.hpp"

#include <string>

namespace io {

/// VTK XML PolyData (.vtp) with triangle cells and a cell array named `label_name`
/// (omitted when face_labels is empty). Points are stored as doubles; binary
/// appended data, zlib-compressed.
void write_vtp(const std::string& path, const LabeledSurface& surface, const std::string& label_name);
/// VTK XML PolyData (.vtp) with one polyline cell per line and a cell array `id_name`
/// (omitted when line_ids is empty).
void write_vtp(const std::string& path, const LabeledPolylines& lines, const std::string& id_name);
/// Polygon cells, every cell array written under its name.
void write_vtp(const std::string& path, const PolygonSurface& surface);

}  // namespace io
