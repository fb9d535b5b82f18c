#pragma once
// libmap: patchwise compatible inter-surface maps from two embeddings of one
// layout (paper Sec. 5.4). Every patch of A and its partner on B are mapped
// onto the same convex polygon (libquad's patch maps: mean-value Tutte,
// boundary by arc length per layout edge, certified injective); a point of A
// goes to the point of B with the same polygon coordinates. Points on a
// layout edge go to the point at the same arc-length fraction of the partner
// path, and landmarks to landmarks, so the map is continuous across patches.
#include "embed/path_network.hpp"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace map {

/// A point on a triangle mesh: a face and barycentric coordinates in it.
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

/// The closest point of a triangle mesh to a position (CGAL AABB tree), as a
/// face and barycentric coordinates; keeps a reference to `mesh`.
class SurfaceLocator {
public:
  explicit SurfaceLocator(const embed::RefinableMesh& mesh);
  ~SurfaceLocator();
  SurfacePoint locate(const Eigen::Vector3d& p) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Map from the vertices of one mesh onto another (one point per vertex).
struct VertexMap {
  std::vector<SurfacePoint> image;
};

/// Why two path networks cannot be mapped onto each other (empty: they can):
/// layouts with different connectivity, incomplete embeddings, cyclic orders
/// at a landmark that differ from the layout's.
std::vector<std::string> check_compatible(const embed::PathNetwork& a, const embed::PathNetwork& b);

/// Distortion of a map per source triangle, from the singular values
/// s1 >= s2 of its Jacobian (image triangle against source triangle), both
/// divided by the global scale sqrt(area(image) / area(source)).
struct Distortion {
  std::vector<double> area_ratio;           ///< s1 s2 (1 = area preserving)
  std::vector<double> conformal_ratio;      ///< s1 / s2 (1 = conformal)
  std::vector<double> symmetric_dirichlet;  ///< (s1^2 + s2^2 + s1^-2 + s2^-2) / 4 (1 = isometric)
  std::vector<char> flipped;  ///< image triangle faces against the target surface, or has no area
  int flipped_count = 0;
  double max_area_ratio = 0, mean_area_ratio = 0;  ///< of max(r, 1/r)
  double max_conformal_ratio = 0, mean_conformal_ratio = 0;
  double max_symmetric_dirichlet = 0, mean_symmetric_dirichlet = 0;
};

struct CrossParameterization {
  VertexMap a_to_b;  ///< per original vertex of A, a point on the original B
  VertexMap b_to_a;
  Distortion distortion_a_to_b;  ///< per original face of A
  Distortion distortion_b_to_a;
  double seconds = 0;
};

/// Maps the original meshes `a_mesh` and `b_mesh` (before any refinement;
/// their vertices keep their indices in the networks' refined meshes) onto
/// each other through their embeddings of one layout.
/// @throw embed::InputError if check_compatible finds a problem.
CrossParameterization cross_parameterize(const embed::PathNetwork& a, const embed::RefinableMesh& a_mesh,
                                         const embed::PathNetwork& b, const embed::RefinableMesh& b_mesh);

/// Position of a surface point.
Eigen::Vector3d position(const embed::RefinableMesh& mesh, const SurfacePoint& p);

/// Distortion of the piecewise-linear map that sends each vertex of `source`
/// to `map.image` on `target`.
Distortion measure_distortion(const embed::RefinableMesh& source, const VertexMap& map,
                              const embed::RefinableMesh& target);

/// The map file (docs/FILE_FORMATS.md): both directions, reloadable.
void write_map(const std::string& path, const CrossParameterization& map, int a_faces, int b_faces);
/// @throw embed::InputError naming the file and line for malformed content.
CrossParameterization read_map(const std::string& path);

}  // namespace map
