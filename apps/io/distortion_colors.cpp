#include "io/distortion_colors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace io {

namespace {

void check_scale(const DistortionColorScale& scale) {
  if (!(std::isfinite(scale.max_ratio) && scale.max_ratio > 1.0)) {
    throw std::invalid_argument("distortion colours: max_ratio " + std::to_string(scale.max_ratio) +
                                " (need a finite number above 1)");
  }
}

std::string format_ratio(double r) {
  std::ostringstream s;
  s << r;
  return s.str();
}

}  // namespace

double distortion_ramp_position(double ratio, const DistortionColorScale& scale) {
  check_scale(scale);
  if (std::isnan(ratio)) return 1.0;
  if (!(ratio > 1.0)) return 0.0;
  return std::min(1.0, std::log(ratio) / std::log(scale.max_ratio));
}

std::array<float, 3> distortion_ramp_color(double t) {
  // ColorBrewer's YlOrRd: brightness falls as distortion rises, so the
  // ramp reads in grey too, and none of it is near magenta.
  static constexpr std::array<std::array<float, 3>, 5> stops = {{{1.000f, 1.000f, 0.800f},
                                                                 {0.996f, 0.851f, 0.463f},
                                                                 {0.992f, 0.553f, 0.235f},
                                                                 {0.890f, 0.102f, 0.110f},
                                                                 {0.502f, 0.000f, 0.149f}}};
  const double x = std::clamp(std::isnan(t) ? 1.0 : t, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), stops.size() - 2);
  const float f = static_cast<float>(x - static_cast<double>(i));
  std::array<float, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = (1.0f - f) * stops[i][k] + f * stops[i + 1][k];
  return c;
}

std::vector<std::array<float, 3>> distortion_colors(const std::vector<double>& conformal_ratio,
                                                    const std::vector<char>& flipped,
                                                    const DistortionColorScale& scale) {
  check_scale(scale);
  if (conformal_ratio.size() != flipped.size()) {
    throw std::invalid_argument("distortion colours: " + std::to_string(conformal_ratio.size()) +
                                " conformal ratios but " + std::to_string(flipped.size()) +
                                " flipped flags (need one each per triangle)");
  }
  std::vector<std::array<float, 3>> colors;
  colors.reserve(conformal_ratio.size());
  for (std::size_t f = 0; f < conformal_ratio.size(); ++f)
    colors.push_back(flipped[f] ? scale.flipped_color
                                : distortion_ramp_color(distortion_ramp_position(conformal_ratio[f], scale)));
  return colors;
}

ColorBar distortion_color_bar(const DistortionColorScale& scale) {
  check_scale(scale);
  ColorBar bar;
  constexpr int steps = 64;
  for (int i = 0; i < steps; ++i) bar.ramp.push_back(distortion_ramp_color((i + 0.5) / steps));
  // 1-2-3-5 per decade keeps the labels roughly evenly spaced on a log axis.
  const double log_max = std::log(scale.max_ratio);
  for (double decade = 1.0; decade < scale.max_ratio; decade *= 10.0) {
    for (double m : {1.0, 2.0, 3.0, 5.0}) {
      const double r = m * decade;
      // Not crowding the last label.
      if (r >= scale.max_ratio || std::log(scale.max_ratio / r) < 0.15 * log_max) continue;
      bar.ticks.push_back({std::log(r) / log_max, format_ratio(r)});
    }
  }
  bar.ticks.push_back({1.0, format_ratio(scale.max_ratio) + "+"});
  bar.caption = "conformal ratio s1/s2 per triangle, log scale (1 = conformal)";
  bar.swatches.push_back({scale.flipped_color, "flipped (" + scale.flipped_name + ")"});
  return bar;
}

}  // namespace io
