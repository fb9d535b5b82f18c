// The distortion heat map (io/distortion_colors.hpp, io/distortion_image.hpp),
// the side-by-side renderer's colour bar and views, matched_view, and the
// texture preview's checkerboard scale. Tests tagged [render] need an X
// display for their main part and skip it without one; tests/io/CMakeLists.txt
// also runs them under xvfb-run.
#include "io/distortion_colors.hpp"
#include "io/distortion_image.hpp"
#include "io/map_export.hpp"
#include "io/render.hpp"

#include "embed/shapes.hpp"
#include "map/surface_map.hpp"
#include "png_image.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>


#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using embed::testing::TempDir;

namespace {

using embed::testing::Image;
using embed::testing::read_png;
using embed::testing::Rgb;

Rgb to_rgb(const std::array<float, 3>& c) {
  return {static_cast<int>(std::lround(c[0] * 255)), static_cast<int>(std::lround(c[1] * 255)),
          static_cast<int>(std::lround(c[2] * 255))};
}

bool near(const Rgb& a, const Rgb& b, int tolerance) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(a[k] - b[k]) > tolerance) return false;
  return true;
}

bool is_background(const Rgb& p) { return near(p, {255, 255, 255}, 2); }

/// Distance of two colours after each is divided by its brightest channel:
/// diffuse shading scales all three channels alike, so this compares the
/// colour a triangle was given, not how brightly it is lit.
double chroma_distance(const Rgb& p, const std::array<float, 3>& c) {
  const double m = std::max({p[0], p[1], p[2]}), mc = std::max({c[0], c[1], c[2]});
  double d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(p[k] / m - c[k] / mc));
  return d;
}

/// Pixels of the models (not background, not too dark to tell their colour)
/// in the columns [x0, x1) above the colour bar, and how many of them are
/// within `tolerance` of `color` by chroma_distance.
struct Census {
  int model = 0, matching = 0;
};
Census census(const Image& image, int x0, int x1, int y1, const std::array<float, 3>& color, double tolerance) {
  Census c;
  for (int y = 0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const Rgb p = image.at(x, y);
      if (is_background(p) || std::max({p[0], p[1], p[2]}) < 60) continue;
      // The titles are dark grey: not a model colour.
      if (std::abs(p[0] - p[1]) < 8 && std::abs(p[1] - p[2]) < 8 && p[0] < 120) continue;
      ++c.model;
      c.matching += chroma_distance(p, color) < tolerance;
    }
  return c;
}

/// Vertex v of a mesh to vertex v of `mesh` (same vertex count): a corner
/// of a face of `mesh` around it.
map::VertexMap identity_map(const embed::RefinableMesh& mesh) {
  map::VertexMap m;
  m.image.resize(static_cast<std::size_t>(mesh.num_vertices()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto fv = mesh.face_vertices(f);
    for (int k = 0; k < 3; ++k) m.image[fv[k]] = {f, Eigen::Vector3d::Unit(k)};
  }
  return m;
}

embed::PolygonSoup transformed(embed::PolygonSoup soup, const Eigen::Matrix3d& t) {
  for (auto& p : soup.points) p = t * p;
  return soup;
}

/// A sphere and a copy under `t`, mapped vertex to vertex; the distortion
/// both ways measured as libmap does.
struct SpherePair {
  embed::RefinableMesh a, b;
  map::CrossParameterization m;
};
SpherePair sphere_pair(const Eigen::Matrix3d& t) {
  const embed::PolygonSoup sphere = embed::shapes::icosphere(8);
  embed::PolygonSoup copy = transformed(sphere, t);
  // A mirror image with its faces turned back outwards: a proper surface,
  // so a map onto it turns every triangle over.
  if (t.determinant() < 0) copy = embed::reversed(copy);
  SpherePair p{embed::RefinableMesh(sphere), embed::RefinableMesh(copy), {}};
  // Images are points on the target, in its faces.
  p.m.a_to_b = identity_map(p.b);
  p.m.b_to_a = identity_map(p.a);
  p.m.distortion_a_to_b = map::measure_distortion(p.a, p.m.a_to_b, p.b);
  p.m.distortion_b_to_a = map::measure_distortion(p.b, p.m.b_to_a, p.a);
  return p;
}

constexpr int kWidth = 800, kHeight = 450;
// The colour bar's strip: a tenth of the height, at least 70 pixels.
constexpr int kStripTop = kHeight - 70;

io::DistortionImageResult render(const std::string& path, const SpherePair& p) {
  io::DistortionImageOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.name_a = "a.obj";
  options.name_b = "b.obj";
  return io::render_distortion_png(path, p.a, p.m.distortion_a_to_b, p.b, p.m.distortion_b_to_a, p.m.a_to_b,
                                   options);
}

const std::array<float, 3> kConformal = io::distortion_ramp_color(0.0);
const std::array<float, 3> kMagenta = io::DistortionColorScale{}.flipped_color;

}  // namespace

// ---------------------------------------------------------------------------
// The colour scale

TEST_CASE("distortion colours: a log scale from 1 to max_ratio, flipped apart", "[io]") {
  const io::DistortionColorScale scale;  // 1 .. 10
  CHECK(io::distortion_ramp_position(1.0, scale) == 0.0);
  CHECK(io::distortion_ramp_position(0.999, scale) == 0.0);
  CHECK(io::distortion_ramp_position(std::sqrt(10.0), scale) == Approx(0.5));
  CHECK(io::distortion_ramp_position(10.0, scale) == 1.0);
  CHECK(io::distortion_ramp_position(1e6, scale) == 1.0);
  CHECK(io::distortion_ramp_position(std::numeric_limits<double>::infinity(), scale) == 1.0);
  CHECK(io::distortion_ramp_position(std::numeric_limits<double>::quiet_NaN(), scale) == 1.0);
  io::DistortionColorScale wide;
  wide.max_ratio = 100;
  CHECK(io::distortion_ramp_position(10.0, wide) == Approx(0.5));

  // Darker as distortion rises (the ramp reads in grey too), and never magenta.
  double last = 4.0;
  for (int i = 0; i <= 20; ++i) {
    const auto c = io::distortion_ramp_color(i / 20.0);
    const double brightness = c[0] + c[1] + c[2];
    CHECK(brightness < last);
    last = brightness;
    CHECK(chroma_distance(to_rgb(c), kMagenta) > 0.5);
  }
  const auto colors = io::distortion_colors({1.0, 1.0, 50.0, 2.0}, {0, 1, 0, 0});
  REQUIRE(colors.size() == 4);
  CHECK(colors[0] == kConformal);
  CHECK(colors[1] == kMagenta);
  CHECK(colors[2] == io::distortion_ramp_color(1.0));
  CHECK(colors[3] == io::distortion_ramp_color(std::log(2.0) / std::log(10.0)));
}

TEST_CASE("distortion colours: bad input is refused with a clear message", "[io]") {
  CHECK_THROWS_WITH(io::distortion_colors({1.0, 2.0}, {0}),
                    Catch::Contains("2 conformal ratios but 1 flipped flags"));
  for (double bad : {1.0, 0.5, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    io::DistortionColorScale scale;
    scale.max_ratio = bad;
    CHECK_THROWS_WITH(io::distortion_colors({1.0}, {0}, scale), Catch::Contains("need a finite number above 1"));
  }
}

TEST_CASE("distortion colour bar: ticks 1 2 3 5 10+, a caption naming the log scale, a flipped swatch", "[io]") {
  const io::ColorBar bar = io::distortion_color_bar();
  std::vector<std::string> labels;
  for (const auto& [at, label] : bar.ticks) labels.push_back(label);
  CHECK(labels == std::vector<std::string>{"1", "2", "3", "5", "10+"});
  CHECK(bar.ticks.front().first == 0.0);
  CHECK(bar.ticks[2].first == Approx(std::log(3.0) / std::log(10.0)));
  CHECK(bar.ticks.back().first == 1.0);
  CHECK_THAT(bar.caption, Catch::Contains("s1/s2") && Catch::Contains("log scale"));
  REQUIRE(bar.swatches.size() == 1);
  CHECK(bar.swatches[0].first == kMagenta);
  CHECK_THAT(bar.swatches[0].second, Catch::Contains("flipped"));
  CHECK(near(to_rgb(bar.ramp.front()), to_rgb(kConformal), 3));
  CHECK(near(to_rgb(bar.ramp.back()), to_rgb(io::distortion_ramp_color(1.0)), 3));

  io::DistortionColorScale scale;
  scale.max_ratio = 100;
  labels.clear();
  for (const auto& [at, label] : io::distortion_color_bar(scale).ticks) labels.push_back(label);
  CHECK(labels == std::vector<std::string>{"1", "2", "3", "5", "10", "20", "30", "50", "100+"});
}

// ---------------------------------------------------------------------------
// matched_view

TEST_CASE("matched_view: a rotated copy is seen as the original is", "[io]") {
  const embed::PolygonSoup sphere = embed::shapes::icosphere(4);
  std::vector<Eigen::Vector3d> a;
  // Not a sphere: a rotation of a round shape would be ambiguous.
  for (const auto& p : sphere.points) a.push_back(p.cwiseProduct(Eigen::Vector3d(3.0, 1.5, 0.5)));
  const Eigen::Matrix3d r = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> b;
  for (const auto& p : a) b.push_back(2.0 * (r * p) + Eigen::Vector3d(5, -3, 1));
  const io::View view_a = io::default_view(a);
  const io::View view_b = io::matched_view(b, a, view_a);
  CHECK((view_b.direction - r * view_a.direction).norm() < 1e-9);
  CHECK((view_b.up - r * view_a.up).norm() < 1e-9);
  // A mirror image is met by a rotation, never a reflection: the proper
  // rotation nearest to x -> -x on a shape thinnest along z turns it half
  // way round y, diag(-1, 1, -1) (Kabsch, the smallest axis flipped).
  std::vector<Eigen::Vector3d> mirrored = a;
  for (auto& p : mirrored) p.x() = -p.x();
  const io::View view_m = io::matched_view(mirrored, a, view_a);
  const Eigen::Matrix3d half_turn_y = Eigen::Vector3d(-1, 1, -1).asDiagonal();
  CHECK((view_m.direction - half_turn_y * view_a.direction).norm() < 1e-9);
  CHECK((view_m.up - half_turn_y * view_a.up).norm() < 1e-9);

  CHECK_THROWS_WITH(io::matched_view(b, {a[0]}, view_a), Catch::Contains("need one each"));
  const io::View same = io::matched_view({a[0], a[1]}, {b[0], b[1]}, view_a);
  CHECK(same.direction == view_a.direction);
}

// ---------------------------------------------------------------------------
// render_side_by_side_png

TEST_CASE("render_side_by_side_png: bad panels and options are refused before a file is touched", "[render]") {
  TempDir dir;
  const std::string path = dir.file("bad.png");
  const std::string prefix = "render_side_by_side_png('" + path + "'): ";
  io::RenderLayer layer;
  layer.surface.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  layer.surface.polygons = {{0, 1, 2}};
  CHECK_THROWS_WITH(io::render_side_by_side_png(path, {}), Catch::StartsWith(prefix + "no panels"));
  io::RenderLayer bad = layer;
  bad.colors = {{0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}};
  CHECK_THROWS_WITH(io::render_side_by_side_png(path, {{layer}, {bad}}),
                    Catch::StartsWith(prefix + "panel 1: layer 0: 2 colours for 1 polygons"));
  io::RenderOptions options;
  options.views = {io::default_view(layer.surface.points)};
  CHECK_THROWS_WITH(io::render_side_by_side_png(path, {{layer}, {layer}}, options),
                    Catch::StartsWith(prefix + "1 views for 2 panels"));
  options.views = {{Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 1)}, io::default_view(layer.surface.points)};
  CHECK_THROWS_WITH(io::render_side_by_side_png(path, {{layer}, {layer}}, options),
                    Catch::StartsWith(prefix + "view 0") && Catch::Contains("orthogonal unit vectors"));
  options.views.clear();
  options.color_bar = io::ColorBar{};
  CHECK_THROWS_WITH(io::render_side_by_side_png(path, {{layer}}, options),
                    Catch::StartsWith(prefix + "colour bar without colours"));
  options.color_bar = io::distortion_color_bar();
  options.color_bar->ticks.push_back({1.5, "beyond"});
  CHECK_THROWS_WITH(io::render_side_by_side_png(path, {{layer}}, options),
                    Catch::StartsWith(prefix + "colour bar: tick 'beyond' at 1.5 is not in [0, 1]"));
  CHECK(fs::is_empty(dir.path()));
}

// ---------------------------------------------------------------------------
// render_distortion_png

TEST_CASE("render_distortion_png: a map that does not fit its meshes is refused", "[render]") {
  TempDir dir;
  const SpherePair p = sphere_pair(Eigen::Matrix3d::Identity());
  map::Distortion short_d = p.m.distortion_a_to_b;
  short_d.flipped.pop_back();
  const std::string path = dir.file("d.png");
  CHECK_THROWS_WITH(io::render_distortion_png(path, p.a, short_d, p.b, p.m.distortion_b_to_a, p.m.a_to_b),
                    Catch::Contains("the distortion of A -> B has 1280 conformal ratios and 1279 flipped flags for "
                                    "1280 triangles"));
  map::VertexMap short_map = p.m.a_to_b;
  short_map.image.pop_back();
  CHECK_THROWS_WITH(io::render_distortion_png(path, p.a, p.m.distortion_a_to_b, p.b, p.m.distortion_b_to_a, short_map),
                    Catch::Contains("the map A -> B has 641 images for A's 642 vertices"));
  CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("render_distortion_png: conformal, stretched and mirrored maps show as such, with the colour bar",
          "[render]") {
  if (!io::display_available()) {
    WARN("no X display: render test skipped (ctest runs it again under xvfb-run)");
    return;
  }
  TempDir dir;
  const int half = kWidth / 2;

  SECTION("a scaled copy: conformal, every model pixel in the conformal colour, no magenta") {
    const SpherePair p = sphere_pair(2.5 * Eigen::Matrix3d::Identity());
    REQUIRE(p.m.distortion_a_to_b.max_conformal_ratio < 1.0001);
    const std::string path = dir.file("conformal.png");
    const auto result = render(path, p);
    const Image image = read_png(path);
    REQUIRE(image.width == kWidth);
    REQUIRE(image.height == kHeight);
    for (int x0 : {0, half}) {
      INFO("panel at x " << x0);
      const Census c = census(image, x0, x0 + half, kStripTop, kConformal, 0.05);
      INFO(c.model << " model pixels, " << c.matching << " conformal");
      CHECK(c.model > 10000);
      CHECK(c.matching > 0.98 * c.model);
      CHECK(census(image, x0, x0 + half, kStripTop, kMagenta, 0.1).matching == 0);
    }
    // Both spheres drawn at one size: the same side, the same framing.
    const Census a = census(image, 0, half, kStripTop, kConformal, 0.05);
    const Census b = census(image, half, kWidth, kStripTop, kConformal, 0.05);
    CHECK(std::abs(a.model - b.model) < 0.02 * a.model);
    CHECK_THAT(result.titles[0], Catch::StartsWith("A: a.obj\nA -> B: 0 flipped"));
    CHECK_THAT(result.titles[1], Catch::StartsWith("B: b.obj\nB -> A: 0 flipped"));

    // The colour bar: the ramp's two ends, unlit, and dark text (caption and tick labels).
    int ramp_start = 0, ramp_end = 0, swatch = 0, text = 0;
    for (int y = kStripTop; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const Rgb px = image.at(x, y);
        ramp_start += near(px, to_rgb(result.color_bar.ramp.front()), 3);
        ramp_end += near(px, to_rgb(result.color_bar.ramp.back()), 3);
        swatch += near(px, to_rgb(kMagenta), 3);
        text += px[0] < 90 && px[1] < 90 && px[2] < 90;
      }
    INFO("ramp start " << ramp_start << ", end " << ramp_end << ", swatch " << swatch << ", text " << text);
    CHECK(ramp_start > 30);
    CHECK(ramp_end > 30);
    CHECK(swatch > 100);
    CHECK(text > 300);
    // The caption sits above the ramp, the tick labels below it: text in both.
    auto text_rows = [&](int y0, int y1) {
      int n = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < half; ++x) {
          const Rgb px = image.at(x, y);
          n += px[0] < 90 && px[1] < 90 && px[2] < 90;
        }
      return n;
    };
    const int strip = kHeight - kStripTop;
    CHECK(text_rows(kStripTop, kStripTop + strip * 35 / 100) > 100);
    CHECK(text_rows(kHeight - strip * 35 / 100, kHeight) > 20);
  }

  SECTION("stretched threefold along one axis: most pixels far from the conformal colour") {
    Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
    stretch(0, 0) = 3.0;
    const SpherePair p = sphere_pair(stretch);
    REQUIRE(p.m.distortion_a_to_b.mean_conformal_ratio > 1.8);
    const std::string path = dir.file("stretched.png");
    render(path, p);
    const Image image = read_png(path);
    for (int x0 : {0, half}) {
      INFO("panel at x " << x0);
      const Census c = census(image, x0, x0 + half, kStripTop, kConformal, 0.1);
      INFO(c.model << " model pixels, " << c.matching << " near conformal");
      CHECK(c.model > 5000);
      CHECK(c.matching < 0.3 * c.model);
      CHECK(census(image, x0, x0 + half, kStripTop, kMagenta, 0.1).matching == 0);
    }
  }

  SECTION("mirrored: every triangle flipped, magenta, and counted in the titles") {
    Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
    mirror(0, 0) = -1.0;
    const SpherePair p = sphere_pair(mirror);
    REQUIRE(p.m.distortion_a_to_b.flipped_count == 1280);
    const std::string path = dir.file("mirrored.png");
    const auto result = render(path, p);
    const Image image = read_png(path);
    for (int x0 : {0, half}) {
      INFO("panel at x " << x0);
      const Census c = census(image, x0, x0 + half, kStripTop, kMagenta, 0.1);
      CHECK(c.model > 10000);
      CHECK(c.matching > 0.98 * c.model);
    }
    CHECK_THAT(result.titles[0], Catch::Contains("A -> B: 1280 flipped"));
    CHECK_THAT(result.titles[1], Catch::Contains("B -> A: 1280 flipped"));
  }
}

// ---------------------------------------------------------------------------
// The texture preview's checkerboard

TEST_CASE("write_texture_preview: the checks are in scale, the same count across a model and its scaled copy",
          "[render]") {
  if (!io::display_available()) {
    WARN("no X display: render test skipped (ctest runs it again under xvfb-run)");
    return;
  }
  TempDir dir;
  // An elongated shape, its copy 4 times larger and turned: B must show A's
  // checks, as many across its length, from the same side.
  Eigen::Matrix3d t = 4.0 * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const embed::PolygonSoup shape = transformed(embed::shapes::icosphere(16), Eigen::Vector3d(2.0, 1.0, 0.6).asDiagonal());
  const embed::RefinableMesh a(shape), b(transformed(shape, t));
  map::CrossParameterization m;
  m.a_to_b = identity_map(b);
  m.b_to_a = identity_map(a);
  const io::AtomicOutputDir out(dir.file("preview"));
  REQUIRE(io::write_texture_preview(out, a, b, m, "a.obj", "b.obj"));
  const Image image = read_png(out.file("preview.png").string());
  REQUIRE(image.width == 1600);
  REQUIRE(image.height == 800);
  // Blue-or-not changes along each row through the middle of a panel.
  const auto is_blue = [](const Rgb& p) { return p[2] > p[0] + 60; };
  for (int y : {300, 400, 500}) {
    int changes[2] = {0, 0};
    for (int panel = 0; panel < 2; ++panel) {
      bool last = false;
      for (int x = panel * 800; x < panel * 800 + 800; ++x) {
        const bool blue = is_blue(image.at(x, y));
        changes[panel] += blue != last;
        last = blue;
      }
    }
    INFO("row " << y << ": " << changes[0] << " and " << changes[1] << " colour changes");
    CHECK(changes[0] >= 4);
    CHECK(std::abs(changes[0] - changes[1]) <= 1);
  }
}
