// Tests for embed::read_polygon_soup: every format and variant it accepts,
// every user error it must name, and robustness against truncated or
// corrupted files (run these under ASan/UBSan to catch out-of-bounds reads).
#include "embed/errors.hpp"
#include "embed/polygon_soup.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using embed::InputError;
using embed::PolygonSoup;
using embed::read_polygon_soup;

/// A fresh directory under the system temporary directory, removed afterwards.
class TempDir {
public:
  TempDir() {
    std::random_device rd;
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    for (int attempt = 0;; ++attempt) {
      dir_ = fs::temp_directory_path() /
             ("le_read_polygon_soup_" + std::to_string(stamp) + "_" + std::to_string(rd()) + "_" + std::to_string(attempt));
      if (fs::create_directory(dir_)) break;
    }
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Writes `bytes` to `name` inside the directory and returns its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    const fs::path p = dir_ / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    REQUIRE(out.good());
    return p.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

private:
  fs::path dir_;
};

/// The InputError message for reading `path`, or "" if it reads fine. Any
/// other exception escapes and fails the test.
std::string error_of(const std::string& path) {
  try {
    read_polygon_soup(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Appends `v` to `out` in the requested byte order.
template <class T>
void put(std::string& out, T v, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  const bool host_big = first == 0;
  if (host_big != big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

/// Appends the number `v` stored as PLY type `type`.
void put_as(std::string& out, const std::string& type, double v, bool big) {
  if (type == "char" || type == "int8") put(out, static_cast<std::int8_t>(v), big);
  else if (type == "uchar" || type == "uint8") put(out, static_cast<std::uint8_t>(v), big);
  else if (type == "short" || type == "int16") put(out, static_cast<std::int16_t>(v), big);
  else if (type == "ushort" || type == "uint16") put(out, static_cast<std::uint16_t>(v), big);
  else if (type == "int" || type == "int32") put(out, static_cast<std::int32_t>(v), big);
  else if (type == "uint" || type == "uint32") put(out, static_cast<std::uint32_t>(v), big);
  else if (type == "float" || type == "float32") put(out, static_cast<float>(v), big);
  else if (type == "double" || type == "float64") put(out, v, big);
  else FAIL("unknown type " << type);
}

// A unit cube: 8 corners, 12 outward-facing triangles.
const double kCube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kCubeTris[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                              {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};

std::string cube_stl_ascii() {
  std::string s = "solid cube\n";
  for (const auto& t : kCubeTris) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (int c : t)
      s += "      vertex " + std::to_string(kCube[c][0]) + " " + std::to_string(kCube[c][1]) + " " +
           std::to_string(kCube[c][2]) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid cube\n";
}

std::string cube_stl_binary(const std::string& header_text, std::uint32_t declared = 12) {
  std::string s = header_text;
  s.resize(80, ' ');
  put(s, declared, false);
  for (const auto& t : kCubeTris) {
    for (int k = 0; k < 3; ++k) put(s, 0.0f, false);
    for (int c : t)
      for (int d = 0; d < 3; ++d) put(s, static_cast<float>(kCube[c][d]), false);
    put(s, std::uint16_t{0}, false);
  }
  return s;
}

/// Every face corner of `soup` sits on a cube corner, and the 12 triangles
/// are the cube's, up to vertex numbering.
void check_is_cube(const PolygonSoup& soup) {
  REQUIRE(soup.points.size() == 8);
  REQUIRE(soup.faces.size() == 12);
  for (std::size_t f = 0; f < 12; ++f) {
    REQUIRE(soup.faces[f].size() == 3);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = soup.points[soup.faces[f][k]];
      const double* q = kCube[kCubeTris[f][k]];
      CHECK(p == Eigen::Vector3d(q[0], q[1], q[2]));
    }
  }
}

// A binary PLY tetrahedron whose vertex coordinates use `xyz_type` and whose
// face lists use `count_type`/`index_type`, with extra elements and
// properties that must be skipped.
std::string tetra_ply_binary(const std::string& xyz_type, const std::string& count_type, const std::string& index_type,
                             bool big) {
  std::string s = "ply\nformat ";
  s += big ? "binary_big_endian" : "binary_little_endian";
  s += " 1.0\ncomment made by a test\nobj_info nothing\n"
       "element material 2\nproperty uchar red\nproperty list uchar float weights\n"
       "element vertex 4\nproperty " +
       xyz_type + " x\nproperty float nx\nproperty " + xyz_type + " y\nproperty list ushort int junk\nproperty " +
       xyz_type + " z\nproperty uchar red\nproperty double quality\n"
       "element face 4\nproperty uchar flags\nproperty list " +
       count_type + " " + index_type + " vertex_indices\nproperty list uchar float texcoord\n" +
       "element edge 3\nproperty int vertex1\nproperty int vertex2\n"
       "end_header\n";
  // material: red, weights list
  for (int m = 0; m < 2; ++m) {
    put_as(s, "uchar", 7, big);
    put_as(s, "uchar", 2, big);
    put_as(s, "float", 0.5, big);
    put_as(s, "float", 0.25, big);
  }
  const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  for (const auto& p : v) {
    put_as(s, xyz_type, p[0], big);
    put_as(s, "float", -1.0, big);
    put_as(s, xyz_type, p[1], big);
    put_as(s, "ushort", 3, big);
    for (int k = 0; k < 3; ++k) put_as(s, "int", 99, big);
    put_as(s, xyz_type, p[2], big);
    put_as(s, "uchar", 255, big);
    put_as(s, "double", 0.125, big);
  }
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const auto& t : f) {
    put_as(s, "uchar", 1, big);
    put_as(s, count_type, 3, big);
    for (int i : t) put_as(s, index_type, i, big);
    put_as(s, "uchar", 2, big);
    put_as(s, "float", 0.0, big);
    put_as(s, "float", 1.0, big);
  }
  for (int e = 0; e < 3; ++e) {
    put_as(s, "int", e, big);
    put_as(s, "int", e + 1, big);
  }
  return s;
}

void check_is_tetra(const PolygonSoup& soup) {
  REQUIRE(soup.points.size() == 4);
  CHECK(soup.points[0] == Eigen::Vector3d(0, 0, 0));
  CHECK(soup.points[1] == Eigen::Vector3d(1, 0, 0));
  CHECK(soup.points[2] == Eigen::Vector3d(0, 2, 0));
  CHECK(soup.points[3] == Eigen::Vector3d(0, 0, 3));
  REQUIRE(soup.faces.size() == 4);
  CHECK(soup.faces[0] == std::vector<int>{0, 2, 1});
  CHECK(soup.faces[1] == std::vector<int>{0, 1, 3});
  CHECK(soup.faces[2] == std::vector<int>{1, 2, 3});
  CHECK(soup.faces[3] == std::vector<int>{0, 3, 2});
}

const char* kTetraOff =
    "OFF\n"
    "4 4 6\n"
    "0 0 0\n1 0 0\n0 2 0\n0 0 3\n"
    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

const char* kTetraObj =
    "v 0 0 0\nv 1 0 0\nv 0 2 0\nv 0 0 3\n"
    "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

const char* kTetraPlyAscii =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 2 0\n0 0 3\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

/// Reads every prefix of `bytes` and a set of corrupted copies: each must
/// either read or throw InputError (error_of lets anything else escape).
void check_survives_damage(const TempDir& dir, const std::string& name, const std::string& bytes) {
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string p = dir.write(name, bytes.substr(0, n));
    INFO(name << " truncated to " << n << " bytes");
    error_of(p);
  }
  std::mt19937 rng(12345);
  const char replacements[] = {'\0', '\xff', '9', '-', '\n', ' ', '/', 'e', '\x7f', '#'};
  for (int trial = 0; trial < 400; ++trial) {
    std::string damaged = bytes;
    const int flips = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < flips; ++k)
      damaged[rng() % damaged.size()] = (rng() % 2) ? replacements[rng() % sizeof replacements]
                                                     : static_cast<char>(rng() & 0xff);
    const std::string p = dir.write(name, damaged);
    INFO(name << " corrupted, trial " << trial);
    error_of(p);
  }
}

/// Directory of the shared read-only test data, or "" (with a warning): the
/// environment variable LE_SHARED_DATA (relative paths from the source dir),
/// else the build's LE_SHARED_DATA definition, else <source>/../shared/data.
std::string shared_data_dir() {
#ifdef LE_SOURCE_DIR
#ifdef LE_SHARED_DATA
  fs::path dir = fs::path(LE_SHARED_DATA);
#else
  fs::path dir = fs::path(LE_SOURCE_DIR) / ".." / "shared" / "data";
#endif
  if (const char* env = std::getenv("LE_SHARED_DATA"); env && *env) {
    dir = fs::path(env);
    if (dir.is_relative()) dir = fs::path(LE_SOURCE_DIR) / dir;
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    WARN("shared test data not found at " << dir.string() << "; skipping");
    return "";
  }
  return dir.string();
#else
  WARN("LE_SOURCE_DIR not defined; skipping tests on shared data");
  return "";
#endif
}

/// Path of a shared data file, or "" (with a warning) when it is absent.
std::string shared_file(const std::string& relative) {
  const std::string dir = shared_data_dir();
  if (dir.empty()) return "";
  const fs::path p = fs::path(dir) / relative;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    WARN("shared test file " << p.string() << " not found; skipping");
    return "";
  }
  return p.string();
}

}  // namespace

// ---------------------------------------------------------------------------
// OBJ

TEST_CASE("read_polygon_soup: OBJ with every face token form and ignored records", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("mesh.obj",
                                  "# a comment\n"
                                  "mtllib mesh.mtl\n"
                                  "o thing\n"
                                  "\n"
                                  "v 0 0 0\n"
                                  "v 1.5 0 0 1.0\n"            // w component
                                  "v 0 2e0 0 0.1 0.2 0.3\n"    // vertex colour
                                  "v +0 0 -3.25   \n"
                                  "vt 0.5 0.5\nvn 0 0 1\n"
                                  "g group\ns 1\nusemtl red\n"
                                  "   \t\n"
                                  "f 1 3 2\n"
                                  "f 1/1 2/1 4/1\n"
                                  "f 2//1 3//1 4//1 # trailing comment\n"
                                  "f 1/1/1 4/1/1 3/1/1 2/1/1\n"
                                  "l 1 2\n");
  const PolygonSoup soup = read_polygon_soup(p);
  CHECK(soup.source == p);
  REQUIRE(soup.points.size() == 4);
  CHECK(soup.points[1] == Eigen::Vector3d(1.5, 0, 0));
  CHECK(soup.points[2] == Eigen::Vector3d(0, 2, 0));
  CHECK(soup.points[3] == Eigen::Vector3d(0, 0, -3.25));
  REQUIRE(soup.faces.size() == 4);
  CHECK(soup.faces[0] == std::vector<int>{0, 2, 1});
  CHECK(soup.faces[1] == std::vector<int>{0, 1, 3});
  CHECK(soup.faces[2] == std::vector<int>{1, 2, 3});
  CHECK(soup.faces[3] == std::vector<int>{0, 3, 2, 1});
}

TEST_CASE("read_polygon_soup: OBJ with CRLF line endings and upper-case extension", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("MESH.OBJ", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n");
  const PolygonSoup soup = read_polygon_soup(p);
  CHECK(soup.points.size() == 3);
  REQUIRE(soup.faces.size() == 1);
  CHECK(soup.faces[0] == std::vector<int>{0, 1, 2});
}

TEST_CASE("read_polygon_soup: OBJ negative indices are relative to the vertices so far", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("neg.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                  "f -3 -2 -1\n"
                                  "v 1 1 0\n"
                                  "f -3/1 -1/1 -2/1\n"
                                  "f 1 -2//5 4\n");
  const PolygonSoup soup = read_polygon_soup(p);
  REQUIRE(soup.faces.size() == 3);
  CHECK(soup.faces[0] == std::vector<int>{0, 1, 2});
  CHECK(soup.faces[1] == std::vector<int>{1, 3, 2});
  CHECK(soup.faces[2] == std::vector<int>{0, 2, 3});
}

TEST_CASE("read_polygon_soup: OBJ faces may refer to vertices defined later", "[embed][io]") {
  TempDir dir;
  const PolygonSoup soup = read_polygon_soup(dir.write("fwd.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
  REQUIRE(soup.faces.size() == 1);
  CHECK(soup.faces[0] == std::vector<int>{0, 1, 2});
}

TEST_CASE("read_polygon_soup: OBJ errors name the line", "[embed][io]") {
  TempDir dir;
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 2 2\n";  // 5 vertices, lines 1-5
  SECTION("face with two vertices") {
    const std::string p = dir.write("a.obj", head + "f 1 2 3\nf 1 2\n");
    CHECK(error_of(p) == p + ": line 7: face has 2 vertices (at least 3 needed)");
  }
  SECTION("face with no vertices") {
    const std::string p = dir.write("a.obj", head + "f\n");
    CHECK_THAT(error_of(p), Contains("line 6: face has 0 vertices"));
  }
  SECTION("index past the end of the file's vertices") {
    const std::string p = dir.write("a.obj", head + "f 1 2 3\n\n# c\n\n\n\nf 1 2 7\n");
    CHECK(error_of(p) == p + ": line 12: face index 7 out of range (file has 5 vertices)");
  }
  SECTION("negative index before the first vertex") {
    const std::string p = dir.write("a.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n");
    CHECK_THAT(error_of(p), Contains("line 3: face index -3 out of range"));
  }
  SECTION("index zero") {
    const std::string p = dir.write("a.obj", head + "f 0 1 2\n");
    CHECK_THAT(error_of(p), Contains("line 6: face index 0 is invalid"));
  }
  SECTION("garbage index") {
    const std::string p = dir.write("a.obj", head + "f 1 2 x3\n");
    CHECK_THAT(error_of(p), Contains("line 6: invalid face index 'x3'"));
  }
  SECTION("huge index") {
    const std::string p = dir.write("a.obj", head + "f 1 2 99999999999999999999999\n");
    CHECK_THAT(error_of(p), Contains("line 6:"));
  }
  SECTION("vertex with two coordinates") {
    const std::string p = dir.write("a.obj", head + "v 1 2\nf 1 2 3\n");
    CHECK_THAT(error_of(p), Contains("line 6: vertex 5 needs 3 coordinates"));
  }
  SECTION("vertex with a bad number") {
    const std::string p = dir.write("a.obj", head + "v 1 2 3.0.0\nf 1 2 3\n");
    CHECK_THAT(error_of(p), Contains("line 6: invalid number '3.0.0'"));
  }
}

TEST_CASE("read_polygon_soup: OBJ non-finite coordinates name the vertex", "[embed][io]") {
  TempDir dir;
  const std::string bad = GENERATE(as<std::string>{}, "nan", "inf", "-inf", "1e999");
  const std::string p = dir.write("nan.obj", "v 0 0 0\nv 1 " + bad + " 0\nv 0 1 0\nf 1 2 3\n");
  CHECK(error_of(p) == p + ": line 2: vertex 1 has a non-finite coordinate");
}

TEST_CASE("read_polygon_soup: OBJ without faces is refused", "[embed][io]") {
  TempDir dir;
  const std::string text = GENERATE(as<std::string>{}, "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "# only a comment\n", "\n\n  \n");
  const std::string p = dir.write("empty.obj", text);
  CHECK(error_of(p) == p + ": contains no faces");
}

// ---------------------------------------------------------------------------
// OFF

TEST_CASE("read_polygon_soup: OFF tetrahedron", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("tet.off", kTetraOff);
  const PolygonSoup soup = read_polygon_soup(p);
  CHECK(soup.source == p);
  check_is_tetra(soup);
}

TEST_CASE("read_polygon_soup: OFF header variants", "[embed][io]") {
  TempDir dir;
  SECTION("header and counts on one line, comments anywhere") {
    const std::string p = dir.write("a.off",
                                    "# leading comment\n\n"
                                    "OFF 4 4 0 # counts\n"
                                    "# vertices follow\n"
                                    "0 0 0\n1 0 0 # inline\n\n0 2 0\n0 0 3\n"
                                    "# faces follow\n"
                                    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n# end\n");
    check_is_tetra(read_polygon_soup(p));
  }
  SECTION("counts after a comment line") {
    const std::string p = dir.write("a.off",
                                    "OFF\n# comment\n4 4 0\n0 0 0\n1 0 0\n0 2 0\n0 0 3\n"
                                    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
    check_is_tetra(read_polygon_soup(p));
  }
  SECTION("SHREC style: non-zero edge count") {
    const std::string p = dir.write("a.off",
                                    "OFF\n4 4 6\n0 0 0\n1 0 0\n0 2 0\n0 0 3\n"
                                    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
    check_is_tetra(read_polygon_soup(p));
  }
  SECTION("edge count omitted") {
    const std::string p = dir.write("a.off",
                                    "OFF\n4 4\n0 0 0\n1 0 0\n0 2 0\n0 0 3\n"
                                    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
    check_is_tetra(read_polygon_soup(p));
  }
  SECTION("COFF with RGBA vertex colours and coloured faces") {
    const std::string p = dir.write("a.off",
                                    "COFF\n4 4 6\n"
                                    "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 2 0 0 0 255 255\n0 0 3 9 9 9 9\n"
                                    "3 0 2 1 1.0 0.0 0.0\n3 0 1 3 0 1 0 1\n3 1 2 3 5 5 5\n3 0 3 2\n");
    check_is_tetra(read_polygon_soup(p));
  }
  SECTION("NOFF with vertex normals") {
    const std::string p = dir.write("a.off",
                                    "NOFF\n4 4 0\n"
                                    "0 0 0 0 0 1\n1 0 0 0 0 1\n0 2 0 0 0 1\n0 0 3 0 0 1\n"
                                    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
    check_is_tetra(read_polygon_soup(p));
  }
  SECTION("polygon faces") {
    const std::string p = dir.write("a.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n4 0 1 2 3\n3 1 4 2\n");
    const PolygonSoup soup = read_polygon_soup(p);
    REQUIRE(soup.faces.size() == 2);
    CHECK(soup.faces[0] == std::vector<int>{0, 1, 2, 3});
    CHECK(soup.faces[1] == std::vector<int>{1, 4, 2});
  }
}

TEST_CASE("read_polygon_soup: OFF errors", "[embed][io]") {
  TempDir dir;
  SECTION("fewer vertices than declared") {
    const std::string p = dir.write("a.off", "OFF\n5 1 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n");
    // the face line is read as a vertex, then the data ends
    CHECK(error_of(p) == p + ": file ends after 4 of 5 vertices");
  }
  SECTION("fewer faces than declared") {
    const std::string p = dir.write("a.off", "OFF\n3 3 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n3 0 1 2\n");
    CHECK(error_of(p) == p + ": file ends after 2 of 3 faces");
  }
  SECTION("counts that the file cannot hold are refused before reading") {
    const std::string p = dir.write("a.off", "OFF\n100000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    CHECK_THAT(error_of(p), Contains("line 2: header declares 100000000 vertices and 1 faces, more than"));
  }
  SECTION("absurd counts") {
    const std::string p = dir.write("a.off", "OFF\n1000000000000 1000000000000 0\n0 0 0\n");
    CHECK_THAT(error_of(p), Contains("invalid vertex count '1000000000000'"));
  }
  SECTION("negative count") {
    const std::string p = dir.write("a.off", "OFF\n3 -1 0\n0 0 0\n1 0 0\n0 1 0\n");
    CHECK_THAT(error_of(p), Contains("invalid face count '-1'"));
  }
  SECTION("face index out of range") {
    const std::string p = dir.write("a.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n");
    CHECK(error_of(p) == p + ": line 7: face index 7 out of range (file has 3 vertices)");
  }
  SECTION("negative face index") {
    const std::string p = dir.write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
    CHECK_THAT(error_of(p), Contains("line 6: face index -1 out of range"));
  }
  SECTION("face with two vertices") {
    const std::string p = dir.write("a.off", "OFF\n3 1 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0 1 0\n2 0 1\n");
    CHECK_THAT(error_of(p), Contains("line 6: face 0 has 2 vertices (at least 3 needed)"));
  }
  SECTION("face with fewer indices than its count") {
    const std::string p = dir.write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n");
    CHECK_THAT(error_of(p), Contains("line 6: face 0 lists 4 vertices but only 3 indices follow"));
  }
  SECTION("face claiming an absurd vertex count") {
    const std::string p = dir.write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n999999999999 0 1 2\n");
    CHECK_THAT(error_of(p), Contains("line 6: face 0 lists 999999999999 vertices but only 3 indices follow"));
  }
  SECTION("vertex with two coordinates") {
    const std::string p = dir.write("a.off", "OFF\n3 1 0\n0.0 0.0 0.0\n1.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n");
    CHECK_THAT(error_of(p), Contains("line 4: vertex 1 has fewer than 3 coordinates"));
  }
  SECTION("non-finite coordinate") {
    const std::string p = dir.write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 NaN 0\n3 0 1 2\n");
    CHECK(error_of(p) == p + ": line 5: vertex 2 has a non-finite coordinate");
  }
  SECTION("no faces") {
    const std::string p = dir.write("a.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
    CHECK(error_of(p) == p + ": contains no faces");
  }
  SECTION("not an OFF file") {
    const std::string p = dir.write("a.off", "ply\nformat ascii 1.0\n");
    CHECK_THAT(error_of(p), Contains("line 1: expected an OFF header, found 'ply'"));
  }
  SECTION("binary OFF") {
    const std::string p = dir.write("a.off", std::string("OFF BINARY\n\0\0\0\3", 15));
    CHECK_THAT(error_of(p), Contains("binary OFF is not supported"));
  }
}

// ---------------------------------------------------------------------------
// PLY

TEST_CASE("read_polygon_soup: PLY ascii with extra properties and elements", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("a.ply",
                                  "ply\r\n"
                                  "format ascii 1.0\r\n"
                                  "comment exported by hand\r\n"
                                  "obj_info a tetrahedron\r\n"
                                  "element material 1\r\n"
                                  "property list uchar float weights\r\n"
                                  "property uchar red\r\n"
                                  "element vertex 4\r\n"
                                  "property double nx\r\n"
                                  "property float x\r\n"
                                  "property list uchar int junk\r\n"
                                  "property float y\r\n"
                                  "property float z\r\n"
                                  "property uchar red\r\n"
                                  "element face 4\r\n"
                                  "property uchar flags\r\n"
                                  "property list uchar uint vertex_index\r\n"
                                  "element edge 2\r\n"
                                  "property int vertex1\r\n"
                                  "property int vertex2\r\n"
                                  "end_header\r\n"
                                  "3 0.1 0.2 0.3 7\r\n"
                                  "9 0 2 5 6 0 0 255\r\n"
                                  "9 1 0 0 0 255\r\n"
                                  "9 0 1 7 2 0 255\r\n"
                                  "9 0 0 0 3 255\r\n"
                                  "0 3 0 2 1\r\n0 3 0 1 3\r\n0 3 1 2 3\r\n0 3 0 3 2\r\n"
                                  "0 1\r\n1 2\r\n");
  check_is_tetra(read_polygon_soup(p));
}

TEST_CASE("read_polygon_soup: PLY binary with every scalar type for x y z", "[embed][io]") {
  TempDir dir;
  const std::string type = GENERATE(as<std::string>{}, "char", "uchar", "short", "ushort", "int", "uint", "float",
                                    "double", "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32",
                                    "float64");
  const bool big = GENERATE(false, true);
  INFO("type " << type << (big ? " big endian" : " little endian"));
  const std::string p = dir.write("a.ply", tetra_ply_binary(type, "uchar", "int", big));
  check_is_tetra(read_polygon_soup(p));
}

TEST_CASE("read_polygon_soup: PLY binary with any list count and index types", "[embed][io]") {
  TempDir dir;
  const std::string count_type = GENERATE(as<std::string>{}, "uchar", "char", "ushort", "int", "uint32", "float");
  const std::string index_type = GENERATE(as<std::string>{}, "int", "uint", "short", "ushort", "uchar", "int32",
                                          "double");
  const bool big = GENERATE(false, true);
  INFO(count_type << " " << index_type << (big ? " big endian" : " little endian"));
  check_is_tetra(read_polygon_soup(dir.write("a.ply", tetra_ply_binary("float", count_type, index_type, big))));
}

TEST_CASE("read_polygon_soup: PLY big-endian bytes are decoded as big-endian", "[embed][io]") {
  // Hand-written bytes, independent of the test's own encoder.
  TempDir dir;
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const unsigned char body[] = {
      0x3f, 0x80, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,           // (1, 0, 0)
      0,    0,    0, 0, 0x40, 0, 0, 0, 0, 0, 0, 0,        // (0, 2, 0)
      0,    0,    0, 0, 0, 0, 0, 0, 0xc0, 0x40, 0, 0,     // (0, 0, -3)
      3,    0,    0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 2};       // face 0 1 2
  s.append(reinterpret_cast<const char*>(body), sizeof body);
  const PolygonSoup soup = read_polygon_soup(dir.write("be.ply", s));
  REQUIRE(soup.points.size() == 3);
  CHECK(soup.points[0] == Eigen::Vector3d(1, 0, 0));
  CHECK(soup.points[1] == Eigen::Vector3d(0, 2, 0));
  CHECK(soup.points[2] == Eigen::Vector3d(0, 0, -3));
  REQUIRE(soup.faces.size() == 1);
  CHECK(soup.faces[0] == std::vector<int>{0, 1, 2});
}

TEST_CASE("read_polygon_soup: PLY errors", "[embed][io]") {
  TempDir dir;
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto body = [](std::vector<float> xyz, std::vector<int> face) {
    std::string s;
    for (float v : xyz) put(s, v, false);
    put(s, static_cast<std::uint8_t>(face.size()), false);
    for (int i : face) put(s, i, false);
    return s;
  };
  const std::vector<float> tri = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  SECTION("the valid file reads") {
    CHECK(error_of(dir.write("a.ply", header + body(tri, {0, 1, 2}))).empty());
  }
  SECTION("header promises more vertices than exist (binary)") {
    std::string h = header;
    h.replace(h.find("vertex 3"), 8, "vertex 5");
    const std::string p = dir.write("a.ply", h + body(tri, {0, 1, 2}));
    CHECK(error_of(p) ==
          p + ": line 3: header declares 5 entries of element vertex, more than the 49 bytes after the header can hold");
  }
  SECTION("header promises more vertices than exist (ascii)") {
    const std::string p = dir.write("a.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n");
    CHECK(error_of(p) == p + ": file ends inside element vertex 4");
  }
  SECTION("header promises more faces than exist (binary)") {
    std::string h = header;
    h.replace(h.find("face 1"), 6, "face 2");
    const std::string p = dir.write("a.ply", h + body(tri, {0, 1, 2}));
    CHECK_THAT(error_of(p), Contains("file ends inside element face 1"));
  }
  SECTION("header promises more elements than exist (ascii)") {
    const std::string p = dir.write("a.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1\n");
    CHECK(error_of(p) == p + ": file ends inside element face 1");
  }
  SECTION("absurd element count") {
    std::string h = header;
    h.replace(h.find("vertex 3"), 8, "vertex 1000000000000");
    const std::string p = dir.write("a.ply", h + body(tri, {0, 1, 2}));
    CHECK_THAT(error_of(p), Contains("line 3: too many entries in element vertex"));
  }
  SECTION("count the file cannot hold is refused before reading") {
    std::string h = header;
    h.replace(h.find("vertex 3"), 8, "vertex 100000000");
    const std::string p = dir.write("a.ply", h + body(tri, {0, 1, 2}));
    CHECK_THAT(error_of(p), Contains("line 3: header declares 100000000 entries of element vertex, more than"));
  }
  SECTION("huge count of an unused element") {
    std::string h = header;
    h.replace(h.find("end_header"), 10, "element edge 18446744073709551615\nproperty int a\nend_header");
    const std::string p = dir.write("a.ply", h + body(tri, {0, 1, 2}));
    CHECK_THAT(error_of(p), Contains("header declares 18446744073709551615 entries of element edge"));
  }
  SECTION("list length larger than the file") {
    std::string b = body(tri, {0, 1, 2});
    b[36] = static_cast<char>(200);  // the face's list length
    const std::string p = dir.write("a.ply", header + b);
    CHECK_THAT(error_of(p), Contains("file ends inside element face 0"));
  }
  SECTION("face index out of range") {
    const std::string p = dir.write("a.ply", header + body(tri, {0, 1, 3}));
    CHECK(error_of(p) == p + ": element face 0: face index 3 out of range (file has 3 vertices)");
  }
  SECTION("negative face index") {
    const std::string p = dir.write("a.ply", header + body(tri, {0, -1, 2}));
    CHECK_THAT(error_of(p), Contains("face index -1 out of range"));
  }
  SECTION("face index out of range (ascii) names the line") {
    const std::string p = dir.write("a.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    CHECK(error_of(p) == p + ": line 13: element face 0: face index 7 out of range (file has 3 vertices)");
  }
  SECTION("face with two vertices") {
    const std::string p = dir.write("a.ply", header + body(tri, {0, 1}));
    CHECK_THAT(error_of(p), Contains("face has 2 vertices (at least 3 needed)"));
  }
  SECTION("non-finite coordinate (binary)") {
    std::vector<float> xyz = tri;
    xyz[4] = std::numeric_limits<float>::quiet_NaN();
    const std::string p = dir.write("a.ply", header + body(xyz, {0, 1, 2}));
    CHECK(error_of(p) == p + ": vertex 1 has a non-finite coordinate");
  }
  SECTION("non-finite coordinate (ascii)") {
    const std::string p = dir.write("a.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n");
    CHECK(error_of(p) == p + ": line 12: vertex 2 has a non-finite coordinate");
  }
  SECTION("bad number (ascii)") {
    const std::string p = dir.write("a.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
    CHECK_THAT(error_of(p), Contains("line 11: element vertex 1: invalid number 'zero'"));
  }
  SECTION("missing end_header") {
    const std::string p = dir.write("a.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
    CHECK(error_of(p) == p + ": PLY header has no end_header line");
  }
  SECTION("missing format") {
    const std::string p = dir.write("a.ply", "ply\nelement vertex 0\nend_header\n");
    CHECK(error_of(p) == p + ": PLY header has no format line");
  }
  SECTION("unknown format") {
    const std::string p = dir.write("a.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n");
    CHECK_THAT(error_of(p), Contains("line 2: unknown PLY format"));
  }
  SECTION("not a PLY file") {
    const std::string p = dir.write("a.ply", "OFF\n3 1 0\n");
    CHECK(error_of(p) == p + ": not a PLY file (first line is not 'ply')");
  }
  SECTION("unknown property type") {
    std::string h = header;
    h.replace(h.find("float y"), 7, "quad y");
    CHECK_THAT(error_of(dir.write("a.ply", h)), Contains("line 5: unsupported property declaration"));
  }
  SECTION("vertex without z") {
    std::string h = header;
    h.replace(h.find("float z"), 7, "float w");
    CHECK_THAT(error_of(dir.write("a.ply", h + body(tri, {0, 1, 2}))),
               Contains("line 3: vertex element has no scalar property z"));
  }
  SECTION("face without vertex_indices") {
    std::string h = header;
    h.replace(h.find("vertex_indices"), 14, "corners");
    CHECK_THAT(error_of(dir.write("a.ply", h + body(tri, {0, 1, 2}))),
               Contains("line 7: face element has no vertex_indices list property"));
  }
  SECTION("no faces") {
    const std::string p = dir.write("a.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 0\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 0 0\n0 1 0\n");
    CHECK(error_of(p) == p + ": contains no faces");
  }
  SECTION("point cloud without a face element") {
    const std::string p = dir.write("a.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
    CHECK(error_of(p) == p + ": contains no faces");
  }
}

// ---------------------------------------------------------------------------
// STL

TEST_CASE("read_polygon_soup: STL ascii merges coincident corners", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("cube.stl", cube_stl_ascii());
  const PolygonSoup soup = read_polygon_soup(p);
  CHECK(soup.source == p);
  check_is_cube(soup);
}

TEST_CASE("read_polygon_soup: STL binary merges coincident corners", "[embed][io]") {
  TempDir dir;
  check_is_cube(read_polygon_soup(dir.write("cube.stl", cube_stl_binary("binary cube"))));
}

TEST_CASE("read_polygon_soup: STL binary whose header starts with solid", "[embed][io]") {
  TempDir dir;
  check_is_cube(read_polygon_soup(dir.write("cube.stl", cube_stl_binary("solid cube exported as binary"))));
  // Padding with zero bytes instead of spaces, as many exporters do.
  std::string s = cube_stl_binary("solid x");
  std::fill(s.begin() + 7, s.begin() + 80, '\0');
  check_is_cube(read_polygon_soup(dir.write("cube0.stl", s)));
}

TEST_CASE("read_polygon_soup: STL ascii with upper-case keywords and several solids", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("two.stl",
                                  "SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\n"
                                  "ENDLOOP\nENDFACET\nENDSOLID a\n"
                                  "solid b\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
                                  "endloop\nendfacet\nendsolid b\n");
  const PolygonSoup soup = read_polygon_soup(p);
  CHECK(soup.points.size() == 4);
  REQUIRE(soup.faces.size() == 2);
  CHECK(soup.faces[0] == std::vector<int>{0, 1, 2});
  CHECK(soup.faces[1] == std::vector<int>{1, 3, 2});
}

TEST_CASE("read_polygon_soup: STL treats -0 and +0 as the same position", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("z.stl",
                                  "solid z\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                  "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
                                  "vertex -0 1 -0.0\nendloop\nendfacet\nendsolid z\n");
  CHECK(read_polygon_soup(p).points.size() == 4);
}

TEST_CASE("read_polygon_soup: STL errors", "[embed][io]") {
  TempDir dir;
  SECTION("binary triangle count larger than the file") {
    const std::string p = dir.write("a.stl", cube_stl_binary("cube", 13));
    CHECK(error_of(p) == p + ": binary STL header declares 13 triangles but the file holds only 12");
  }
  SECTION("binary triangle count larger than the file, header starting with solid") {
    std::string s = cube_stl_binary("solid cube", 4000000000u);
    std::fill(s.begin() + 10, s.begin() + 80, '\0');
    const std::string p = dir.write("a.stl", s);
    CHECK(error_of(p) == p + ": binary STL header declares 4000000000 triangles but the file holds only 12");
  }
  SECTION("binary file shorter than its header") {
    const std::string p = dir.write("a.stl", std::string("\x01\x02\x03", 3));
    CHECK_THAT(error_of(p), Contains("too short for a binary STL"));
  }
  SECTION("binary with no triangles") {
    const std::string p = dir.write("a.stl", cube_stl_binary("none", 0).substr(0, 84));
    CHECK(error_of(p) == p + ": contains no faces");
  }
  SECTION("binary non-finite coordinate") {
    std::string s = cube_stl_binary("cube");
    const float inf = std::numeric_limits<float>::infinity();
    std::memcpy(&s[84 + 50 * 2 + 12 + 12 + 4], &inf, 4);  // triangle 2, corner 1, y
    const std::string p = dir.write("a.stl", s);
    CHECK(error_of(p) == p + ": triangle 2 corner 1 has a non-finite coordinate");
  }
  SECTION("ascii without facets") {
    const std::string p = dir.write("a.stl", "solid empty\nendsolid empty\n");
    CHECK(error_of(p) == p + ": contains no faces");
  }
  SECTION("ascii truncated inside a facet") {
    std::string s = cube_stl_ascii();
    s.resize(s.size() / 2);
    s.resize(s.rfind("vertex"));
    CHECK_THAT(error_of(dir.write("a.stl", s)), Contains("expected 'vertex' or 'endloop', found end of file"));
  }
  SECTION("ascii with a bad keyword names the line") {
    const std::string p = dir.write("a.stl",
                                    "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                    "vertx 0 1 0\nendloop\nendfacet\nendsolid a\n");
    CHECK(error_of(p) == p + ": line 6: expected 'vertex' or 'endloop', found 'vertx'");
  }
  SECTION("ascii non-finite coordinate") {
    const std::string p = dir.write("a.stl",
                                    "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                    "vertex 0 nan 0\nendloop\nendfacet\nendsolid a\n");
    CHECK(error_of(p) == p + ": line 6: facet 0 corner 2 has a non-finite coordinate");
  }
  SECTION("ascii facet with two corners") {
    const std::string p = dir.write("a.stl",
                                    "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                    "endloop\nendfacet\nendsolid a\n");
    CHECK_THAT(error_of(p), Contains("line 6: facet 0 has 2 vertices (at least 3 needed)"));
  }
}

// ---------------------------------------------------------------------------
// Problems common to all formats

TEST_CASE("read_polygon_soup: empty, missing and non-regular files", "[embed][io]") {
  TempDir dir;
  const std::string ext = GENERATE(as<std::string>{}, ".obj", ".off", ".ply", ".stl");
  SECTION("file of 0 bytes") {
    const std::string p = dir.write("empty" + ext, "");
    CHECK(error_of(p) == p + ": contains no faces (the file is empty)");
  }
  SECTION("missing file") {
    const std::string p = dir.path("missing" + ext);
    CHECK(error_of(p) == p + ": cannot open file (no such file)");
  }
  SECTION("directory") {
    const std::string p = dir.path("folder" + ext);
    fs::create_directory(p);
    CHECK(error_of(p) == p + ": is a directory, not a file");
  }
  SECTION("whitespace only") {
    const std::string p = dir.write("blank" + ext, "\n\n   \n");
    CHECK_THAT(error_of(p), Contains(p + ": "));
  }
}

TEST_CASE("read_polygon_soup: unknown extension", "[embed][io]") {
  TempDir dir;
  const std::string p = dir.write("mesh.xyz", kTetraObj);
  CHECK(error_of(p) == p + ": unsupported file extension '.xyz' (expected .obj, .off, .ply or .stl)");
  const std::string q = dir.write("mesh", kTetraObj);
  CHECK_THAT(error_of(q), Contains("has no file extension"));
}

TEST_CASE("read_polygon_soup: truncated or corrupted files never crash", "[embed][io][robustness]") {
  TempDir dir;
  check_survives_damage(dir, "a.obj", kTetraObj);
  check_survives_damage(dir, "a.off", kTetraOff);
  check_survives_damage(dir, "a.off",
                        "COFF 4 4 6\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 2 0 1 1 1 1\n0 0 3 1 1 1 1\n"
                        "3 0 2 1 1 0 0\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  check_survives_damage(dir, "a.ply", kTetraPlyAscii);
  check_survives_damage(dir, "a.ply", tetra_ply_binary("float", "uchar", "int", false));
  check_survives_damage(dir, "a.ply", tetra_ply_binary("double", "ushort", "uint", true));
  check_survives_damage(dir, "a.stl", cube_stl_ascii());
  check_survives_damage(dir, "a.stl", cube_stl_binary("solid but binary"));
}

TEST_CASE("read_polygon_soup: random bytes are refused cleanly", "[embed][io][robustness]") {
  TempDir dir;
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 200; ++trial) {
    std::string junk(1 + rng() % 600, '\0');
    for (char& c : junk) c = static_cast<char>(rng() & 0xff);
    for (const char* ext : {".obj", ".off", ".ply", ".stl"}) {
      INFO("trial " << trial << " " << ext);
      error_of(dir.write(std::string("junk") + ext, junk));
    }
  }
}

TEST_CASE("read_polygon_soup: formats agree on the same mesh", "[embed][io]") {
  TempDir dir;
  check_is_tetra(read_polygon_soup(dir.write("t.obj", kTetraObj)));
  check_is_tetra(read_polygon_soup(dir.write("t.off", kTetraOff)));
  check_is_tetra(read_polygon_soup(dir.write("t.ply", kTetraPlyAscii)));
}

TEST_CASE("read_polygon_soup: a large binary STL reads quickly", "[embed][io][slow]") {
  // A 400 x 400 grid of squares (320k triangles, 160k shared vertices): the
  // merge must stay linear.
  TempDir dir;
  const int n = 400;
  std::string s(80, ' ');
  put(s, static_cast<std::uint32_t>(2 * n * n), false);
  auto corner = [&](int i, int j) {
    put(s, static_cast<float>(i), false);
    put(s, static_cast<float>(j), false);
    put(s, static_cast<float>((i * j) % 7), false);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < 3; ++k) put(s, 0.0f, false);
      corner(i, j), corner(i + 1, j), corner(i + 1, j + 1);
      put(s, std::uint16_t{0}, false);
      for (int k = 0; k < 3; ++k) put(s, 0.0f, false);
      corner(i, j), corner(i + 1, j + 1), corner(i, j + 1);
      put(s, std::uint16_t{0}, false);
    }
  const PolygonSoup soup = read_polygon_soup(dir.write("grid.stl", s));
  CHECK(soup.points.size() == static_cast<std::size_t>((n + 1) * (n + 1)));
  CHECK(soup.faces.size() == static_cast<std::size_t>(2 * n * n));
}

// ---------------------------------------------------------------------------
// Real files from the shared test data

TEST_CASE("read_polygon_soup: geometry-central STL box, ascii and binary agree", "[embed][io][data]") {
  const std::string ascii = shared_file("github-geometry-central/test/assets/stl_box_ascii.stl");
  const std::string binary = shared_file("github-geometry-central/test/assets/stl_box_binary.stl");
  if (ascii.empty() || binary.empty()) return;
  const PolygonSoup a = read_polygon_soup(ascii);
  const PolygonSoup b = read_polygon_soup(binary);
  CHECK(a.points.size() == 8);
  CHECK(a.faces.size() == 12);
  CHECK(a.points.size() == b.points.size());
  CHECK(a.faces.size() == b.faces.size());
  // Same corners in the same order (both files list the same facets).
  REQUIRE(a.faces.size() == b.faces.size());
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    for (std::size_t k = 0; k < 3; ++k)
      CHECK((a.points[a.faces[f][k]] - b.points[b.faces[f][k]]).norm() < 1e-5);
}

TEST_CASE("read_polygon_soup: geometry-central binary PLY meshes", "[embed][io][data]") {
  struct Expected {
    const char* file;
    std::size_t vertices, faces;
  };
  for (const Expected& e : {Expected{"spot.ply", 2930, 5856}, Expected{"fox.ply", 313, 622},
                            Expected{"sphere_small.ply", 162, 320}}) {
    const std::string p = shared_file(std::string("github-geometry-central/test/assets/") + e.file);
    if (p.empty()) continue;
    INFO(p);
    const PolygonSoup soup = read_polygon_soup(p);
    CHECK(soup.source == p);
    CHECK(soup.points.size() == e.vertices);
    CHECK(soup.faces.size() == e.faces);
    for (const auto& f : soup.faces) CHECK(f.size() == 3);
  }
}

TEST_CASE("read_polygon_soup: OFF files with non-zero edge counts", "[embed][io][data]") {
  struct Expected {
    const char* file;
    std::size_t vertices, faces;
  };
  for (const Expected& e : {Expected{"github-libigl-tutorial-data/cow.off", 2762, 5520},
                            Expected{"github-libigl-tutorial-data/decimated-knight.off", 502, 1000},
                            Expected{"github-pmp-data/off/hemisphere.off", 1861, 3600}}) {
    const std::string p = shared_file(e.file);
    if (p.empty()) continue;
    INFO(p);
    const PolygonSoup soup = read_polygon_soup(p);
    CHECK(soup.points.size() == e.vertices);
    CHECK(soup.faces.size() == e.faces);
  }
}

TEST_CASE("read_polygon_soup: geometry-central OBJ polygons", "[embed][io][data]") {
  const std::string p = shared_file("github-geometry-central/test/assets/dodecahedron_poly.obj");
  if (p.empty()) return;
  const PolygonSoup soup = read_polygon_soup(p);
  CHECK(soup.points.size() == 20);
  REQUIRE(soup.faces.size() == 12);
  for (const auto& f : soup.faces) CHECK(f.size() == 5);
}

TEST_CASE("read_polygon_soup: every shared mesh file reads", "[embed][io][data][slow]") {
  const std::string dir = shared_data_dir();
  if (dir.empty()) return;
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl") continue;
    ++files;
    INFO(entry.path().string());
    const std::string error = error_of(entry.path().string());
    CHECK(error.empty());
  }
  CHECK(files > 0);
}
