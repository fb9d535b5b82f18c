#pragma once
// Wavefront OBJ (1-based, as OBJ requires), coordinates with 17 significant
// digits so that they read back exactly.
// Every writer checks its input first and throws std::invalid_argument
// (naming the function, the file and the offending element) for out-of-range
// point indices, arrays of the wrong size and the like, so a bad call never
// produces a half-written or silently wrong file; failing to write the file
// throws std::runtime_error naming the path.
#include "io/surfaces.hpp"

#include <string>

namespace io {

/// Wavefront OBJ of the triangles (1-based, as OBJ requires); coordinates with
/// 17 significant digits so they read back exactly.
void write_obj(const std::string& path, const LabeledSurface& surface);
/// Wavefront OBJ with one `f` line per polygon (1-based), 17 significant digits.
void write_obj(const std::string& path, const PolygonSurface& surface);

}  // namespace io
