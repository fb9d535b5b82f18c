#pragma once
// Turns a path network (an embedding's result, possibly smoothed) into the
// plain arrays the writers take.
#include "embed/io/export.hpp"
#include "embed/path_network.hpp"

namespace embed::io {

/// The refined target, labelled by patch (-1 outside every patch, and
/// everywhere while the network is incomplete).
LabeledSurface refined_surface(const PathNetwork& network);

/// One polyline per embedded layout edge, id = layout edge index, over the
/// refined target's vertex positions (only vertices on paths are kept).
LabeledPolylines path_polylines(const PathNetwork& network);

}  // namespace embed::io
