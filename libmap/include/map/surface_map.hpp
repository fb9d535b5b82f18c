#pragma once
// libmap: patchwise compatible inter-surface maps from two embeddings of one
// layout (paper Sec. 5.4; the optimization after Schmidt et al. 2019,
// "Distortion-Minimizing Injective Maps Between Surfaces").
//
// The common domain: every layout face of degree n is a regular n-gon of unit
// side, glued to its neighbours along the sides. Both models get a seamless
// parametrization onto it (libquad: landmarks pinned at the polygon corners,
// the embedded paths free to move across the surface, no triangle ever
// inverting), and a point of A goes to the point of B with the same domain
// coordinates. Then A's chart is optimized for the distortion of the
// composed map A -> B itself, measured through B's chart, and after it B's
// chart for the map B -> A through A's, both charts kept injective; the
// map is therefore a bijection between the surfaces as
// long as the charts are, and landmarks map exactly onto landmarks. Of that
// map and the one through the two charts' Tutte starts (each patch onto its
// polygon, sides by arc length), the one with fewer flipped triangles is
// kept. The vertex maps read off it can still flip a triangle where a chart
// bends inside it; they are untangled on the surfaces (untangle_vertex_map)
// and last relaxed there for lower distortion (relax_vertex_map).
#include "embed/path_network.hpp"

#include <Eigen/Core>
#include <functional>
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

/// The common refinement of A's and B's triangles in the domain: every face
/// is a convex piece of one triangle of A and one of B, and the map sends
/// each piece's points on A affinely onto its points on B. It is a bijection
/// by construction, exact up to round-off: no piece can flip.
struct Overlay {
  std::vector<Eigen::Vector3d> on_a, on_b;  ///< per vertex, its point on A and on B
  std::vector<std::vector<int>> faces;      ///< convex polygons, counter-clockwise on both surfaces
};

struct VertexMapRelaxSettings {
  int max_sweeps = 100;
  /// The sweeps end when one lowers the energy by less than this fraction.
  double relative_tolerance = 1e-3;
  /// Weight of the area term beside the conformal one: at 0.1 the mean area
  /// ratio came out above the charts' map on three of seven pairs, at 0.3
  /// only on one, with the symmetric Dirichlet energy lower on all seven
  /// (docs/BENCHMARKS.md).
  double area_weight = 0.3;
  /// No move may leave the largest conformal ratio round its vertex above
  /// both what it was and min(this, the map's largest before), so the map's
  /// largest never rises: the energy is a sum, and would otherwise trade its
  /// worst triangles for the rest.
  double conformal_allowance = 3;
  /// Rounds of sweeps (until a sweep gains less than the tolerance, at most
  /// max_sweeps in all) each followed by up to `newton_steps` projected-Newton
  /// steps on all images together; the rounds end when one gains less than
  /// the tolerance. newton_steps 0: sweeps only. Four rounds gave cat/horse
  /// and the rabbits the figures of eight within 0.004 in three quarters of
  /// the time (docs/BENCHMARKS.md).
  int max_rounds = 4;
  int newton_steps = 10;
};

struct VertexMapRelaxation {
  int sweeps = 0, newton_steps = 0;
  int moves = 0;  ///< the sweeps' (a vertex may move in several)
  /// Mean per source area, over the unflipped triangles, of q^2 with
  /// q = s1/s2 + s2/s1 + area_weight (a + 1/a), a = s1 s2 over the map's
  /// overall area ratio before the relaxation ((2 + 2 area_weight)^2 =
  /// isometric up to scale). Squared, so that the worst triangles weigh
  /// more: against q itself, the largest conformal ratios came out lower on
  /// five of seven pairs, and the means too (docs/BENCHMARKS.md).
  double energy_before = 0, energy_after = 0;
  /// How far the images moved, over the target's bounding-box diagonal.
  double mean_shift = 0, max_shift = 0;
};

struct MapSettings {
  /// Most rounds (one Newton step each) of optimizing A's chart for the
  /// composed map, and as many for B's after it; 0: only the Tutte charts' map.
  /// With the vertex maps relaxed afterwards, more rounds than 40 changed
  /// cat/horse's figures by noise and cost 8 s (docs/BENCHMARKS.md). The cap
  /// holds with the relaxation off too.
  int max_rounds = 40;
  /// Each of the two phases of each chart (the other's metric held still,
  /// then moving) ends when a round lowers the energy by less than this fraction.
  double relative_tolerance = 1e-4;
  /// The vertex maps' relaxation at the end (relax_vertex_map); max_sweeps 0: none.
  VertexMapRelaxSettings relaxation;
  /// Whether to build the overlay (CrossParameterization::overlay).
  bool overlay = false;
  /// Called with a line of progress (for stderr).
  std::function<void(const std::string&)> progress;
};

struct CrossParameterization {
  VertexMap a_to_b;  ///< per original vertex of A, a point on the original B
  VertexMap b_to_a;
  Distortion distortion_a_to_b;  ///< per original face of A
  Distortion distortion_b_to_a;
  /// Conformal energy (MIPS; 4 = conformal) of the optimized composed map
  /// A -> B, per area of A, measured on the charts' triangles, before and
  /// after the optimization of both charts.
  double energy_start = 0, energy_final = 0;
  int rounds = 0;  ///< rounds of the optimization that lowered the energy, both charts'
  /// Whether the optimized map was kept; else the Tutte charts' map had
  /// fewer flipped triangles (the energies are still the optimization's).
  bool optimized = false;
  /// Whether the optimization stopped early, its map flipping more
  /// triangles than the Tutte charts' (checked every 10 rounds of A's chart
  /// and after them); `rounds` then counts the rounds made.
  bool optimization_stopped = false;
  /// The vertex maps can flip triangles although both charts are injective:
  /// the charts bend inside a triangle that a path crosses, so its corners'
  /// images can come out in reverse order. At the end the vertex maps are
  /// untangled (untangle_vertex_map, no triangle above the direction's
  /// largest conformal ratio or 10; landmarks stay): flipped triangles
  /// before that (0 if there were none), and the moves made. The overlay and
  /// the energies are the charts'.
  int flipped_before_untangling = 0, untangling_moves = 0;
  /// Then the vertices whose image stars fold though no triangle flips
  /// (unfold_vertex_map) move: the moves made, both directions.
  int unfolding_moves = 0;
  /// Then the vertex maps are relaxed for lower distortion (relax_vertex_map),
  /// moving from where the untangling left them by the shifts reported here.
  VertexMapRelaxation relaxation_a_to_b, relaxation_b_to_a;
  Overlay overlay;  ///< empty unless MapSettings::overlay
  /// Why the overlay is empty although asked for (its clipping found a
  /// piece of A not covered by B's triangles); empty otherwise.
  std::string overlay_problem;
  double seconds = 0;
};

/// Maps the original meshes `a_mesh` and `b_mesh` (before any refinement;
/// their vertices keep their indices in the networks' refined meshes) onto
/// each other through their embeddings of one layout.
/// @throw embed::InputError if check_compatible finds a problem.
/// @throw std::runtime_error if a patch cannot be mapped injectively (naming the layout face).
CrossParameterization cross_parameterize(const embed::PathNetwork& a, const embed::RefinableMesh& a_mesh,
                                         const embed::PathNetwork& b, const embed::RefinableMesh& b_mesh,
                                         const MapSettings& settings = {});

/// Position of a surface point.
Eigen::Vector3d position(const embed::RefinableMesh& mesh, const SurfacePoint& p);

/// Distortion of the piecewise-linear map that sends each vertex of `source`
/// to `map.image` on `target`.
Distortion measure_distortion(const embed::RefinableMesh& source, const VertexMap& map,
                              const embed::RefinableMesh& target);

/// Moves the images of the vertices of flipped triangles (as measure_distortion
/// judges them) on `target`. Each vertex of one, unless in `fixed_vertices`
/// or next to an unmapped vertex, tries a few points (on the way to the mean
/// of its neighbours' images, round it in the tangent plane, just across the
/// far edge of each of its flipped triangles; each put onto the surface) and
/// moves to the one that leaves the fewest of its triangles flipped, or as
/// many with less flipped image area (so that a cluster comes apart one step
/// at a time), if that is better than where it is and no triangle round it
/// gets a conformal ratio above max(`worst_allowed`, the largest round it
/// before). Rounds until nothing moves, at most 50, at most 5 without fewer
/// flipped triangles, and at most 5 million points tried; returns the moves
/// made (a vertex may move in several rounds).
int untangle_vertex_map(const embed::RefinableMesh& source, VertexMap& map, const embed::RefinableMesh& target,
                        const SurfaceLocator& on_target, const std::vector<int>& fixed_vertices, double worst_allowed);

/// Moves the images of vertices whose image star folds: one of its image
/// triangles turns the other way in the plane of them all (their area
/// normals summed), which the flip test of measure_distortion can pass on a
/// tip or ridge of `target`. Each such vertex, alone or with one of its
/// neighbours, tries points (on the way to the mean of its neighbours'
/// images, round it in the tangent plane; for two, every pair of theirs)
/// and moves to the ones that leave the fewest folds and flipped triangles
/// round them (never a flip more), or as many with a lower largest conformal
/// ratio, none above max(`worst_allowed`, the largest before); landmarks in
/// `fixed_vertices` stay. Up to 10 rounds; returns the moves made.
int unfold_vertex_map(const embed::RefinableMesh& source, VertexMap& map, const embed::RefinableMesh& target,
                      const SurfaceLocator& on_target, const std::vector<int>& fixed_vertices, double worst_allowed);

/// Lowers the distortion of a vertex map on the surfaces (the energy of
/// VertexMapRelaxation); the images of `fixed_vertices`, of vertices next to
/// an unmapped one and of flipped triangles stay. Sweeps over the vertices:
/// each goes to the minimum of its triangles' energy with its neighbours held
/// (Newton's method in the plane of its image triangles, then put onto
/// `target`) if the energy measured on the surface falls, no triangle round
/// it flips, and its conformal ratios stay within the bound of
/// `conformal_allowance`. After the sweeps, projected-Newton steps on all
/// images together (each in its tangent plane, then put onto `target`),
/// kept on the same three conditions for the whole map; then sweeps again.
VertexMapRelaxation relax_vertex_map(const embed::RefinableMesh& source, VertexMap& map,
                                     const embed::RefinableMesh& target, const SurfaceLocator& on_target,
                                     const std::vector<int>& fixed_vertices,
                                     const VertexMapRelaxSettings& settings = {});

/// The map file (docs/FILE_FORMATS.md): both directions, reloadable.
void write_map(const std::string& path, const CrossParameterization& map, int a_faces, int b_faces);
/// @throw embed::InputError naming the file and line for malformed content.
CrossParameterization read_map(const std::string& path);

}  // namespace map
