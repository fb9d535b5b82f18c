#pragma once
// Up-front checks of target and layout meshes. Every refusal is an
// InputError naming the file, the element and the problem.
#include <string>

namespace embed {

struct PolygonSoup;

/// Topological summary of a checked surface.
struct SurfaceTopology {
  int num_vertices = 0;
  int num_edges = 0;
  int num_faces = 0;
  int num_boundary_loops = 0;
  int euler_characteristic() const { return num_vertices - num_edges + num_faces; }
  bool is_closed() const { return num_boundary_loops == 0; }
  /// Genus of a connected orientable surface.
  int genus() const { return (2 - euler_characteristic() - num_boundary_loops) / 2; }
};

/// Checks what every surface must satisfy: polygons with >= 3 distinct
/// corners, finite coordinates, every vertex used, manifold edges and
/// vertices, consistent orientation, one connected component.
/// `what` names the role in messages ("target", "layout").
/// @throw InputError on the first problem found.
SurfaceTopology check_surface(const PolygonSoup& soup, const std::string& what);

/// check_surface plus: triangles only, no zero-area triangle, genus 0 and
/// closed or a disk, and for closed meshes outward orientation.
/// @throw InputError
SurfaceTopology validate_target(const PolygonSoup& soup);

/// check_surface plus: genus 0, closed or one boundary loop.
/// @throw InputError
SurfaceTopology validate_layout(const PolygonSoup& soup);

}  // namespace embed
