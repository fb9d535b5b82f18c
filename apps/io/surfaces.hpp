#pragma once
// The plain arrays the writers and the renderer take (points, triangles,
// polygons, polylines, labels, cell data, texture coordinates, images), so
// that they do not depend on the embedding's data structures; and the colour
// a label is drawn in.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace io {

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

/// A polygon mesh with named per-cell arrays (each one value per cell).
struct PolygonSurface {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> polygons;  ///< point indices, >= 3 each, counter-clockwise
  std::vector<std::pair<std::string, std::vector<int>>> int_cell_data;
  std::vector<std::pair<std::string, std::vector<double>>> double_cell_data;
};

/// A triangle surface with one texture coordinate per point.
struct TexturedSurface {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside
  std::vector<Eigen::Vector2d> texcoords;     ///< per point; (0,0) = bottom left of the image
};

/// 8-bit RGB image, rows from the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
};

/// A distinct, well-separated colour for label i (labels < 0 give grey).
/// Deterministic: golden-ratio hue steps at fixed saturation and value; RGB in [0, 1].
std::array<float, 3> label_color(int label);

}  // namespace io
