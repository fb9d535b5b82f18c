#pragma once
// Maps between two models (libmap) as the writers' plain arrays, and the
// pictures of a map: the distortion heat map and the texture-transfer preview.
#include "io/atomic_output.hpp"
#include "io/distortion_image.hpp"
#include "io/surfaces.hpp"

#include "map/surface_map.hpp"

#include <optional>
#include <string>

namespace io {

/// `mesh`'s surface with `connectivity`'s faces: connectivity's vertices
/// placed where `to_mesh` maps them.
LabeledSurface remeshed_surface(const embed::RefinableMesh& mesh, const embed::RefinableMesh& connectivity,
                                const map::VertexMap& to_mesh);

/// `mesh`'s vertices and triangles.
PolygonSurface polygon_surface(const embed::RefinableMesh& mesh);

/// `mesh` with the distortion per triangle as cell data (area_ratio,
/// conformal_ratio, symmetric_dirichlet, flipped).
PolygonSurface distortion_surface(const embed::RefinableMesh& mesh, const map::Distortion& d);

/// distortion.png in `out` (render_distortion_png, `options` naming the
/// models) when an X display is available; without one a notice says so.
/// Returns whether the PNG was rendered.
bool write_distortion_image(const AtomicOutputDir& out, const embed::RefinableMesh& a, const embed::RefinableMesh& b,
                            const map::CrossParameterization& m, const DistortionImageOptions& options);

/// The texture-transfer preview in `out`: a_textured.glb (a checkerboard
/// projected onto A), b_textured.glb (carried to B by the map) and, with an
/// X display, preview.png with both side by side, each upright and titled
/// ("A: " + name_a, "B: " + name_b), A with `up` up (unset: default_view's
/// guess) and B seen from the side A is (matched_view through the map); without one a notice says so. Returns whether the PNG
/// was rendered.
bool write_texture_preview(const AtomicOutputDir& out, const embed::RefinableMesh& a, const embed::RefinableMesh& b,
                           const map::CrossParameterization& m, const std::string& name_a, const std::string& name_b,
                           const std::optional<Eigen::Vector3d>& up = {});

}  // namespace io
