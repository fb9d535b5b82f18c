#pragma once
// libquad: quad meshes whose base complex is exactly an embedded layout
// (paper Sec. 5.3). This header fixes the interface's vocabulary; the
// algorithms (path smoothing, chord subdivision counts, per-patch Tutte
// embedding onto a rectangle, regular resampling) come with the quad-meshing
// issue.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace quad {

struct QuadMeshOptions {
  /// Target edge length of the quads, relative to the target's bounding-box diagonal.
  double target_edge_length = 0.01;
};

/// A conforming quad mesh and how it relates to the layout.
struct QuadMesh {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 4>> quads;  ///< counter-clockwise seen from outside
  std::vector<int> quad_patch;            ///< layout face of each quad
};

/// Quality figures reported for every quad mesh.
struct QuadQuality {
  double min_scaled_jacobian = 0;
  double max_angle_deviation_deg = 0;  ///< from 90 degrees
  int flipped_or_degenerate = 0;
  int patch_count = 0;
};

}  // namespace quad
