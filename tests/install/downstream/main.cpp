// One call into each installed library: an embedding (embed), its smoothing
// (quad, on the Tutte map) and the compatibility check of maps (map).
#include "embed/greedy.hpp"
#include "embed/layout.hpp"
#include "embed/path_network.hpp"
#include "embed/shapes.hpp"
#include "map/surface_map.hpp"
#include "quad/smoothing.hpp"

#include <iostream>

int main() {
  const embed::RefinableMesh target(embed::shapes::icosphere(4));
  const embed::LayoutMesh layout = embed::make_layout_mesh(embed::shapes::tetrahedron_layout());
  embed::Embedding embedding(layout, target, {0, 40, 80, 120});
  const embed::GreedyResult embedded = embed::embed_greedy(embedding);
  if (!embedded.complete) {
    std::cerr << "downstream: no complete embedding\n";
    return 1;
  }
  embed::PathNetwork network = embed::make_path_network(embedding);
  const quad::SmoothingResult smoothed = quad::smooth_paths(network);
  const auto problems = map::check_compatible(network, network);
  std::cout << "downstream: cost " << embedded.cost << ", smoothed " << smoothed.length_after << ", "
            << problems.size() << " map problems\n";
  return problems.empty() && smoothed.length_after > 0 ? 0 : 1;
}
