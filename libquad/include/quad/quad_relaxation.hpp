#pragma once
// A last, local clean-up of a quad mesh on its target: points near poor
// quads move, in the tangent plane, towards the mean of their neighbours or
// down the gradient of a penalty on their quads' corners (the squared
// shortfall of each corner's scaled Jacobian below a target), and are
// projected back onto the surface. A move is kept only if it lowers that
// penalty and inverts no quad that was not inverted; a layout vertex's
// point stays within a reach of its landmark. Quads still inverted then
// are untangled region by region, many points moving together
// (untangle_quads). Last, every point moves so, for squarer quads
// everywhere, no move lowering the lowest corner round it.
#include "quad/quad_mesh.hpp"

#include "embed/refinable_mesh.hpp"

#include <memory>
#include <vector>

namespace quad {

struct UntangleOptions {
  /// The points inside the quads within 1, 2, ... up to this many rings of
  /// an inverted quad move: the first region that mends is kept. 3 left the
  /// cow template 10 inverted quads, 5 leaves 3 (4 left 10, 8 and 12 left
  /// 3); each region that does not mend costs its rounds, so layouts with
  /// many unmendable quads take longer (docs/BENCHMARKS.md).
  int rings = 5;
  /// Regions tried in all (each ring count round each quad is one). A
  /// region that does not mend runs all its rounds: at five rings about
  /// 0.15 s per quad that none mends (random-landmark sphere20k, seed 1),
  /// so a layout with thousands of them would take minutes. 2000 is four
  /// times the most any measured case tried (483, that sphere unsmoothed);
  /// the quads left are counted and named as inverted ones always are.
  int max_regions = 2000;
  int outer_iterations = 20;   ///< rounds of: minimize, project onto the surface, adjust eps
  int inner_iterations = 200;  ///< L-BFGS iterations per round
};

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
  /// Then up to this many rounds over every point, corners below
  /// smoothing_target penalized, a move also kept only if the lowest corner
  /// round the point does not fall (so the least scaled Jacobian cannot, and
  /// no quad inverts). It lifts the mean scaled Jacobian where the
  /// parametrization leaves quads sheared far from any poor one: on the
  /// make-layout templates 0.86-0.94 -> 0.89-0.95 by the independent check
  /// (0.9 as the target: 0.005-0.01 less; docs/BENCHMARKS.md).
  int smoothing_rounds = 10;
  double smoothing_target = 0.95;
  /// After the rounds round poor quads, before the smoothing rounds:
  /// untangle_quads on what stays inverted (rings 0: not at all).
  UntangleOptions untangling;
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
    /// The normal at `position`, interpolated from the angle-weighted vertex
    /// normals (over the faces in the surface) of its face.
    Eigen::Vector3d normal;
    int face = -1;  ///< that face of the mesh
  };
  /// The closest point of the surface to p.
  Projection project(const Eigen::Vector3d& p) const;
  /// The same, the search started from `near`, this surface's projection of
  /// a point close to p: the tree is pruned by the distance to it from the
  /// start. Where p is equally close to two faces (over their common edge)
  /// either may come back, whichever the search meets first.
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

/// Mends quads that stay inverted (a corner against the surface normal
/// under it) where moving one point at a time cannot: round each, the
/// points inside the quads within a few rings (Hold::Free ones; anchored
/// and pinned points stay) move together in their
/// tangent planes to the minimum of a regularized untangling energy of
/// their quads' corners (Garanzha et al. 2021), then onto the surface,
/// while its eps shrinks. A region changes only if every quad of it comes
/// out uninverted; of such states the one with the highest lowest corner.
/// Returns the quads mended.
/// @throw std::invalid_argument unless `hold` has one entry per point.
int untangle_quads(QuadMesh& mesh, const SurfaceProjection& surface, const std::vector<Hold>& hold,
                   const UntangleOptions& options = {});

/// Relaxes `mesh` on `surface`, each point as `hold` says.
/// @throw std::invalid_argument unless `hold` has one entry per point.
RelaxationResult relax_quads(QuadMesh& mesh, const SurfaceProjection& surface, const std::vector<Hold>& hold,
                             const RelaxationOptions& options = {});

}  // namespace quad
