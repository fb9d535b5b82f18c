#pragma once
// The layout: a polygon mesh whose vertices are landmarks. Handles of the
// layout carry an l_ prefix, handles of the target a t_ prefix.
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

namespace embed {

struct PolygonSoup;

using LayoutMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

/// Builds the layout from a soup that passed validate_layout.
/// @throw InputError if OpenMesh refuses a face (should not happen after validation).
LayoutMesh make_layout_mesh(const PolygonSoup& soup);

/// The same polygons with reversed orientation.
PolygonSoup reversed(const PolygonSoup& soup);

}  // namespace embed
