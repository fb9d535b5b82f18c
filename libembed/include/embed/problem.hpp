#pragma once
// Loading an embedding problem: target, layout and landmarks, checked up
// front so that no work starts on input that cannot be embedded.
#include "embed/layout.hpp"
#include "embed/mesh_validation.hpp"
#include "embed/polygon_soup.hpp"
#include "embed/refinable_mesh.hpp"

#include <string>
#include <vector>

namespace embed {

enum class OrientationPolicy {
  Auto,  ///< flip the layout when its orientation is clearly opposite to the target's
  Flip,  ///< always reverse the layout
  Keep,  ///< never reverse it
};

/// Which point of a layout vertex is snapped to the nearest target vertex
/// when no landmarks are given.
enum class LayoutSnap {
  Auto,         ///< whichever of the two below lies nearer the target on average
  Vertices,     ///< the layout vertex itself (a layout drawn on the surface)
  LimitPoints,  ///< its Catmull-Clark limit point (a subdivision control mesh round the target)
};

/// The LayoutSnap named "auto", "vertices" or "limit" (the apps' --snap, Python's snap=).
/// @throw InputError for any other name.
LayoutSnap layout_snap_named(const std::string& name);

struct ProblemOptions {
  std::string target_path;
  std::string layout_path;
  std::string landmarks_path;  ///< empty: `landmarks`, or else snap layout vertices to nearest target vertices
  /// Target vertex per layout vertex, given directly (the Python module's
  /// arrays); used when `landmarks_path` is empty and this is not.
  std::vector<int> landmarks;
  OrientationPolicy orientation = OrientationPolicy::Auto;
  /// Before snapping, move and scale the layout so that its bounding box has
  /// the target's centre and diagonal (for layouts made in another frame).
  bool fit_layout_to_target = false;
  LayoutSnap snap = LayoutSnap::Auto;
  /// Drop the layout's interior vertices of valence 2 before anything else
  /// (without_valence_two): for quad meshing, where they do not change the
  /// patches but, as landmarks, pin the paths through them. A landmark file
  /// still gives one line per vertex of the file; those of dropped vertices
  /// are skipped.
  bool drop_valence_two = false;
  /// Auto flips when at least this fraction of the layout's face area
  /// (placed at the landmarks) faces against the target normals.
  double flip_area_fraction = 0.8;
  /// Warn when snapping moves a layout vertex farther than this fraction of
  /// the target's bounding-box diagonal.
  double far_snap_fraction = 0.05;
};

struct Problem {
  PolygonSoup target_soup;
  PolygonSoup layout_soup;  ///< as used, i.e. after a flip and without dropped vertices
  SurfaceTopology target_topology;
  SurfaceTopology layout_topology;
  RefinableMesh target;
  LayoutMesh layout;
  std::vector<int> landmarks;  ///< target vertex per layout vertex
  bool layout_flipped = false;
  /// Whether the landmarks were snapped from the layout's limit points
  /// (ProblemOptions::snap), not from its vertices or a landmark file.
  bool snapped_limit_points = false;
  /// Fraction of layout face area (at the landmarks) facing against the
  /// target normals, as given in the file (before any flip).
  double opposed_area_fraction = 0;
  std::vector<std::string> warnings;
};

/// The same fraction for the layout as used (after any flip): above 1/2 the
/// embedding is the layout's mirror image.
double opposed_area_fraction_as_used(const Problem& problem);

/// Reads target and layout from `options.target_path` and `layout_path`,
/// then make_problem.
/// @throw InputError naming the file and element of the first problem.
Problem load_problem(const ProblemOptions& options);

/// The checks and landmark placement of load_problem on meshes already in
/// memory (their `source` names them in messages); the paths in `options`
/// are not read, except `landmarks_path`.
/// @throw InputError naming the mesh (or landmark file) and element of the first problem.
Problem make_problem(PolygonSoup target, PolygonSoup layout, const ProblemOptions& options);

/// Fraction of the layout's face area, with each face placed at its
/// landmarks, whose vector area points against the target's vertex normals.
double opposed_area_fraction(const LayoutMesh& layout, const RefinableMesh& target,
                             const std::vector<int>& landmarks);

}  // namespace embed
