// crossparam's distortion.png end to end, under an X display (ctest runs this
// under xvfb-run): a model mapped onto itself is conformal and shows in the
// conformal colour, a model mapped onto its threefold stretch does not; both
// images are 1600 x 900 with the colour bar along the bottom.
#include "embed/shapes.hpp"
#include "png_image.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>


#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace embed;
using namespace embed::testing;
namespace fs = std::filesystem;

namespace {

using embed::testing::Image;
using embed::testing::read_png;
using embed::testing::Rgb;

/// Share of the models' pixels (above the colour bar: not background, not
/// too dark, not the grey titles) whose colour, divided by its brightest
/// channel (shading scales all three alike), is within 0.05 of pale yellow
/// (255, 255, 204), the colour of conformal ratio 1.
double conformal_share(const Image& image, int* model_pixels) {
  int model = 0, conformal = 0;
  for (int y = 0; y < image.height * 9 / 10 - 5; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgb p = image.at(x, y);
      const int m = std::max({p[0], p[1], p[2]});
      if (m < 60 || (p[0] >= 253 && p[1] >= 253 && p[2] >= 253)) continue;
      if (std::abs(p[0] - p[1]) < 8 && std::abs(p[1] - p[2]) < 8 && p[0] < 120) continue;
      ++model;
      const double r = double(p[0]) / m, g = double(p[1]) / m, b = double(p[2]) / m;
      conformal += std::abs(r - 1.0) < 0.05 && std::abs(g - 1.0) < 0.05 && std::abs(b - 0.8) < 0.05;
    }
  *model_pixels = model;
  return model > 0 ? double(conformal) / model : 0.0;
}

struct Run {
  Image image;
  nlohmann::json report;
};

Run crossparam(const TempDir& dir, const std::string& name, const PolygonSoup& a, const PolygonSoup& b) {
  const PolygonSoup cube = shapes::cube_layout();
  std::string lm;
  for (int v : nearest_vertices(a, cube)) lm += std::to_string(v) + "\n";
  const std::string out = dir.file(name);
  const auto r = run_command(std::string(CROSSPARAM_EXE) + " --layout " + write_obj(dir.file("cube.obj"), cube) +
                                 " " + write_obj(dir.file(name + "_a.obj"), a) + " " +
                                 write_obj(dir.file(name + "_b.obj"), b) + " --landmarks-a " +
                                 write_text(dir.file("lm.txt"), lm) + " --landmarks-b " + dir.file("lm.txt") +
                                 " --algo praun -q --out " + out,
                             dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(fs::path(out) / "report.json");
  Run run{read_png((fs::path(out) / "distortion.png").string()), nlohmann::json::parse(in)};
  REQUIRE(run.image.width == 1600);
  REQUIRE(run.image.height == 900);
  return run;
}

}  // namespace

TEST_CASE("crossparam distortion.png: conformal in the conformal colour, a threefold stretch far from it",
          "[render]") {
  if (std::getenv("DISPLAY") == nullptr) {
    WARN("no X display: skipped (ctest runs this under xvfb-run)");
    return;
  }
  TempDir dir;
  const PolygonSoup sphere = shapes::icosphere(8);
  PolygonSoup stretched = sphere;
  for (auto& p : stretched.points) p.x() *= 3.0;

  const Run same = crossparam(dir, "same", sphere, sphere);
  CHECK(same.report["rendered_distortion_png"] == true);
  // A mesh onto itself keeps the Tutte charts' exact identity (tests/map).
  REQUIRE(same.report["a_to_b"]["max_conformal_ratio"].get<double>() < 1.001);
  int model = 0;
  const double same_share = conformal_share(same.image, &model);
  INFO("self map: " << model << " model pixels, " << same_share << " conformal");
  CHECK(model > 100000);
  CHECK(same_share > 0.98);

  const Run stretch = crossparam(dir, "stretch", sphere, stretched);
  REQUIRE(stretch.report["a_to_b"]["mean_conformal_ratio"].get<double>() > 1.8);
  const double stretch_share = conformal_share(stretch.image, &model);
  INFO("stretch: " << model << " model pixels, " << stretch_share << " conformal");
  CHECK(model > 100000);
  CHECK(stretch_share < 0.3);

  // The colour bar's strip: dark caption and tick text, the ramp's dark red end.
  int text = 0, dark_red = 0;
  for (int y = 810; y < 900; ++y)
    for (int x = 0; x < 1600; ++x) {
      const Rgb p = stretch.image.at(x, y);
      text += p[0] < 90 && p[1] < 90 && p[2] < 90;
      dark_red += std::abs(p[0] - 128) <= 4 && p[1] <= 4 && std::abs(p[2] - 38) <= 4;
    }
  CHECK(text > 500);
  CHECK(dark_red > 50);
}
