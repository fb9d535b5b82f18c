#pragma once
// Turns a path network (an embedding's result, possibly smoothed) into the
// plain arrays the writers take.
#include "io/surfaces.hpp"
#include "embed/path_network.hpp"

namespace io {

/// The refined target, labelled by patch (-1 outside every patch, and
/// everywhere while the network is incomplete).
LabeledSurface refined_surface(const embed::PathNetwork& network);

/// One polyline per embedded layout edge, id = layout edge index, over the
/// refined target's vertex positions (only vertices on paths are kept).
LabeledPolylines path_polylines(const embed::PathNetwork& network);

}  // namespace io
