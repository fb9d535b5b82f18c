#pragma once
// Turns a path network (an embedding's result, possibly smoothed) into the
// plain arrays the writers take.
#include "io/atomic_output.hpp"
#include "io/surfaces.hpp"
#include "embed/path_network.hpp"

#include <string>

namespace io {

/// The refined target, labelled by patch (-1 outside every patch, and
/// everywhere while the network is incomplete).
LabeledSurface refined_surface(const embed::PathNetwork& network);

/// One polyline per embedded layout edge, id = layout edge index, over the
/// refined target's vertex positions (only vertices on paths are kept).
LabeledPolylines path_polylines(const embed::PathNetwork& network);

/// `name` (e.g. paths.png): the refined target coloured by patch with the
/// paths drawn over it, upright (io::default_view). False,
/// after a notice, without an X display.
bool write_embedding_png(const AtomicOutputDir& out, const std::string& name, const embed::PathNetwork& network);

}  // namespace io
