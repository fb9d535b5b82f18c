#pragma once
// embed-bench's suite: synthetic spheres with seeded landmarks and the
// shared data's models with their layouts (cases whose files are missing are
// left out).
#include "embed/problem.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace bench {

struct Case {
  std::string name;
  std::function<embed::Problem()> load;
};

/// A problem from files, as `embed` loads it.
embed::Problem from_files(const std::string& target, const std::string& layout, const std::string& landmarks,
                          bool fit);

/// Cube layout on an icosphere (20 frequency^2 faces) with seeded random landmarks; the
/// layout orientation is chosen as load_problem would.
embed::Problem sphere_cube(int frequency, std::uint64_t seed);

/// Every case, in the order the tables list them; `data` is the shared data folder.
std::vector<Case> suite(const std::string& data);

}  // namespace bench
