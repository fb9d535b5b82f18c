#pragma once
// Patches of a complete embedding: the regions of the refined target
// between the paths, one per layout face.
#include "embed/embedding.hpp"

#include <string>
#include <vector>

namespace embed {

struct Patches {
  /// Per face of the refined target: the layout face whose patch contains
  /// it, or -1 (the region outside a disk layout, which holds the target boundary).
  std::vector<int> face_patch;
};

/// @pre embedding.is_complete()
Patches compute_patches(const Embedding& embedding);

/// Checks that every patch is a topological disk bounded by exactly the
/// paths of its layout face's edges, that every face belongs to one region
/// and that patch count equals layout face count. Returns the problems
/// found (empty when all holds).
std::vector<std::string> check_patches(const Embedding& embedding, const Patches& patches);

/// For a complete embedding: whether its patches pass check_patches. Only a
/// disk layout can fail (the target boundary inside a layout face); closed
/// layouts are checked too, as a guard.
bool has_valid_patches(const Embedding& embedding);

}  // namespace embed
