#pragma once
// A text file that stores an embedding so it can be loaded back exactly
// (same refined mesh, same paths). Format: docs/FILE_FORMATS.md.
#include "embed/embedding.hpp"

#include <iosfwd>
#include <string>

namespace embed {

void write_embedding(std::ostream& out, const Embedding& embedding);
void write_embedding(const std::string& path, const Embedding& embedding);

/// Replays the stored refinement and paths on a fresh embedding of the same
/// layout and target (the target as read from its file, unrefined).
/// @throw InputError when the file does not fit the layout or target, or a
///        stored path is not a valid insertion.
Embedding read_embedding(const std::string& path, const LayoutMesh& layout, const RefinableMesh& target);

}  // namespace embed
