#pragma once
// Two seamless charts of one domain (surface_map.hpp): where every triangle
// of one lies in the other, and their overlay.
#include "map/surface_map.hpp"
#include "quad/seamless_parametrization.hpp"

#include <vector>

namespace map {

using Chart = quad::SeamlessParametrization;

/// Per triangle of `from`, where its centroid is in `through`; the motion
/// takes the coordinates of the triangle's own patch chart of `from` into
/// the chart of the triangle found. Found breadth first across `from`'s
/// triangles, each by a short walk from a neighbour's location: around a
/// landmark the domain is a cone, on which a point past two sides of a
/// polygon has more than one place, and following `from`'s adjacency picks
/// the place `from` means.
/// @throw std::logic_error if a walk leaves the layout (charts of different domains).
std::vector<Chart::Location> locate_centroids(const Chart& from, const Chart& through);

/// The overlay of `a_chart` and `b_chart`, from `locate_centroids(a_chart, b_chart)`.
/// @throw std::logic_error if B's triangles do not cover one of A's.
Overlay make_overlay(const quad::PatchMesh& a_patches, const Chart& a_chart, const quad::PatchMesh& b_patches,
                     const Chart& b_chart, const std::vector<Chart::Location>& a_in_b);

}  // namespace map
