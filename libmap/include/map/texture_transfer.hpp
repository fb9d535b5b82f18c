#pragma once
// Texture transfer through a map: texture coordinates given on one model are
// carried to the other model's vertices, so a texture painted on A shows on B
// where the map puts it (the crossparam preview).
#include "map/surface_map.hpp"

#include <Eigen/Core>
#include <vector>

namespace map {

/// Per vertex of `mesh`: a planar projection along the shortest axis of its
/// bounding box, scaled so that the longest side spans [0, 1].
std::vector<Eigen::Vector2d> planar_texcoords(const embed::RefinableMesh& mesh);

/// Per vertex of the map's source: the texture coordinate at its image on
/// `target`, interpolated barycentrically from `target_uv` (one per vertex of
/// `target`). With `to_target` = b_to_a, this carries A's texture to B.
std::vector<Eigen::Vector2d> transfer_texcoords(const VertexMap& to_target, const embed::RefinableMesh& target,
                                                const std::vector<Eigen::Vector2d>& target_uv);

}  // namespace map
