#pragma once
// Binary glTF 2.0 (.glb: Blender, web viewers), positions as 32-bit floats,
// indices as uint32.
// Every writer checks its input first and throws std::invalid_argument
// (naming the function, the file and the offending element) for out-of-range
// point indices, arrays of the wrong size and the like, so a bad call never
// produces a half-written or silently wrong file; failing to write the file
// throws std::runtime_error naming the path.
#include "io/surfaces.hpp"

#include <string>

namespace io {

/// Binary glTF 2.0: the surface with per-vertex colours by face label (faces are
/// unwelded so each patch has a flat colour) and the polylines as a LINES primitive.
/// Positions are stored as 32-bit floats, indices as uint32. A primitive with
/// nothing to draw (no triangles / no polyline segments) is omitted.
void write_glb(const std::string& path, const LabeledSurface& surface, const LabeledPolylines& lines);
/// Binary glTF 2.0: the surface with POSITION, NORMAL (area-weighted vertex
/// normals), TEXCOORD_0 (v flipped to glTF's top-left origin), and a material
/// whose base colour texture is `image`, stored as PNG in a bufferView.
/// Validates like the other writers (std::invalid_argument naming file and
/// element; std::runtime_error on I/O).
void write_textured_glb(const std::string& path, const TexturedSurface& surface, const RgbImage& image);

}  // namespace io
