// Tests for textured surfaces (write_textured_glb, checkerboard_image,
// encode_png, render_textured_png): the checkerboard and its PNG are
// decoded with vtkPNGReader, the binary glTF is read back with tinygltf
// (which also decodes the embedded PNG), and the render is read back with
// vtkPNGReader. Tests tagged [render] need an X display for their main part
// and skip it without one; tests/io/CMakeLists.txt also runs them under xvfb-run.
#include "io/gltf_writer.hpp"
#include "io/image.hpp"
#include "io/render.hpp"

#include "png_image.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using io::RenderOptions;
using io::RgbImage;
using io::TexturedSurface;
using embed::testing::TempDir;

namespace {

/// A grid of nx x ny squares over [0, 1.5] x [0, 1], bent along x
/// (z = 0.3 x^2) so that the vertex normals differ, texture coordinates
/// (x / 1.5, y): the whole image once. Two triangles per square.
TexturedSurface textured_grid(int nx, int ny) {
  TexturedSurface s;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double u = static_cast<double>(i) / nx;
      const double v = static_cast<double>(j) / ny;
      const double x = 1.5 * u;
      s.points.emplace_back(x, v, 0.3 * x * x);
      s.texcoords.emplace_back(u, v);
    }
  }
  const auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return s;
}

/// The square [-1, 1]^2 in the plane z = 0 (counter-clockwise seen from +z),
/// scaled and moved, textured with the whole image: (0, 0) bottom left.
TexturedSurface textured_quad(double scale, const Eigen::Vector3d& offset) {
  TexturedSurface s;
  s.points = {offset + scale * Eigen::Vector3d(-1.0, -1.0, 0.0),
              offset + scale * Eigen::Vector3d(1.0, -1.0, 0.0),
              offset + scale * Eigen::Vector3d(1.0, 1.0, 0.0),
              offset + scale * Eigen::Vector3d(-1.0, 1.0, 0.0)};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.texcoords = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  return s;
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

using embed::testing::Rgb;

Rgb pixel_of(const RgbImage& image, int x, int y) {
  const std::size_t k = (static_cast<std::size_t>(y) * image.width + x) * 3;
  return {image.rgb[k], image.rgb[k + 1], image.rgb[k + 2]};
}

bool near(const Rgb& a, const Rgb& b, int tolerance) {
  for (int c = 0; c < 3; ++c) {
    if (std::abs(a[c] - b[c]) > tolerance) return false;
  }
  return true;
}

/// A PNG decoded by VTK (png_image.hpp), as the library's RgbImage.
RgbImage as_rgb_image(const embed::testing::Image& decoded) {
  RgbImage image;
  image.width = decoded.width;
  image.height = decoded.height;
  for (const Rgb& p : decoded.pixels)
    for (int c : p) image.rgb.push_back(static_cast<std::uint8_t>(c));
  return image;
}

RgbImage decode_png_bytes(const std::vector<std::uint8_t>& png) {
  return as_rgb_image(embed::testing::read_png_bytes(png));
}

RgbImage decode_png_file(const std::string& path) { return as_rgb_image(embed::testing::read_png(path)); }

tinygltf::Model load_glb(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromFile(&model, &err, &warn, path);
  INFO("err: " << err << " warn: " << warn);
  REQUIRE(ok);
  REQUIRE(err.empty());
  REQUIRE(warn.empty());
  return model;
}

/// Element `index` of a tightly packed accessor whose components are T.
template <typename T>
T accessor_value(const tinygltf::Model& m, int accessor, std::size_t index, int component_type) {
  const auto& a = m.accessors.at(accessor);
  const auto& v = m.bufferViews.at(a.bufferView);
  const auto& b = m.buffers.at(v.buffer);
  REQUIRE(a.componentType == component_type);
  REQUIRE(v.byteStride == 0);
  const std::size_t offset = v.byteOffset + a.byteOffset + index * sizeof(T);
  REQUIRE(offset + sizeof(T) <= v.byteOffset + v.byteLength);
  T value{};
  std::memcpy(&value, b.data.data() + offset, sizeof value);
  return value;
}

float float_at(const tinygltf::Model& m, int accessor, std::size_t index) {
  return accessor_value<float>(m, accessor, index, TINYGLTF_COMPONENT_TYPE_FLOAT);
}

std::uint32_t uint_at(const tinygltf::Model& m, int accessor, std::size_t index) {
  return accessor_value<std::uint32_t>(m, accessor, index, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
}

}  // namespace

// ---------------------------------------------------------------------------
// checkerboard_image, encode_png

TEST_CASE("checkerboard_image: size, squares and two clearly different colours") {
  const RgbImage image = io::checkerboard_image(40, 4);
  REQUIRE(image.width == 40);
  REQUIRE(image.height == 40);
  REQUIRE(image.rgb.size() == 40u * 40u * 3u);

  const Rgb a = pixel_of(image, 0, 0);
  const Rgb b = pixel_of(image, 10, 0);
  int difference = 0;
  for (int c = 0; c < 3; ++c) difference += std::abs(a[c] - b[c]);
  CHECK(difference > 200);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      INFO("pixel " << x << ", " << y);
      CHECK(pixel_of(image, x, y) == ((x / 10 + y / 10) % 2 == 0 ? a : b));
    }
  }
  // Neither colour is the white of the render background.
  CHECK_FALSE(near(a, {255, 255, 255}, 5));
  CHECK_FALSE(near(b, {255, 255, 255}, 5));

  // Squares that do not divide the size: still both colours, one per square.
  const RgbImage odd = io::checkerboard_image(7, 3);
  CHECK(pixel_of(odd, 0, 0) == a);
  CHECK(pixel_of(odd, 6, 0) == a);
  CHECK(pixel_of(odd, 3, 0) == b);
  CHECK(pixel_of(odd, 3, 3) == a);
  // One square: a single colour.
  const RgbImage one = io::checkerboard_image(3, 1);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) CHECK(pixel_of(one, x, y) == a);
  }
}

TEST_CASE("checkerboard_image: size and squares below 1 throw invalid_argument") {
  CHECK_THROWS_AS(io::checkerboard_image(0, 2), std::invalid_argument);
  CHECK_THROWS_AS(io::checkerboard_image(-5, 2), std::invalid_argument);
  CHECK_THROWS_AS(io::checkerboard_image(8, 0), std::invalid_argument);
  CHECK_THROWS_AS(io::checkerboard_image(8, -1), std::invalid_argument);
}

TEST_CASE("encode_png: decodes to the same pixels, rows from the top") {
  // Not square and every pixel different, so flips and transposes show.
  RgbImage image;
  image.width = 5;
  image.height = 3;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      image.rgb.push_back(static_cast<std::uint8_t>(50 * x));
      image.rgb.push_back(static_cast<std::uint8_t>(100 * y));
      image.rgb.push_back(static_cast<std::uint8_t>(7 * (x + 5 * y)));
    }
  }
  const std::vector<std::uint8_t> png = io::encode_png(image);
  REQUIRE(png.size() > 8);
  CHECK(std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8) == 0);
  const RgbImage decoded = decode_png_bytes(png);
  CHECK(decoded.width == 5);
  CHECK(decoded.height == 3);
  CHECK(decoded.rgb == image.rgb);

  const RgbImage checker = io::checkerboard_image(32, 4);
  CHECK(decode_png_bytes(io::encode_png(checker)).rgb == checker.rgb);
}

TEST_CASE("encode_png: an image whose bytes do not match its size throws invalid_argument") {
  RgbImage image = io::checkerboard_image(4, 2);
  image.rgb.pop_back();
  CHECK_THAT(invalid_argument_message([&] { io::encode_png(image); }),
             Catch::StartsWith("encode_png: image of 4 x 4 pixels has 47 bytes (need 48"));
  image.rgb.push_back(0);
  image.rgb.push_back(0);
  CHECK_THAT(invalid_argument_message([&] { io::encode_png(image); }),
             Catch::Contains("has 49 bytes"));
  RgbImage empty;
  CHECK_THAT(invalid_argument_message([&] { io::encode_png(empty); }),
             Catch::StartsWith("encode_png: image size 0 x 0"));
}

// ---------------------------------------------------------------------------
// write_textured_glb

TEST_CASE("write_textured_glb: mesh, texture and material read back with tinygltf") {
  TempDir dir;
  const auto path = dir.file("textured.glb");
  const TexturedSurface s = textured_grid(3, 2);
  const RgbImage checker = io::checkerboard_image(24, 4);
  io::write_textured_glb(path, s, checker);
  REQUIRE(fs::exists(path));

  const tinygltf::Model m = load_glb(path);
  CHECK(m.asset.version == "2.0");
  REQUIRE(m.scenes.size() == 1);
  REQUIRE(m.nodes.size() == 1);
  CHECK(m.nodes[0].mesh == 0);
  REQUIRE(m.meshes.size() == 1);
  REQUIRE(m.meshes[0].primitives.size() == 1);
  REQUIRE(m.buffers.size() == 1);
  CHECK(m.buffers[0].uri.empty());  // the GLB's BIN chunk
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  CHECK(p.mode == TINYGLTF_MODE_TRIANGLES);
  CHECK(p.attributes.size() == 3);
  REQUIRE(p.attributes.count("POSITION") == 1);
  REQUIRE(p.attributes.count("NORMAL") == 1);
  REQUIRE(p.attributes.count("TEXCOORD_0") == 1);
  const int pos = p.attributes.at("POSITION");
  const int nor = p.attributes.at("NORMAL");
  const int tex = p.attributes.at("TEXCOORD_0");
  const std::size_t n = s.points.size();

  SECTION("indices: uint32, the triangles as given") {
    const auto& a = m.accessors.at(p.indices);
    CHECK(a.type == TINYGLTF_TYPE_SCALAR);
    REQUIRE(a.count == 3 * s.triangles.size());
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        CHECK(uint_at(m, p.indices, 3 * t + k) == static_cast<std::uint32_t>(s.triangles[t][k]));
      }
    }
  }

  SECTION("positions: float32 per point, with min and max") {
    const auto& a = m.accessors.at(pos);
    CHECK(a.type == TINYGLTF_TYPE_VEC3);
    REQUIRE(a.count == n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) CHECK(float_at(m, pos, 3 * i + c) == static_cast<float>(s.points[i][c]));
    }
    REQUIRE(a.minValues.size() == 3);
    REQUIRE(a.maxValues.size() == 3);
    CHECK(a.minValues[0] == 0.0);
    CHECK(a.maxValues[0] == 1.5);
    CHECK(a.minValues[1] == 0.0);
    CHECK(a.maxValues[1] == 1.0);
    CHECK(a.minValues[2] == 0.0);
    CHECK(a.maxValues[2] == static_cast<double>(static_cast<float>(0.3 * 1.5 * 1.5)));
  }

  SECTION("texture coordinates: (u, 1 - v)") {
    const auto& a = m.accessors.at(tex);
    CHECK(a.type == TINYGLTF_TYPE_VEC2);
    REQUIRE(a.count == n);
    for (std::size_t i = 0; i < n; ++i) {
      CHECK(float_at(m, tex, 2 * i) == static_cast<float>(s.texcoords[i].x()));
      CHECK(float_at(m, tex, 2 * i + 1) == static_cast<float>(1.0 - s.texcoords[i].y()));
    }
  }

  SECTION("normals: unit, area-weighted over the adjacent triangles") {
    const auto& a = m.accessors.at(nor);
    CHECK(a.type == TINYGLTF_TYPE_VEC3);
    REQUIRE(a.count == n);
    std::vector<Eigen::Vector3d> expected(n, Eigen::Vector3d::Zero());
    for (const auto& t : s.triangles) {
      const Eigen::Vector3d face =
          (s.points[t[1]] - s.points[t[0]]).cross(s.points[t[2]] - s.points[t[0]]);
      for (int v : t) expected[v] += face;
    }
    for (std::size_t i = 0; i < n; ++i) {
      INFO("point " << i);
      const Eigen::Vector3d normal(float_at(m, nor, 3 * i), float_at(m, nor, 3 * i + 1),
                                   float_at(m, nor, 3 * i + 2));
      CHECK(std::abs(normal.norm() - 1.0) < 1e-6);
      CHECK((normal - expected[i].normalized()).norm() < 1e-6);
      CHECK(normal.z() > 0.0);  // the grid is counter-clockwise seen from +z
    }
    // The bend shows: the normals are not all (0, 0, 1).
    CHECK(float_at(m, nor, 3 * 3) < -0.3f);  // x component at point 3 (x = 1.5)
  }

  SECTION("material, texture, sampler and image") {
    REQUIRE(m.materials.size() == 1);
    CHECK(p.material == 0);
    const tinygltf::Material& material = m.materials[0];
    CHECK(material.pbrMetallicRoughness.baseColorTexture.index == 0);
    CHECK(material.pbrMetallicRoughness.baseColorTexture.texCoord == 0);
    CHECK(material.pbrMetallicRoughness.metallicFactor == 0.0);
    CHECK_FALSE(material.doubleSided);

    REQUIRE(m.textures.size() == 1);
    CHECK(m.textures[0].source == 0);
    CHECK(m.textures[0].sampler == 0);
    REQUIRE(m.samplers.size() == 1);
    CHECK(m.samplers[0].magFilter == TINYGLTF_TEXTURE_FILTER_LINEAR);
    CHECK(m.samplers[0].minFilter == TINYGLTF_TEXTURE_FILTER_LINEAR);
    CHECK(m.samplers[0].wrapS == TINYGLTF_TEXTURE_WRAP_REPEAT);
    CHECK(m.samplers[0].wrapT == TINYGLTF_TEXTURE_WRAP_REPEAT);

    REQUIRE(m.images.size() == 1);
    const tinygltf::Image& image = m.images[0];
    CHECK(image.mimeType == "image/png");
    CHECK(image.uri.empty());  // in a buffer view, not a data URI
    REQUIRE(image.bufferView >= 0);
    const auto& view = m.bufferViews.at(image.bufferView);
    CHECK(view.target == 0);
    REQUIRE(view.byteLength >= 8);
    CHECK(std::memcmp(m.buffers[0].data.data() + view.byteOffset, "\x89PNG\r\n\x1a\n", 8) == 0);

    // tinygltf decoded the PNG: the checkerboard, pixel for pixel.
    CHECK(image.width == 24);
    CHECK(image.height == 24);
    CHECK(image.bits == 8);
    REQUIRE((image.component == 3 || image.component == 4));
    REQUIRE(image.image.size() == 24u * 24u * static_cast<std::size_t>(image.component));
    int mismatches = 0;
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 24; ++x) {
        const unsigned char* q =
            image.image.data() + (static_cast<std::size_t>(y) * 24 + x) * image.component;
        if (Rgb{q[0], q[1], q[2]} != pixel_of(checker, x, y)) ++mismatches;
        if (image.component == 4 && q[3] != 255) ++mismatches;
      }
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("write_textured_glb: a point on no triangle gets the normal (0, 0, 1)") {
  TempDir dir;
  const auto path = dir.file("unused.glb");
  TexturedSurface s = textured_quad(1.0, {0.0, 0.0, 0.0});
  // Tilted square, so that (0, 0, 1) is not the normal of the used points.
  for (auto& q : s.points) q.z() = 0.5 * q.x();
  s.points.emplace_back(7.0, 7.0, 7.0);
  s.texcoords.emplace_back(0.5, 0.5);
  io::write_textured_glb(path, s, io::checkerboard_image(4, 2));
  const tinygltf::Model m = load_glb(path);
  const int nor = m.meshes.at(0).primitives.at(0).attributes.at("NORMAL");
  REQUIRE(m.accessors.at(nor).count == 5);
  CHECK(float_at(m, nor, 12) == 0.0f);
  CHECK(float_at(m, nor, 13) == 0.0f);
  CHECK(float_at(m, nor, 14) == 1.0f);
  const Eigen::Vector3d tilted = Eigen::Vector3d(-0.5, 0.0, 1.0).normalized();
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) CHECK(std::abs(float_at(m, nor, 3 * i + c) - tilted[c]) < 1e-6);
  }
}

TEST_CASE("write_textured_glb: every validation error throws invalid_argument and writes nothing") {
  struct Case {
    const char* what;
    TexturedSurface surface;
    RgbImage image;
    const char* message;  ///< text the message must contain
  };
  const RgbImage checker = io::checkerboard_image(8, 2);
  std::vector<Case> cases;
  {
    auto s = textured_grid(2, 2);
    s.texcoords.pop_back();
    cases.push_back({"too few texcoords", s, checker,
                     "8 texture coordinates for 9 points (need one per point)"});
  }
  {
    auto s = textured_grid(2, 2);
    s.texcoords.clear();
    cases.push_back({"no texcoords", s, checker, "0 texture coordinates for 9 points"});
  }
  {
    auto s = textured_grid(2, 2);
    s.texcoords.emplace_back(0.0, 0.0);
    cases.push_back({"too many texcoords", s, checker, "10 texture coordinates for 9 points"});
  }
  {
    auto s = textured_grid(2, 2);
    s.points[4].y() = std::numeric_limits<double>::quiet_NaN();
    cases.push_back({"NaN point", s, checker, "point 4 is not finite"});
  }
  {
    auto s = textured_grid(2, 2);
    s.points[2].x() = 1e300;
    cases.push_back({"point beyond float", s, checker, "point 2 (1e+300, 0, 0.675) does not fit a 32-bit float"});
  }
  {
    auto s = textured_grid(2, 2);
    s.texcoords[6].x() = std::numeric_limits<double>::infinity();
    cases.push_back({"infinite texcoord", s, checker, "texture coordinate 6 is not finite (inf, 1)"});
  }
  {
    auto s = textured_grid(2, 2);
    s.triangles[5][1] = 9;
    cases.push_back({"index too large", s, checker, "triangle 5 references point 9 but there are 9 points"});
  }
  {
    auto s = textured_grid(2, 2);
    s.triangles[0][2] = -1;
    cases.push_back({"negative index", s, checker, "triangle 0 references point -1"});
  }
  {
    auto s = textured_grid(2, 2);
    s.triangles.clear();
    cases.push_back({"no triangles", s, checker, "no triangles (need at least one)"});
  }
  cases.push_back({"empty surface", TexturedSurface{}, checker, "no triangles"});
  {
    RgbImage image = checker;
    image.rgb.resize(10);
    cases.push_back({"short image", textured_grid(2, 2), image,
                     "image of 8 x 8 pixels has 10 bytes (need 192, 3 per pixel)"});
  }
  {
    RgbImage image;
    image.width = 0;
    image.height = 3;
    cases.push_back({"zero-width image", textured_grid(2, 2), image, "image size 0 x 3"});
  }

  TempDir dir;
  for (const Case& c : cases) {
    SECTION(c.what) {
      const auto path = dir.file("bad.glb");
      const std::string message =
          invalid_argument_message([&] { io::write_textured_glb(path, c.surface, c.image); });
      CHECK_THAT(message, Catch::StartsWith("write_textured_glb('" + path + "'): "));
      CHECK_THAT(message, Catch::Contains(c.message));
      CHECK_FALSE(fs::exists(path));
      CHECK(fs::is_empty(dir.path()));
    }
  }
}

TEST_CASE("write_textured_glb: unwritable path throws runtime_error naming the path") {
  TempDir dir;
  const auto path = dir.file("no_such_dir/textured.glb");
  try {
    io::write_textured_glb(path, textured_grid(2, 1), io::checkerboard_image(8, 2));
    FAIL("expected std::runtime_error");
  } catch (const std::invalid_argument& e) {
    FAIL("unexpected std::invalid_argument: " << e.what());
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
  CHECK(fs::is_empty(dir.path()));
}

// ---------------------------------------------------------------------------
// render_textured_png

TEST_CASE("render_textured_png: bad surfaces, image and options throw invalid_argument",
          "[render]") {
  TempDir dir;
  const auto path = dir.file("bad.png");
  const RgbImage checker = io::checkerboard_image(8, 2);
  const TexturedSurface quad = textured_quad(1.0, {0.0, 0.0, 0.0});
  const auto message = [&](const std::vector<TexturedSurface>& surfaces, const RgbImage& image,
                           const RenderOptions& options) {
    return invalid_argument_message(
        [&] { io::render_textured_png(path, surfaces, image, options); });
  };
  const std::string prefix = "render_textured_png('" + path + "'): ";

  CHECK_THAT(message({}, checker, {}), Catch::StartsWith(prefix + "no surfaces"));

  TexturedSurface short_texcoords = quad;
  short_texcoords.texcoords.pop_back();
  CHECK_THAT(message({quad, short_texcoords}, checker, {}),
             Catch::StartsWith(prefix + "surface 1: 3 texture coordinates for 4 points"));

  TexturedSurface index = quad;
  index.triangles[1][0] = 4;
  CHECK_THAT(message({index}, checker, {}),
             Catch::StartsWith(prefix + "surface 0: triangle 1 references point 4"));

  TexturedSurface nan = quad;
  nan.texcoords[2].y() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(message({quad, quad, nan}, checker, {}),
             Catch::StartsWith(prefix + "surface 2: texture coordinate 2 is not finite"));

  RgbImage image = checker;
  image.height = 9;
  CHECK_THAT(message({quad}, image, {}), Catch::StartsWith(prefix + "image of 8 x 9 pixels"));

  RenderOptions size;
  size.height = 0;
  CHECK_THAT(message({quad}, checker, size), Catch::StartsWith(prefix + "image size 1200 x 0"));

  RenderOptions narrow;
  narrow.width = 2;
  CHECK_THAT(message({quad, quad, quad}, checker, narrow),
             Catch::StartsWith(prefix + "3 surfaces side by side in an image 2 pixels wide"));

  RenderOptions direction;
  direction.view_direction = {0.0, std::numeric_limits<double>::infinity(), 1.0};
  CHECK_THAT(message({quad}, checker, direction), Catch::StartsWith(prefix + "view direction"));

  RenderOptions background;
  background.background[2] = 2.0f;
  CHECK_THAT(message({quad}, checker, background), Catch::StartsWith(prefix + "background"));

  CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("render_textured_png: without a display throws runtime_error and writes nothing",
          "[render]") {
  TempDir dir;
  const auto path = dir.file("render.png");
  for (const std::string display : {"", ":4711"}) {
    INFO("DISPLAY='" << display << "'");
    DisplayOverride no_display(display);
    REQUIRE_FALSE(io::display_available());
    try {
      io::render_textured_png(path, {textured_quad(1.0, {0.0, 0.0, 0.0})},
                                     io::checkerboard_image(8, 2));
      FAIL("expected std::runtime_error");
    } catch (const std::invalid_argument& e) {
      FAIL("unexpected std::invalid_argument: " << e.what());
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains(path));
      CHECK_THAT(e.what(), Catch::Contains("display"));
    }
    CHECK(fs::is_empty(dir.path()));
  }
}

TEST_CASE("render_textured_png: two textured quads side by side, each in its own half",
          "[render]") {
  if (!io::display_available()) {
    WARN("no X display: render test skipped (ctest runs it again under xvfb-run)");
    return;
  }
  TempDir dir;
  const auto path = dir.file("render.png");
  // 2 x 2 squares: light top left and bottom right, blue the other two.
  const RgbImage checker = io::checkerboard_image(64, 2);
  const Rgb light = pixel_of(checker, 0, 0);
  const Rgb blue = pixel_of(checker, 63, 0);
  REQUIRE(light != blue);
  RenderOptions options;
  options.width = 200;  // two viewports of 100 x 120: taller than wide
  options.height = 120;
  options.view_direction = {0.0, 0.0, -1.0};  // face-on: colours are the unshaded ones
  // Far apart and of different sizes: each camera has to find its own quad.
  io::render_textured_png(
      path, {textured_quad(1.0, {0.0, 0.0, 0.0}), textured_quad(6.0, {40.0, -25.0, 3.0})}, checker,
      options);
  REQUIRE(fs::exists(path));

  const RgbImage render = decode_png_file(path);
  REQUIRE(render.width == 200);
  REQUIRE(render.height == 120);
  const Rgb white{255, 255, 255};
  for (int half = 0; half < 2; ++half) {
    INFO("half " << half);
    const int x0 = 100 * half;
    int light_pixels = 0, blue_pixels = 0, background = 0;
    for (int y = 0; y < 120; ++y) {
      for (int x = x0; x < x0 + 100; ++x) {
        const Rgb p = pixel_of(render, x, y);
        if (near(p, light, 10)) ++light_pixels;
        if (near(p, blue, 10)) ++blue_pixels;
        if (near(p, white, 2)) ++background;
      }
    }
    INFO("light " << light_pixels << ", blue " << blue_pixels << ", background " << background);
    CHECK(light_pixels > 2000);  // about a quarter of the half each
    CHECK(blue_pixels > 2000);
    CHECK(background > 0);
    // The quad fits its viewport: background at the left and right edges.
    CHECK(near(pixel_of(render, x0, 60), white, 2));
    CHECK(near(pixel_of(render, x0 + 99, 60), white, 2));
    // Orientation: texture (0, 0) at the quad's bottom left, image rows from
    // the top, camera up = +y. So light top left, blue top right.
    CHECK(near(pixel_of(render, x0 + 30, 40), light, 10));
    CHECK(near(pixel_of(render, x0 + 70, 40), blue, 10));
    CHECK(near(pixel_of(render, x0 + 30, 80), blue, 10));
    CHECK(near(pixel_of(render, x0 + 70, 80), light, 10));
  }

  // Titles: dark text at the top left of each half, where there was only background.
  auto dark_top_left = [&](const RgbImage& image, int x0) {
    int dark = 0;
    for (int y = 0; y < 25; ++y)
      for (int x = x0; x < x0 + 60; ++x) {
        const Rgb p = pixel_of(image, x, y);
        dark += p[0] < 100 && p[1] < 100 && p[2] < 100;
      }
    return dark;
  };
  options.height = 240;
  options.width = 400;
  io::render_textured_png(path, {textured_quad(1.0, {0.0, 0.0, 0.0}), textured_quad(6.0, {40.0, -25.0, 3.0})},
                          checker, options);
  const RgbImage untitled = decode_png_file(path);
  options.titles = {"A: a.obj", "B: b.obj"};
  io::render_textured_png(path, {textured_quad(1.0, {0.0, 0.0, 0.0}), textured_quad(6.0, {40.0, -25.0, 3.0})},
                          checker, options);
  const RgbImage titled = decode_png_file(path);
  for (int x0 : {0, 200}) {
    INFO("half at " << x0);
    CHECK(dark_top_left(untitled, x0) == 0);
    CHECK(dark_top_left(titled, x0) > 10);
  }
  options.titles = {"only one"};
  CHECK_THROWS_AS(io::render_textured_png(path, {textured_quad(1.0, {0.0, 0.0, 0.0}), textured_quad(1.0, {3.0, 0.0, 0.0})},
                                          checker, options),
                  std::invalid_argument);
}

TEST_CASE("render_textured_png: unwritable path throws runtime_error naming the path",
          "[render]") {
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
    io::render_textured_png(path, {textured_quad(1.0, {0.0, 0.0, 0.0})},
                                   io::checkerboard_image(8, 2), options);
    FAIL("expected std::runtime_error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
  CHECK(fs::is_empty(dir.path()));
}
