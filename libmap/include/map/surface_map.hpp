#pragma once
// libmap: patchwise inter-surface maps from two embeddings of one layout
// (paper Sec. 5.4). This header fixes the representation; building, checking
// and texture transfer come with the inter-surface-map issue.
#include <Eigen/Core>
#include <vector>

namespace map {

/// A point on a triangle mesh: a face and barycentric coordinates in it.
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

/// Map from the vertices of model A onto model B (one point per vertex of A).
struct VertexMap {
  std::vector<SurfacePoint> image;
};

}  // namespace map
