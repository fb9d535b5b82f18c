#pragma once
// Raw polygon meshes as read from disk, before any topological check.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace embed {

/// Vertices and polygons exactly as stored in a file (0-based indices).
/// Kept separate from halfedge structures so that validation can name
/// non-manifold or degenerate elements instead of silently dropping them.
struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> faces;
  /// The normals the file gives at the faces' corners (OBJ `vn` records
  /// named by `f a//n` or `a/t/n`), as written: one per corner, the faces'
  /// corners one after another (corner k of face f of a triangle soup at
  /// 3 f + k). Empty unless every `vn` record is valid and every corner
  /// names one. A flat-shaded file gives one normal per face; the quad
  /// stage measures against these.
  std::vector<Eigen::Vector3d> corner_normals;
  std::string source;  ///< file the soup was read from, for messages
};

/// Reads OBJ, OFF (also SHREC-style headers with a non-zero edge count),
/// PLY (ASCII and binary) and STL (ASCII and binary; coincident corners are
/// merged). The format is chosen by the file extension (case-insensitive).
///
/// - OBJ: `v x y z [...]`, `vn x y z` and `f` records (`a`, `a/t`, `a//n`,
///   `a/t/n`, negative = relative indices); all other records are ignored.
/// - OFF: `[ST][C][N][4][n]OFF` headers, counts on the header line or after
///   it, `#` comments; values after x y z on a vertex line and after a face's
///   indices (colours, normals) are ignored. One record per line.
/// - PLY 1.0 ascii / binary_little_endian / binary_big_endian: x y z of any
///   scalar type from element `vertex`, list `vertex_indices` (or
///   `vertex_index`) from element `face`; everything else is skipped.
/// - STL: binary when 84 + 50 * count equals the file size (or the file does
///   not start with "solid"); corners with identical coordinates become one
///   vertex (-0 and +0 are identical).
///
/// Messages look like `"<path>: line 12: face index 7 out of range (file has
/// 5 vertices)"` or `"<path>: vertex 3 has a non-finite coordinate"` (vertex
/// numbers are 0-based); a soup without vertices or faces gives
/// `"<path>: contains no faces"`.
/// @param[in] path  file to read; copied into PolygonSoup::source.
/// @throw InputError naming the file and line/element when the file is
///        missing, truncated, malformed, empty, holds non-finite coordinates
///        or out-of-range indices.
PolygonSoup read_polygon_soup(const std::string& path);

}  // namespace embed
