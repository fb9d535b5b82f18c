#pragma once
// Meshes made in code, for tests, examples and benchmarks.
#include "embed/polygon_soup.hpp"

#include <cstdint>
#include <vector>

namespace embed::shapes {

/// Unit sphere: icosahedron with each face split into frequency^2 triangles,
/// vertices projected onto the sphere. 20*frequency^2 faces.
PolygonSoup icosphere(int frequency);

/// Axis-aligned cube layout, vertices at (+-1/sqrt3, ...), outward quads.
PolygonSoup cube_layout();

/// Regular tetrahedron layout, outward triangles.
PolygonSoup tetrahedron_layout();

/// Regular octahedron layout, vertices at +-x, +-y, +-z, outward triangles.
PolygonSoup octahedron_layout();

/// Regular icosahedron layout on the unit sphere (icosphere(1)), outward triangles.
PolygonSoup icosahedron_layout();

/// Flat triangulated grid in the xy-plane, normal +z: vertices (i, j) for
/// 0 <= i <= nx, 0 <= j <= ny at index j*(nx+1)+i, each cell split by its
/// diagonal. A disk.
PolygonSoup grid_disk(int nx, int ny);

/// `count` distinct vertex indices in [0, num_vertices), from a seeded generator.
std::vector<int> random_vertices(int count, int num_vertices, std::uint64_t seed);

/// The soup moved by a random smooth deformation of space (seeded,
/// reproducible across platforms): a random rotation and anisotropic scaling
/// (axis factors in [1 - 0.3 strength, 1 + 0.3 strength]) followed by four
/// Gaussian bumps of width 0.2-0.4 times the bounding-box diagonal. For
/// strength <= 1 the bumps' displacement gradient stays below the scaling's
/// smallest factor, so the map is a diffeomorphism of space: the surface
/// stays embedded and keeps its orientation. Connectivity and vertex order are kept (landmarks carry over).
PolygonSoup smooth_deformation(const PolygonSoup& soup, std::uint64_t seed, double strength = 1.0);

}  // namespace embed::shapes
