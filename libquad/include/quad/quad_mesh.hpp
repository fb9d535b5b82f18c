#pragma once
// libquad: quad meshes whose base complex is exactly an embedded layout
// (paper Sec. 5.3). Each patch gets an a x b rectangle (a, b: its quads per
// side, equal on opposite sides and across every layout edge), the patches
// are parametrized seamlessly onto their rectangles (layout edges free to
// move, see seamless_parametrization.hpp), and the integer grid of every
// rectangle is lifted to the surface; the grids share their boundary points,
// so the result is one conforming quad mesh. Last, the points around poor
// quads are relaxed on the surface (quad_relaxation.hpp).
//
// Interior layout vertices of valence 2 are not corners: the edges through
// them form one side (a "chain"), so a face whose sides are subdivided (the
// Bunny layout's twenty-gons) is still a quad. A layout with other faces is
// first made into a quad layout on the surface: every n-gon split into n
// quads around a centre point (quad_layout_refinement.hpp), as one
// Catmull-Clark step would, and its quads kept whole (their sides next to a
// split face get a T-junction, whose position the counts choose).
#include "embed/path_network.hpp"

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace quad {

struct QuadMeshOptions {
  /// Target edge length of the quads in model units; <= 0: the mean edge
  /// length of the unrefined target.
  double edge_length = 0;
  /// If > 0, choose the edge length so that the quad count is as close to
  /// this as the integer counts allow (edge_length is then ignored).
  int faces = 0;
  /// Quads may be rectangles up to max_aspect : 1 where the counts do not
  /// fit the surface (SeamlessSettings::max_aspect); 1: squares. Over
  /// compare-quads' 25 cases, 2 raised the mean scaled Jacobian on all 25
  /// (armadillo template 0.880 -> 0.907, dumbbell cube 0.871 -> 0.952) and
  /// the 5th percentile on 21, with the same inverted quads, at the cost of
  /// longer quads: the 90th percentile of the aspect ratio rose on all 25
  /// (docs/BENCHMARKS.md).
  double max_aspect = 2;
  /// Relax the vertices around poor quads on the surface (quad_relaxation.hpp).
  bool relax = true;
};

/// The quad layout the mesh is built on: the input layout, with its faces
/// other than quads split (quad_layout_refinement.hpp).
struct QuadLayout {
  /// Input faces split into quads; 0: the layout itself. Normally its
  /// non-quad faces; all faces when the counts cannot be made to fit
  /// otherwise (a notice then says so).
  int split_faces = 0;
  /// Corners of every patch, counter-clockwise, as node ids: layout vertex
  /// v is v, then the split points on the input's sides, then the centres of
  /// the split faces (numbered as in RefinedLayout).
  std::vector<std::array<int, 4>> patches;
  std::vector<int> patch_face;  ///< layout face each patch lies in
  std::vector<int> side_points;   ///< nodes put on the input's sides by the split
  std::vector<int> face_centres;  ///< per input face: its centre node, -1 if not split
  int num_nodes = 0;
};

/// What the final relaxation (quad_relaxation.hpp) did.
struct RelaxationResult {
  int moves = 0;                ///< accepted vertex moves, over all rounds
  int inverted_before = 0, inverted_after = 0;
  double min_scaled_jacobian_before = 0, min_scaled_jacobian_after = 0;
  /// The farthest a layout vertex's point moved off its landmark, in its
  /// mean edge length there (RelaxationOptions::anchor_reach bounds it).
  double max_anchor_shift = 0;
  int untangled = 0;  ///< inverted quads untangle_quads mended
};

/// A conforming quad mesh and how it relates to the layout.
struct QuadMesh {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> point_normals;  ///< unit target normal under each point
  std::vector<std::array<int, 4>> quads;       ///< counter-clockwise seen from outside
  std::vector<int> quad_patch;                 ///< sub-patch of each quad (index into QuadLayout::patches)
  std::vector<int> node_points;                ///< point of each quad-layout node (-1: not a node, e.g. valence 2)
};

struct QuadMeshResult {
  QuadMesh mesh;
  QuadLayout layout;
  /// Per sub-patch: quads along its sides 0-1 / 3-2 and along 1-2 / 0-3.
  std::vector<std::array<int, 2>> patch_counts;
  int num_chords = 0;  ///< classes of sides with one count
  double edge_length = 0;  ///< the edge length the counts were chosen from
  int uniform_weight_patches = 0;  ///< patches whose mean-value map folded
  int dividing_edges_split = 0;
  /// The seamless parametrization's mean distortion energy (4 = isometric,
  /// distortion_solver.hpp) at the start (Tutte onto the rectangles) and at
  /// the end, and its Newton iterations.
  std::array<double, 2> parametrization_energy{};
  int parametrization_iterations = 0;
  int aspect_iterations = 0;  ///< Newton iterations of the rounds that free the quads' aspect
  /// Points of the split that moved in it: the regular ones, split points
  /// between two split faces and centres of split quads. T-junctions on a
  /// kept quad's side and the centres of other faces (cones) stay.
  int moved_split_nodes = 0;
  RelaxationResult relaxation;
  std::vector<std::string> notices;  ///< fallbacks taken, for the user
};

/// @pre network.is_complete(), patches valid.
/// @throw embed::InputError if the edge length asks for more than 20 million quads;
/// std::runtime_error if a patch cannot be mapped injectively.
QuadMeshResult make_quad_mesh(const embed::PathNetwork& network, const QuadMeshOptions& options = {});

/// The surface a quad mesh lies on: the refined target with the patch of
/// each face (-1 outside a disk layout), or, when the patches cover it all,
/// the target with its refinement undone, every face in (the same surface;
/// the refinement's slivers slow every distance query, the penguin's
/// embedding makes 1.9 million triangles of 6720).
struct QuadSurface {
  embed::RefinableMesh mesh;
  std::vector<int> face_patch;  ///< >= 0: part of the surface
};
QuadSurface quad_surface(const embed::RefinableMesh& refined_target, const std::vector<int>& refined_face_patch);

/// Quality figures of a quad mesh.
struct QuadQuality {
  int quad_count = 0;
  int patch_count = 0;
  double min_scaled_jacobian = 0;
  double mean_scaled_jacobian = 0;
  double max_angle_deviation_deg = 0;  ///< of corner angles from 90 degrees
  /// A quad's aspect ratio: the longer over the shorter of its two pairs of
  /// opposite edges (each pair's lengths summed); 1 for a square, also for
  /// a rhombus (that is the scaled Jacobian's part). Median and 90th
  /// percentile over the quads.
  double median_aspect_ratio = 0;
  double p90_aspect_ratio = 0;
  int flipped_quads = 0;     ///< a corner turns against the surface normal
  int degenerate_quads = 0;  ///< an edge shorter than 1e-12 of the bounding-box diagonal
  /// Two-sided Hausdorff distance between the quad mesh (split into
  /// triangles) and the target, relative to the target's bounding-box
  /// diagonal; sampled at the quad triangles' vertices, edge midpoints and
  /// centres, and at up to 200000 target vertices (of the unrefined target
  /// when the patches cover it all).
  double hausdorff_relative = 0;
  /// Interior vertex valence (quads around it) -> number of such vertices, for valence != 4.
  std::vector<std::pair<int, int>> irregular_valences;
  int boundary_vertices = 0;
};

/// Scaled Jacobian of each quad: min over corners of
/// ((e_next x e_prev) . n) / (|e_next| |e_prev|), n the target normal under the corner.
std::vector<double> scaled_jacobians(const QuadMesh& mesh);
/// The same for one quad, and per corner.
double scaled_jacobian(const QuadMesh& mesh, int quad);
std::array<double, 4> corner_scaled_jacobians(const QuadMesh& mesh, int quad);
/// Aspect ratio of each quad (see QuadQuality); infinity where a pair of edges has no length.
std::vector<double> aspect_ratios(const QuadMesh& mesh);

/// `refined_target` and `refined_face_patch` as in embed::PathNetwork: faces
/// outside every patch (beyond a disk layout) are not part of the Hausdorff
/// comparison. When the patches cover everything, the comparison uses the
/// target with its refinement undone (the same surface, fewer slivers).
QuadQuality measure_quality(const QuadMesh& mesh, int patch_count, const embed::RefinableMesh& refined_target,
                            const std::vector<int>& refined_face_patch);

}  // namespace quad
