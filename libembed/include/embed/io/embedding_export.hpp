#pragma once
// Turns an embedding into the plain arrays the writers take.
#include "embed/embedding.hpp"
#include "embed/io/export.hpp"
#include "embed/patches.hpp"

namespace embed::io {

/// The refined target; labels are patch ids when `patches` is given.
LabeledSurface refined_surface(const Embedding& embedding, const Patches* patches);

/// One polyline per embedded layout edge, id = layout edge index, over the
/// refined target's vertex positions (only vertices on paths are kept).
LabeledPolylines path_polylines(const Embedding& embedding);

}  // namespace embed::io
