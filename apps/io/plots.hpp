#pragma once
// PNG plots: step plots of bounds over time (the paper's Fig. 7) and
// ablation curves (Fig. 12), per-model costs of a collection (Fig. 10), line
// plots of cost against landmark travel (Fig. 13). Drawn into an image
// without a render window, so no X server is
// needed.
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace io {

/// A step function: each y holds from its x until the next point's x, the
/// last one until the right end of the plot. Non-finite y values are skipped.
struct StepSeries {
  std::string name;
  std::vector<std::pair<double, double>> points;
};

struct StepPlot {
  std::string title, x_label, y_label;
  double x_max = 1;
  std::vector<StepSeries> series;  ///< drawn in distinct colours, with a legend
};

/// @throw std::runtime_error when the file cannot be written
void write_step_plot(const std::string& path, const StepPlot& plot);

/// One value per category, drawn as dots (or short dashes) in one colour.
struct ColumnSeries {
  std::string name;
  std::vector<double> values;  ///< per category; non-finite values are skipped
  bool dash = false;           ///< a horizontal dash instead of a dot (e.g. a lower bound)
};

/// Categories side by side on the x axis, each a column of the series'
/// values (the paper's Fig. 10: one column per model, one dot per method).
struct ColumnPlot {
  std::string title, y_label;
  std::vector<std::string> categories;
  std::vector<ColumnSeries> series;
};

/// @throw std::runtime_error when the file cannot be written
void write_column_plot(const std::string& path, const ColumnPlot& plot);

/// A polyline through its points with a marker at each; non-finite y values
/// break the line.
struct LineSeries {
  std::string name;
  std::vector<std::pair<double, double>> points;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<LineSeries> series;  ///< distinct colours, with a legend; x range fitted to the points
};

/// @throw std::runtime_error when the file cannot be written
void write_line_plot(const std::string& path, const LinePlot& plot);

struct BoundSample {
  double time_s;
  double upper_bound;  ///< infinity while no solution is known
  double lower_bound;
};

/// Upper and lower bound over [0, end_time_s].
void write_bounds_plot(const std::string& path, const std::vector<BoundSample>& samples, double end_time_s,
                       const std::string& title);

}  // namespace io
