#pragma once
// The files of a quad mesh (libquad): OBJ, VTK, glTF and a render.
#include "io/atomic_output.hpp"

#include "embed/path_network.hpp"
#include "quad/quad_mesh.hpp"

#include <optional>
#include <string>
#include <vector>

namespace io {

/// quadmesh's files in `out`: quads.obj, quads.vtp, quads.glb, paths.vtp
/// (the layout edges of `network`) and, with an X display, quads.png (by
/// patch) and quads_quality.png (by scaled Jacobian), both upright (`up`,
/// or from the principal axes, see default_view) with the patch boundaries
/// drawn; without a display a notice says so. Returns whether the PNGs were
/// rendered.
bool write_quad_files(const AtomicOutputDir& out, const quad::QuadMeshResult& r, const std::vector<double>& jacobians,
                      const embed::PathNetwork& network, const std::optional<Eigen::Vector3d>& up = {});

}  // namespace io
