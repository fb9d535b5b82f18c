#pragma once
// embed-bench's suite: synthetic spheres with seeded landmarks and the
// shared data's models with their layouts (cases whose files are missing are
// left out).
#include "embed/problem.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace bench {

struct Case {
  std::string name;
  std::function<embed::Problem()> load;
};

/// A problem from files, as `embed` loads it (`quadmesh` with drop_valence_two).
embed::Problem from_files(const std::string& target, const std::string& layout, const std::string& landmarks,
                          bool fit, bool drop_valence_two = false);

/// Cube layout on an icosphere (20 frequency^2 faces) with seeded random landmarks; the
/// layout orientation is chosen as load_problem would.
embed::Problem sphere_cube(int frequency, std::uint64_t seed);

/// Every case, in the order the tables list them; `data` is the shared data
/// folder. `for_quads`: the layouts as `quadmesh` reads them (without their
/// valence-2 vertices).
std::vector<Case> suite(const std::string& data, bool for_quads = false);

/// Two models with one layout, for the map mode.
struct MapPair {
  std::string name;
  std::vector<std::string> files;  ///< all must exist, else the pair is skipped
  /// A and B, their layouts with the same faces (checked by crossparam's rules).
  std::function<std::pair<embed::Problem, embed::Problem>()> load;
  /// B is A deformed, vertex for vertex: the true map is known.
  bool same_vertices = false;
};

/// The map mode's pairs: synthetic shapes with their layout files; the
/// yang2020 cat/horse and rabbits with a layout made from A's landmarks as
/// make-layout makes it; a model and its deformed copy as make-collection
/// makes them (copy 1 of seed 1), with make-layout's layout of copy 0.
std::vector<MapPair> map_pairs(const std::string& data);

}  // namespace bench
