#pragma once
// The layout: a polygon mesh whose vertices are landmarks. Handles of the
// layout carry an l_ prefix, handles of the target a t_ prefix.
#include <Eigen/Core>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <vector>

namespace embed {

struct PolygonSoup;

using LayoutMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

/// Builds the layout from a soup that passed validate_layout.
/// @throw InputError if OpenMesh refuses a face (should not happen after validation).
LayoutMesh make_layout_mesh(const PolygonSoup& soup);

/// Where the Catmull-Clark subdivision surface of `layout`, its vertices at
/// `points`, passes through each vertex's limit: the point on the surface a
/// control mesh stands for, where the vertex itself lies off it. Interior
/// vertices: one subdivision step, then the limit stencil of the quad mesh
/// it makes, (n^2 v + 4 sum(edge points) + sum(face points)) / (n (n + 5))
/// for valence n (Halstead et al. 1993); boundary vertices: the limit of
/// the cubic B-spline boundary curve, (previous + 4 v + next) / 6.
std::vector<Eigen::Vector3d> subdivision_limit_points(const LayoutMesh& layout,
                                                      const std::vector<Eigen::Vector3d>& points);

/// The layout without its interior vertices of valence 2, which only shape
/// an edge (the Bunny's twenty-gons: quads with four such vertices per
/// side): each leaves its two faces, whose two edges there become one.
/// `kept`: the remaining vertices' indices in `soup`, in order.
/// @throw InputError naming the face if that leaves a face fewer than 3 corners.
PolygonSoup without_valence_two(const PolygonSoup& soup, std::vector<int>& kept);

/// The same polygons with reversed orientation (and their corners' normals,
/// if one per corner, reordered with them and negated; otherwise dropped).
PolygonSoup reversed(const PolygonSoup& soup);

}  // namespace embed
