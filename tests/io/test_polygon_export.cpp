// Tests for the polygon writers (io/vtk_writer.hpp, io/obj_writer.hpp) and
// render_png (io/render.hpp): the polygon writers are read back
// with independent readers (VTK's XML reader, plain text parsing); the
// renderer's PNG is read back with vtkPNGReader. Tests tagged [render] need an
// X display for their main part and skip it without one; tests/io/CMakeLists.txt
// also runs them under xvfb-run when that is installed.
#include "io/obj_writer.hpp"
#include "io/render.hpp"
#include "io/surfaces.hpp"
#include "io/vtk_writer.hpp"

#include "png_image.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using io::PolygonSurface;
using io::RenderLayer;
using io::RenderOptions;
using embed::testing::Image;
using embed::testing::read_png;
using embed::testing::Rgb;
using embed::testing::TempDir;

namespace {

/// Two quads and a triangle over 7 points; coordinates that only survive
/// exactly when written with full double precision.
PolygonSurface sample_surface() {
  PolygonSurface s;
  s.points = {{0.0, 0.0, 0.0},  {1.0, 0.0, 0.0},   {2.0, 0.0, 0.1},          {0.0, 1.0, 0.0},
              {1.0, 1.0, -0.3}, {2.0, 1.0, 1e-17}, {1.0 / 3.0, 2.0, -1e300}};
  s.polygons = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 6}};
  s.int_cell_data = {{"patch", {4, -1, 7}}, {"valence", {4, 4, 3}}};
  s.double_cell_data = {{"quality", {0.5, 0.1, -2.25}}};
  return s;
}

vtkNew<vtkXMLPolyDataReader> read_vtp(const std::string& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The message of the std::invalid_argument that f throws ("" if none).
template <typename F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// Sets DISPLAY (or removes it when value is empty) for one scope.
class DisplayOverride {
public:
  explicit DisplayOverride(const std::string& value) {
    if (const char* old = std::getenv("DISPLAY")) old_ = old;
    if (value.empty()) {
      unsetenv("DISPLAY");
    } else {
      setenv("DISPLAY", value.c_str(), 1);
    }
  }
  ~DisplayOverride() {
    if (old_) {
      setenv("DISPLAY", old_->c_str(), 1);
    } else {
      unsetenv("DISPLAY");
    }
  }
  DisplayOverride(const DisplayOverride&) = delete;
  DisplayOverride& operator=(const DisplayOverride&) = delete;

private:
  std::optional<std::string> old_;
};

/// A layer of one big triangle in the plane z = 0.
RenderLayer triangle_layer() {
  RenderLayer layer;
  layer.surface.points = {{-2.0, -2.0, 0.0}, {2.0, -2.0, 0.0}, {0.0, 2.0, 0.0}};
  layer.surface.polygons = {{0, 1, 2}};
  layer.color = {0.1f, 0.3f, 0.9f};
  return layer;
}

/// A 2 x 1 quad mesh in front of the triangle (z = 0.5), in the colours of labels 0 and 1, edges shown.
RenderLayer quad_layer() {
  RenderLayer layer;
  layer.surface.points = {{-1.0, -0.5, 0.5}, {0.0, -0.5, 0.5}, {1.0, -0.5, 0.5},
                          {-1.0, 0.5, 0.5},  {0.0, 0.5, 0.5},  {1.0, 0.5, 0.5}};
  layer.surface.polygons = {{0, 1, 4, 3}, {1, 2, 5, 4}};
  layer.colors = {io::label_color(0), io::label_color(1)};
  layer.show_edges = true;
  layer.edge_color = {0.0f, 0.0f, 0.0f};
  return layer;
}

bool near_color(const Rgb& pixel, const std::array<float, 3>& color, int tolerance) {
  for (int c = 0; c < 3; ++c) {
    if (std::abs(pixel[c] - int(std::lround(color[c] * 255.0f))) > tolerance) return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------
// write_vtp

TEST_CASE("write_vtp polygons: points, polygons and every cell array read back") {
  TempDir dir;
  const auto path = dir.file("quads.vtp");
  const PolygonSurface s = sample_surface();
  io::write_vtp(path, s);

  auto reader = read_vtp(path);
  vtkPolyData* poly = reader->GetOutput();
  REQUIRE(poly->GetNumberOfPoints() == 7);
  REQUIRE(poly->GetNumberOfCells() == 3);
  REQUIRE(poly->GetNumberOfPolys() == 3);
  CHECK(poly->GetNumberOfLines() == 0);
  CHECK(poly->GetNumberOfVerts() == 0);
  CHECK(poly->GetCellType(0) == VTK_QUAD);
  CHECK(poly->GetCellType(1) == VTK_QUAD);
  CHECK(poly->GetCellType(2) == VTK_TRIANGLE);
  CHECK(poly->GetPoints()->GetDataType() == VTK_DOUBLE);

  for (vtkIdType i = 0; i < 7; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    for (int c = 0; c < 3; ++c) CHECK(p[c] == s.points[i][c]);
  }

  vtkNew<vtkIdList> ids;
  for (vtkIdType f = 0; f < 3; ++f) {
    poly->GetCellPoints(f, ids);
    REQUIRE(ids->GetNumberOfIds() == static_cast<vtkIdType>(s.polygons[f].size()));
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) CHECK(ids->GetId(k) == s.polygons[f][k]);
  }

  vtkCellData* cd = poly->GetCellData();
  CHECK(cd->GetNumberOfArrays() == 3);
  for (const auto& [name, values] : s.int_cell_data) {
    INFO("int array " << name);
    auto* array = vtkIntArray::SafeDownCast(cd->GetAbstractArray(name.c_str()));
    REQUIRE(array != nullptr);
    REQUIRE(array->GetNumberOfComponents() == 1);
    REQUIRE(array->GetNumberOfTuples() == 3);
    for (vtkIdType i = 0; i < 3; ++i) CHECK(array->GetValue(i) == values[i]);
  }
  for (const auto& [name, values] : s.double_cell_data) {
    INFO("double array " << name);
    auto* array = vtkDoubleArray::SafeDownCast(cd->GetAbstractArray(name.c_str()));
    REQUIRE(array != nullptr);
    REQUIRE(array->GetNumberOfComponents() == 1);
    REQUIRE(array->GetNumberOfTuples() == 3);
    for (vtkIdType i = 0; i < 3; ++i) CHECK(array->GetValue(i) == values[i]);
  }
}

TEST_CASE("write_vtp polygons: binary appended zlib-compressed") {
  TempDir dir;
  const auto path = dir.file("quads.vtp");
  io::write_vtp(path, sample_surface());
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string bytes = text.str();
  CHECK(bytes.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
  CHECK(bytes.find("<AppendedData encoding=\"raw\">") != std::string::npos);
  CHECK(bytes.find("format=\"appended\"") != std::string::npos);
}

TEST_CASE("write_vtp polygons: empty surface writes an empty file that reads back") {
  TempDir dir;
  const auto path = dir.file("empty.vtp");
  io::write_vtp(path, PolygonSurface{});
  auto reader = read_vtp(path);
  CHECK(reader->GetOutput()->GetNumberOfPoints() == 0);
  CHECK(reader->GetOutput()->GetNumberOfCells() == 0);
}

TEST_CASE("write_vtp polygons: unwritable path throws runtime_error naming the path") {
  TempDir dir;
  const auto path = dir.file("no_such_dir/quads.vtp");
  try {
    io::write_vtp(path, sample_surface());
    FAIL("expected std::runtime_error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
}

// ---------------------------------------------------------------------------
// write_obj

TEST_CASE("write_obj polygons: faces 1-based and coordinates exact") {
  TempDir dir;
  const auto path = dir.file("quads.obj");
  const PolygonSurface s = sample_surface();
  io::write_obj(path, s);

  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> faces;
  for (const std::string& line : read_lines(path)) {
    std::istringstream in(line);
    in.imbue(std::locale::classic());
    std::string tag;
    in >> tag;
    if (tag == "v") {
      Eigen::Vector3d p;
      REQUIRE(static_cast<bool>(in >> p.x() >> p.y() >> p.z()));
      points.push_back(p);
    } else if (tag == "f") {
      std::vector<int> face;
      for (int v; in >> v;) face.push_back(v - 1);
      faces.push_back(face);
    } else {
      FAIL("unexpected line: " << line);
    }
  }
  REQUIRE(points.size() == s.points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int c = 0; c < 3; ++c) CHECK(points[i][c] == s.points[i][c]);
  }
  CHECK(faces == s.polygons);
  // The exact text of one face line and of a coordinate needing 17 digits.
  const auto lines = read_lines(path);
  CHECK(lines.at(7) == "f 1 2 5 4");
  CHECK(lines.at(9) == "f 4 5 7");
  CHECK(lines.at(6) == "v 0.33333333333333331 2 -1.0000000000000001e+300");
}

TEST_CASE("write_obj polygons: unwritable path throws runtime_error naming the path") {
  TempDir dir;
  const auto path = dir.file("no_such_dir/quads.obj");
  try {
    io::write_obj(path, sample_surface());
    FAIL("expected std::runtime_error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
}

// ---------------------------------------------------------------------------
// Validation (the same checks for both writers)

TEST_CASE("polygon writers: every validation error throws invalid_argument and writes nothing") {
  struct Case {
    const char* what;
    PolygonSurface surface;
    const char* message;  ///< text the message must contain
  };
  std::vector<Case> cases;
  {
    auto s = sample_surface();
    s.polygons[1][2] = 7;
    cases.push_back({"index too large", s, "polygon 1 references point 7 but there are 7 points"});
  }
  {
    auto s = sample_surface();
    s.polygons[2][0] = -1;
    cases.push_back({"negative index", s, "polygon 2 references point -1"});
  }
  {
    auto s = sample_surface();
    s.polygons[0] = {0, 1};
    cases.push_back({"two-point polygon", s, "polygon 0 has 2 points (need at least 3)"});
  }
  {
    auto s = sample_surface();
    s.polygons.push_back({});
    for (auto& a : s.int_cell_data) a.second.push_back(0);
    for (auto& a : s.double_cell_data) a.second.push_back(0.0);
    cases.push_back({"empty polygon", s, "polygon 3 has 0 points"});
  }
  {
    auto s = sample_surface();
    s.int_cell_data[1].second.pop_back();
    cases.push_back({"short int array", s, "cell array 'valence' has 2 values for 3 polygons"});
  }
  {
    auto s = sample_surface();
    s.double_cell_data[0].second.push_back(1.0);
    cases.push_back({"long double array", s, "cell array 'quality' has 4 values for 3 polygons"});
  }
  {
    auto s = sample_surface();
    s.int_cell_data[0].first.clear();
    cases.push_back({"empty int name", s, "int cell array 0 has an empty name"});
  }
  {
    auto s = sample_surface();
    s.double_cell_data[0].first.clear();
    cases.push_back({"empty double name", s, "double cell array 0 has an empty name"});
  }
  {
    auto s = sample_surface();
    s.int_cell_data[1].first = "patch";
    cases.push_back({"duplicate int names", s, "cell array name 'patch' is used twice"});
  }
  {
    auto s = sample_surface();
    s.double_cell_data[0].first = "valence";
    cases.push_back({"int and double share a name", s, "cell array name 'valence' is used twice"});
  }
  {
    auto s = sample_surface();
    s.points[5].y() = std::numeric_limits<double>::quiet_NaN();
    cases.push_back({"NaN point", s, "point 5 is not finite"});
  }
  {
    auto s = sample_surface();
    s.points[0].z() = -std::numeric_limits<double>::infinity();
    cases.push_back({"infinite point", s, "point 0 is not finite"});
  }

  TempDir dir;
  for (const Case& c : cases) {
    SECTION(c.what) {
      const auto vtp = dir.file("bad.vtp");
      const auto obj = dir.file("bad.obj");
      const std::string vtp_message =
          invalid_argument_message([&] { io::write_vtp(vtp, c.surface); });
      CHECK_THAT(vtp_message, Catch::StartsWith("write_vtp('" + vtp + "'): "));
      CHECK_THAT(vtp_message, Catch::Contains(c.message));
      const std::string obj_message =
          invalid_argument_message([&] { io::write_obj(obj, c.surface); });
      CHECK_THAT(obj_message, Catch::StartsWith("write_obj('" + obj + "'): "));
      CHECK_THAT(obj_message, Catch::Contains(c.message));
      CHECK_FALSE(fs::exists(vtp));
      CHECK_FALSE(fs::exists(obj));
    }
  }
}

// ---------------------------------------------------------------------------
// render_png

TEST_CASE("render_png: bad layers and options throw invalid_argument", "[render]") {
  TempDir dir;
  const auto path = dir.file("bad.png");
  const auto message = [&](const std::vector<RenderLayer>& layers, const RenderOptions& options) {
    return invalid_argument_message([&] { io::render_png(path, layers, options); });
  };
  const std::string prefix = "render_png('" + path + "'): ";

  auto colors = quad_layer();
  colors.colors.push_back(io::label_color(2));
  CHECK_THAT(message({triangle_layer(), colors}, {}),
             Catch::StartsWith(prefix + "layer 1: 3 colours for 2 polygons"));

  auto segment = quad_layer();
  segment.segments = {{0, 6}};
  CHECK_THAT(message({segment}, {}), Catch::StartsWith(prefix + "layer 0: segment 0 references point 6"));
  auto width = quad_layer();
  width.line_width = 0;
  CHECK_THAT(message({width}, {}), Catch::StartsWith(prefix + "layer 0: line width"));

  auto index = triangle_layer();
  index.surface.polygons[0][1] = 3;
  CHECK_THAT(message({index}, {}),
             Catch::StartsWith(prefix + "layer 0: polygon 0 references point 3"));

  auto opacity = triangle_layer();
  opacity.opacity = 1.5f;
  CHECK_THAT(message({opacity}, {}), Catch::StartsWith(prefix + "layer 0: opacity"));

  auto color = quad_layer();
  color.edge_color[1] = -0.1f;
  CHECK_THAT(message({color}, {}), Catch::StartsWith(prefix + "layer 0: colour"));

  RenderOptions size;
  size.width = 0;
  CHECK_THAT(message({triangle_layer()}, size), Catch::StartsWith(prefix + "image size 0 x 900"));

  RenderOptions direction;
  direction.view_direction = Eigen::Vector3d::Zero();
  CHECK_THAT(message({triangle_layer()}, direction), Catch::StartsWith(prefix + "view direction"));
  RenderOptions up;
  up.up = Eigen::Vector3d(0.0, std::nan(""), 0.0);
  CHECK_THAT(message({triangle_layer()}, up), Catch::StartsWith(prefix + "up vector"));

  CHECK_FALSE(fs::exists(path));
}

TEST_CASE("render_png: without a display throws runtime_error and writes nothing", "[render]") {
  TempDir dir;
  const auto path = dir.file("render.png");
  for (const std::string display : {"", ":4711"}) {
    INFO("DISPLAY='" << display << "'");
    DisplayOverride no_display(display);
    REQUIRE_FALSE(io::display_available());
    try {
      io::render_png(path, {triangle_layer(), quad_layer()});
      FAIL("expected std::runtime_error");
    } catch (const std::invalid_argument& e) {
      FAIL("unexpected std::invalid_argument: " << e.what());
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains(path));
      CHECK_THAT(e.what(), Catch::Contains("display"));
    }
    CHECK_FALSE(fs::exists(path));
    CHECK(fs::is_empty(dir.path()));
  }
}

TEST_CASE("render_png: quad layer over a triangle layer gives a PNG of the requested size",
          "[render]") {
  if (!io::display_available()) {
    WARN("no X display: render test skipped (ctest runs it again under xvfb-run)");
    return;
  }
  TempDir dir;
  const auto path = dir.file("render.png");
  RenderOptions options;
  options.width = 160;
  options.height = 120;
  options.view_direction = {0.0, 0.0, -1.0};  // face-on: colours are the unshaded ones
  const RenderLayer triangle = triangle_layer();
  const RenderLayer quads = quad_layer();
  io::render_png(path, {triangle, quads}, options);
  REQUIRE(fs::exists(path));

  const Image image = read_png(path);
  CHECK(image.width == 160);
  CHECK(image.height == 120);
  REQUIRE(image.pixels.size() == 160u * 120u);

  // Count pixels by colour: background, triangle, each quad's label colour, edges.
  int background = 0, triangle_pixels = 0, label0 = 0, label1 = 0, dark = 0;
  for (const Rgb& p : image.pixels) {
    if (near_color(p, {1.0f, 1.0f, 1.0f}, 2)) ++background;
    if (near_color(p, triangle.color, 12)) ++triangle_pixels;
    if (near_color(p, io::label_color(0), 12)) ++label0;
    if (near_color(p, io::label_color(1), 12)) ++label1;
    if (p[0] < 40 && p[1] < 40 && p[2] < 40) ++dark;
  }
  INFO("background " << background << ", triangle " << triangle_pixels << ", label 0 " << label0
                     << ", label 1 " << label1 << ", dark " << dark);
  CHECK(background > 0);
  CHECK(background < 160 * 120);  // not uniformly the background colour
  CHECK(triangle_pixels > 100);
  CHECK(label0 > 100);
  CHECK(label1 > 100);
  CHECK(dark > 20);  // the quad edges
}

TEST_CASE("render_png: segments are drawn over the polygons, line_width wide", "[render]") {
  if (!io::display_available()) {
    WARN("no X display: render test skipped (ctest runs it again under xvfb-run)");
    return;
  }
  TempDir dir;
  const auto path = dir.file("segments.png");
  RenderOptions options;
  options.width = 160;
  options.height = 120;
  options.view_direction = {0.0, 0.0, -1.0};
  options.up = Eigen::Vector3d(0.0, 1.0, 0.0);
  auto count_blue = [&](float width) {
    RenderLayer quads = quad_layer();
    quads.segments = {{1, 4}};  // the edge between the two quads
    quads.segment_color = {0.0f, 0.0f, 1.0f};
    quads.line_width = width;
    io::render_png(path, {quads}, options);
    int blue = 0;
    for (const Rgb& p : read_png(path).pixels)
      if (p[0] < 60 && p[1] < 60 && p[2] > 190) ++blue;
    return blue;
  };
  const int thin = count_blue(1.0f), wide = count_blue(6.0f);
  INFO("blue pixels: width 1 " << thin << ", width 6 " << wide);
  CHECK(thin > 20);         // a vertical line across the quads' height
  CHECK(wide > 4 * thin);   // and wider when asked
}

TEST_CASE("default_view: upright along the principal axis nearest +Y, broadside from +Z", "[render]") {
  // A box 4 long (x), 2 high (y), 1 deep (z), at an offset.
  std::vector<Eigen::Vector3d> box;
  for (double x : {-2.0, 2.0})
    for (double y : {-1.0, 1.0})
      for (double z : {-0.5, 0.5}) box.push_back(Eigen::Vector3d(x, y, z) + Eigen::Vector3d(5, -3, 1));
  const double lift = std::cos(20 * M_PI / 180);  // the image's up is +Y tilted back by the 20 degrees from above
  const io::View v = io::default_view(box);
  CHECK(v.up.dot(Eigen::Vector3d::UnitY()) == Approx(lift));
  CHECK(std::abs(v.up.dot(Eigen::Vector3d::UnitY().cross(v.direction))) < 1e-9);  // in the plane of +Y and the view
  CHECK(std::abs(v.direction.norm() - 1) < 1e-12);
  CHECK(std::abs(v.up.dot(v.direction)) < 1e-12);
  // Looks mostly along -Z (towards the widest side), 20 degrees downwards, turned 30 degrees.
  CHECK(v.direction.dot(-Eigen::Vector3d::UnitZ()) == Approx(std::cos(20 * M_PI / 180) * std::cos(30 * M_PI / 180)));
  CHECK(v.direction.dot(-Eigen::Vector3d::UnitY()) == Approx(std::sin(20 * M_PI / 180)));

  // Standing on its end (the long axis along -Y in the file): up is +Y still.
  std::vector<Eigen::Vector3d> tall;
  for (const auto& p : box) tall.push_back({p.y(), -p.x(), p.z()});
  CHECK(io::default_view(tall).up.dot(Eigen::Vector3d::UnitY()) == Approx(lift));

  // A given up is kept; a direction along up gets another up, across the view.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  CHECK(io::default_view(box, {}, z).up.dot(z) == Approx(lift));
  const io::View along = io::default_view(box, Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(0, 1, 0));
  CHECK(std::abs(along.up.dot(along.direction)) < 1e-12);
  CHECK(std::abs(along.up.norm() - 1) < 1e-12);
}

TEST_CASE("render_png: unwritable path throws runtime_error naming the path", "[render]") {
  if (!io::display_available()) {
    WARN("no X display: render test skipped (ctest runs it again under xvfb-run)");
    return;
  }
  TempDir dir;
  const auto path = dir.file("no_such_dir/render.png");
  RenderOptions options;
  options.width = 32;
  options.height = 24;
  try {
    io::render_png(path, {triangle_layer()}, options);
    FAIL("expected std::runtime_error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
  CHECK(fs::is_empty(dir.path()));
}
