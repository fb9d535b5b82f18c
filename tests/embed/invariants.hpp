#pragma once
// Checks of an embedding that do not trust the code under test: they use
// only the refined mesh's face list, vertex positions, the paths and the
// layout's rotation system.
#include "embed/embedding.hpp"
#include "embed/path_network.hpp"

#include <string>
#include <vector>

namespace embed::testing {

/// Problems with paths (endpoints, chains of mesh edges, shared vertices)
/// and cyclic orders at landmarks. Empty when all invariants hold.
std::vector<std::string> check_paths(const PathNetwork& network);
inline std::vector<std::string> check_paths(const Embedding& embedding) {
  return check_paths(make_path_network(embedding));
}

/// Sum of the Euclidean lengths of all path segments.
double recomputed_cost(const PathNetwork& network);
inline double recomputed_cost(const Embedding& embedding) { return recomputed_cost(make_path_network(embedding)); }

/// Face regions separated by path edges: their count and Euler characteristics.
struct Regions {
  int count = 0;
  std::vector<int> euler;  ///< per region
};
Regions face_regions(const PathNetwork& network);
inline Regions face_regions(const Embedding& embedding) { return face_regions(make_path_network(embedding)); }

/// Whether the faces next to both landmarks of unembedded l_e, inside the
/// sectors its path would have to use, lie in one region between the paths
/// (flood fill over faces). If not, l_e is blocked whatever the path search says.
bool sectors_share_region(const Embedding& embedding, int l_e);

}  // namespace embed::testing
