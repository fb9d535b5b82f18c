#pragma once
// A last, local clean-up of a quad mesh on its target: points near poor
// quads move, in the tangent plane, towards the mean of their neighbours or
// down the gradient of a penalty on their quads' corners (the squared
// shortfall of each corner's scaled Jacobian below a target), and are
// projected back onto the surface. A move is kept only if it lowers that
// penalty and inverts no quad that was not inverted; a layout vertex's
// point stays within a reach of its landmark.
#include "quad/quad_mesh.hpp"

#include "embed/refinable_mesh.hpp"

#include <memory>
#include <utility>
#include <vector>

namespace quad {

struct RelaxationOptions {
  int rounds = 50;
  /// Quads with a scaled Jacobian below this, and every vertex within
  /// `rings` edges of them, take part.
  double poor_quality = 0.5;
  /// Corners with a scaled Jacobian below this are penalized (squared shortfall).
  double target_quality = 0.8;
  int rings = 2;
  /// How far an anchored point (relax_quads) may move from where it started,
  /// in its mean edge length there; 0: it stays. A landmark the layout's
  /// edges meet at far from 360/valence degrees folds its quads however
  /// the others move; within one edge of it, the inverted quads on the
  /// shared data's layouts went 48 -> 9 (docs/BENCHMARKS.md).
  double anchor_reach = 1.0;
};

/// The surface made of `mesh`'s faces whose entry in `face_in_surface` is
/// nonzero, for closest-point queries (an AABB tree, built once).
class SurfaceProjection {
public:
  SurfaceProjection(const embed::RefinableMesh& mesh, const std::vector<char>& face_in_surface);
  ~SurfaceProjection();
  SurfaceProjection(const SurfaceProjection&) = delete;
  SurfaceProjection& operator=(const SurfaceProjection&) = delete;
  struct Projection {
    Eigen::Vector3d position;  ///< the closest surface point
    Eigen::Vector3d normal;    ///< there, interpolated from the angle-weighted vertex normals of its face
    int face = -1;             ///< that face of the mesh
  };
  Projection project(const Eigen::Vector3d& p) const;
  /// The same, the search started from `near`, the projection of a point
  /// close to p: the tree is pruned by its distance from the start (the
  /// relaxation's small moves take half the time).
  Projection project(const Eigen::Vector3d& p, const Projection& near) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Sets every point's normal to the surface's normal at its closest point
/// (the mesh's points lie on the surface; a lifted point's own triangle, of
/// a finely refined target, has a flat normal that can turn far from the
/// smooth one).
void assign_surface_normals(QuadMesh& mesh, const SurfaceProjection& surface);

/// How a point of the mesh may move in relax_quads.
enum class Hold : char {
  Free,
  Anchored,  ///< within anchor_reach times its mean edge length at the start of where it started (a layout vertex)
  Pinned,    ///< not at all (the boundary of a disk layout)
};

/// Relaxes `mesh` on `surface`, each point as `hold` says.
/// @throw std::invalid_argument unless `hold` has one entry per point.
RelaxationResult relax_quads(QuadMesh& mesh, const SurfaceProjection& surface, const std::vector<Hold>& hold,
                             const RelaxationOptions& options = {});

}  // namespace quad
