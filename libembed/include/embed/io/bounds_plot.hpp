#pragma once
// A PNG line plot of the global upper and lower bounds over time (the
// paper's Fig. 7). Drawn into an image without a render window, so it needs
// no X server.
#include <string>
#include <vector>

namespace embed::io {

struct BoundSample {
  double time_s;
  double upper_bound;  ///< infinity while no solution is known
  double lower_bound;
};

/// Writes a plot of both bounds as step functions over [0, end_time_s].
/// @throw std::runtime_error when the file cannot be written
void write_bounds_plot(const std::string& path, const std::vector<BoundSample>& samples, double end_time_s,
                       const std::string& title);

}  // namespace embed::io
