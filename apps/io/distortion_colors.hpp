#pragma once
// The heat-map colours of a map's distortion per triangle (distortion.png):
// the conformal ratio s1/s2 on a log scale, flipped triangles apart, and the
// colour bar that explains both. No VTK: testable without a display.
#include "io/render.hpp"

#include <array>
#include <string>
#include <vector>

namespace io {

/// A log scale from 1 (conformal) to `max_ratio` (and above, all one colour).
struct DistortionColorScale {
  /// Ratios at and above it share the ramp's last colour; above 1. A log
  /// scale because ratios multiply: 2 is as far from 1 as 4 is from 2.
  double max_ratio = 10.0;
  /// Outside the ramp (which runs pale yellow, orange, red, dark red), so a
  /// flipped triangle is never read as merely distorted.
  std::array<float, 3> flipped_color{1.0f, 0.0f, 1.0f};
  std::string flipped_name = "magenta";
};

/// Where `ratio` sits on the ramp: log(ratio) / log(max_ratio) in [0, 1];
/// below 1 (not a conformal ratio, but rounding) counts as 1, NaN and
/// infinity as the top.
double distortion_ramp_position(double ratio, const DistortionColorScale& scale);

/// The ramp's colour at position t in [0, 1] (clamped).
std::array<float, 3> distortion_ramp_color(double t);

/// One colour per triangle: flipped_color where `flipped`, else the ramp's
/// colour of its conformal ratio.
/// @throw std::invalid_argument when the two lists differ in length or
/// max_ratio is not a finite number above 1.
std::vector<std::array<float, 3>> distortion_colors(const std::vector<double>& conformal_ratio,
                                                    const std::vector<char>& flipped,
                                                    const DistortionColorScale& scale = {});

/// The key to distortion_colors: the ramp with ticks at 1, 2, 3, 5, 10, 20,
/// ... up to max_ratio (the last labelled "max_ratio+"), a caption naming the
/// measure and the log scale, and a swatch for flipped triangles.
ColorBar distortion_color_bar(const DistortionColorScale& scale = {});

}  // namespace io
