#include "io/plots.hpp"

#include <vtkFreeTypeTools.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkStdString.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace io {

namespace {

using Color = std::array<unsigned char, 3>;
constexpr int kWidth = 900, kHeight = 540;
constexpr int kLeft = 90, kRight = 30, kTop = 50, kBottom = 60;

class Canvas {
public:
  Canvas() {
    image_->SetDimensions(kWidth, kHeight, 1);
    image_->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    std::fill_n(data(), kWidth * kHeight * 3, static_cast<unsigned char>(255));
  }
  // y grows upwards in VTK images; callers give y from the top.
  void pixel(int x, int y_top, const Color& c) {
    if (x < 0 || x >= kWidth || y_top < 0 || y_top >= kHeight) return;
    unsigned char* p = data() + 3 * ((kHeight - 1 - y_top) * kWidth + x);
    std::copy(c.begin(), c.end(), p);
  }
  void line(int x0, int y0, int x1, int y1, const Color& c, int width = 1) {
    const int steps = std::max(std::abs(x1 - x0), std::abs(y1 - y0)) + 1;
    for (int i = 0; i <= steps; ++i) {
      const int x = x0 + (x1 - x0) * i / steps, y = y0 + (y1 - y0) * i / steps;
      for (int dx = -(width / 2); dx <= width / 2; ++dx)
        for (int dy = -(width / 2); dy <= width / 2; ++dy) pixel(x + dx, y + dy, c);
    }
  }
  void disc(int x, int y_top, int radius, const Color& c) {
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx)
        if (dx * dx + dy * dy <= radius * radius) pixel(x + dx, y_top + dy, c);
  }
  /// Text with its left edge at x (or centred / right-aligned) and its top at y.
  void text(const std::string& s, int x, int y_top, int size, char align = 'l') {
    vtkNew<vtkTextProperty> prop;
    prop->SetFontSize(size);
    prop->SetColor(0.1, 0.1, 0.1);
    prop->SetBackgroundOpacity(0);
    vtkNew<vtkImageData> rendered;
    int dims[2] = {0, 0};
    if (!vtkFreeTypeTools::GetInstance()->RenderString(prop, vtkStdString(s), 96, rendered, dims)) return;
    int extent[6];
    rendered->GetExtent(extent);
    const int w = extent[1] - extent[0] + 1, h = extent[3] - extent[2] + 1;
    if (align == 'c') x -= dims[0] / 2;
    if (align == 'r') x -= dims[0];
    const auto* src = static_cast<const unsigned char*>(rendered->GetScalarPointer());
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const unsigned char* p = src + 4 * (j * w + i);
        const double a = p[3] / 255.0;
        if (a <= 0) continue;
        const int px = x + i, py = y_top + (dims[1] - 1 - j);
        if (px < 0 || px >= kWidth || py < 0 || py >= kHeight) continue;
        unsigned char* q = data() + 3 * ((kHeight - 1 - py) * kWidth + px);
        for (int k = 0; k < 3; ++k) q[k] = static_cast<unsigned char>(a * p[k] + (1 - a) * q[k]);
      }
  }
  void save(const std::string& path) {
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(image_);
    writer->Write();
    if (writer->GetErrorCode() != 0) throw std::runtime_error(path + ": cannot write PNG");
  }

private:
  unsigned char* data() { return static_cast<unsigned char*>(image_->GetScalarPointer()); }
  vtkNew<vtkImageData> image_;
};

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

const Color kPalette[] = {{200, 40, 40}, {40, 90, 200}, {30, 150, 60}, {220, 140, 20}, {130, 60, 170}, {20, 160, 170}};

/// The y range of every finite value, padded by 5%; a flat range widened.
std::pair<double, double> y_range(const std::vector<std::vector<std::pair<double, double>>>& series) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& points : series)
    for (const auto& [x, y] : points)
      if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (hi - lo < 1e-9 * std::max(1.0, std::abs(hi))) lo -= 0.5, hi += 0.5;
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

/// Axes, grid, tick labels, titles; maps data to pixels.
class Frame {
public:
  Frame(Canvas& canvas, double x_lo, double x_hi, double y_lo, double y_hi, const std::string& title,
        const std::string& x_label, const std::string& y_label)
      : canvas_(canvas), x_lo_(x_lo), x_hi_(x_hi), y_lo_(y_lo), y_hi_(y_hi) {
    const Color axis = {60, 60, 60}, grid = {225, 225, 225};
    for (int k = 0; k <= 5; ++k) {
      const double v = y_lo + (y_hi - y_lo) * k / 5, t = x_lo + (x_hi - x_lo) * k / 5;
      canvas.line(kLeft, Y(v), kLeft + kPlotW, Y(v), grid);
      canvas.line(X(t), kTop, X(t), kTop + kPlotH, grid);
      canvas.text(format(v), kLeft - 8, Y(v) - 8, 12, 'r');
      canvas.text(format(t), X(t), kTop + kPlotH + 6, 12, 'c');
    }
    canvas.line(kLeft, kTop, kLeft, kTop + kPlotH, axis);
    canvas.line(kLeft, kTop + kPlotH, kLeft + kPlotW, kTop + kPlotH, axis);
    canvas.text(x_label, kLeft + kPlotW / 2, kHeight - 28, 13, 'c');
    canvas.text(y_label, 8, kTop - 30, 13);
    canvas.text(title, kLeft + kPlotW / 2, 12, 15, 'c');
  }
  int X(double t) const {
    return kLeft + static_cast<int>(std::lround(kPlotW * std::clamp((t - x_lo_) / (x_hi_ - x_lo_), 0.0, 1.0)));
  }
  int Y(double v) const {
    return kTop + static_cast<int>(std::lround(kPlotH * (y_hi_ - std::clamp(v, y_lo_, y_hi_)) / (y_hi_ - y_lo_)));
  }
  void legend(size_t k, const std::string& name, const Color& c) {
    const int ly = kTop + 14 + 20 * static_cast<int>(k);
    canvas_.line(kLeft + kPlotW - 200, ly, kLeft + kPlotW - 170, ly, c, 2);
    canvas_.text(name, kLeft + kPlotW - 162, ly - 8, 12);
  }
  static constexpr int kPlotW = kWidth - kLeft - kRight, kPlotH = kHeight - kTop - kBottom;

private:
  Canvas& canvas_;
  double x_lo_, x_hi_, y_lo_, y_hi_;
};

}  // namespace

void write_step_plot(const std::string& path, const StepPlot& plot) {
  Canvas canvas;
  std::vector<std::vector<std::pair<double, double>>> all;
  for (const auto& series : plot.series) all.push_back(series.points);
  const auto [lo, hi] = y_range(all);
  const double x_max = std::max(plot.x_max, 1e-3);
  Frame frame(canvas, 0, x_max, lo, hi, plot.title, plot.x_label, plot.y_label);
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const Color& c = kPalette[k % 6];
    bool have = false;
    int px = 0, py = 0;
    for (const auto& [x, y] : plot.series[k].points) {
      if (!std::isfinite(y)) continue;
      const int sx = frame.X(x), sy = frame.Y(y);
      if (have) {
        canvas.line(px, py, sx, py, c, 2);
        canvas.line(sx, py, sx, sy, c, 2);
      }
      have = true;
      px = sx;
      py = sy;
    }
    if (have) canvas.line(px, py, frame.X(x_max), py, c, 2);
    frame.legend(k, plot.series[k].name, c);
  }
  canvas.save(path);
}

void write_line_plot(const std::string& path, const LinePlot& plot) {
  Canvas canvas;
  std::vector<std::vector<std::pair<double, double>>> all;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (const auto& series : plot.series) {
    all.push_back(series.points);
    for (const auto& [x, y] : series.points)
      if (std::isfinite(x) && std::isfinite(y)) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
  }
  if (!(x_lo <= x_hi)) x_lo = 0, x_hi = 1;
  if (x_hi - x_lo < 1e-12) x_hi = x_lo + 1;
  const auto [lo, hi] = y_range(all);
  Frame frame(canvas, x_lo, x_hi, lo, hi, plot.title, plot.x_label, plot.y_label);
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const Color& c = kPalette[k % 6];
    bool have = false;
    int px = 0, py = 0;
    for (const auto& [x, y] : plot.series[k].points) {
      if (!std::isfinite(x) || !std::isfinite(y)) {
        have = false;
        continue;
      }
      const int sx = frame.X(x), sy = frame.Y(y);
      if (have) canvas.line(px, py, sx, sy, c, 2);
      // Series often coincide (several orders find the same paths); markers
      // of different sizes keep each one visible.
      const int r = 2 + static_cast<int>(plot.series.size() - 1 - k);
      for (int dx = -r; dx <= r; ++dx)
        for (int dy = -r; dy <= r; ++dy)
          if (std::abs(dx) == r || std::abs(dy) == r) canvas.pixel(sx + dx, sy + dy, c);
      have = true;
      px = sx;
      py = sy;
    }
    frame.legend(k, plot.series[k].name, c);
  }
  canvas.save(path);
}

void write_column_plot(const std::string& path, const ColumnPlot& plot) {
  Canvas canvas;
  std::vector<std::vector<std::pair<double, double>>> all;
  for (const auto& series : plot.series) {
    all.emplace_back();
    for (double y : series.values) all.back().push_back({0.0, y});
  }
  const auto [lo, hi] = y_range(all);
  // The legend gets its own margin on the right: columns fill the plot.
  const int legend_w = 200;
  const int plot_w = kWidth - kLeft - kRight - legend_w, plot_h = kHeight - kTop - kBottom;
  const int n = std::max<int>(1, static_cast<int>(plot.categories.size()));
  auto X = [&](int i) { return kLeft + static_cast<int>(std::lround(plot_w * (i + 0.5) / n)); };
  auto Y = [&](double v) { return kTop + static_cast<int>(std::lround(plot_h * (hi - std::clamp(v, lo, hi)) / (hi - lo))); };

  const Color axis = {60, 60, 60}, grid = {225, 225, 225};
  // Fig. 10's colours: greedy orders warm, branch-and-bound blue, its lower bound light blue.
  const Color palette[] = {{230, 190, 30}, {235, 120, 20}, {200, 30, 30}, {120, 120, 120}, {30, 80, 200}, {120, 180, 240}};
  for (int k = 0; k <= 5; ++k) {
    const double v = lo + (hi - lo) * k / 5;
    canvas.line(kLeft, Y(v), kLeft + plot_w, Y(v), grid);
    canvas.text(format(v), kLeft - 8, Y(v) - 8, 12, 'r');
  }
  // Label every column while they fit, else every k-th by its number.
  const int label_every = std::max(1, n / 25);
  for (int i = 0; i < static_cast<int>(plot.categories.size()); ++i) {
    canvas.line(X(i), kTop, X(i), kTop + plot_h, grid);
    if (i % label_every) continue;
    const std::string label = n <= 12 ? plot.categories[i] : std::to_string(i + 1);
    canvas.text(label, X(i), kTop + plot_h + 6 + (n <= 12 ? 0 : 14 * ((i / label_every) % 2)), 11, 'c');
  }
  canvas.line(kLeft, kTop, kLeft, kTop + plot_h, axis);
  canvas.line(kLeft, kTop + plot_h, kLeft + plot_w, kTop + plot_h, axis);
  canvas.text(n <= 12 ? "model" : "model (number in summary order)", kLeft + plot_w / 2, kHeight - 24, 13, 'c');
  canvas.text(plot.y_label, 8, kTop - 30, 13);
  canvas.text(plot.title, kWidth / 2, 12, 15, 'c');
  const int half_column = std::max(3, plot_w / n / 3);
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const Color& c = palette[k % 6];
    const auto& series = plot.series[k];
    for (size_t i = 0; i < series.values.size() && i < plot.categories.size(); ++i) {
      const double y = series.values[i];
      if (!std::isfinite(y)) continue;
      if (series.dash) canvas.line(X(static_cast<int>(i)) - half_column, Y(y), X(static_cast<int>(i)) + half_column, Y(y), c, 3);
      else canvas.disc(X(static_cast<int>(i)), Y(y), 4, c);
    }
    const int ly = kTop + 14 + 20 * static_cast<int>(k), lx = kLeft + plot_w + 16;
    if (series.dash) canvas.line(lx, ly, lx + 20, ly, c, 3);
    else canvas.disc(lx + 10, ly, 4, c);
    canvas.text(series.name, lx + 28, ly - 8, 12);
  }
  canvas.save(path);
}

void write_bounds_plot(const std::string& path, const std::vector<BoundSample>& samples, double end_time_s,
                       const std::string& title) {
  StepPlot plot;
  plot.title = title;
  plot.x_label = "time [s]";
  plot.y_label = "total path length";
  plot.x_max = end_time_s;
  StepSeries upper{"upper bound", {}}, lower{"lower bound", {}};
  for (const auto& s : samples) {
    upper.points.push_back({s.time_s, s.upper_bound});
    lower.points.push_back({s.time_s, s.lower_bound > 0 ? s.lower_bound : std::nan("")});
  }
  plot.series = {upper, lower};
  write_step_plot(path, plot);
}

}  // namespace io
