#pragma once
// Helpers of the reader tests (test_read_polygon_soup.cpp and
// test_read_stl_and_files.cpp): a temporary directory, the message of a
// refused file, bytes in either order, reference meshes in every format and
// the shared data files.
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
inline std::string error_of(const std::string& path) {
  try {
    read_polygon_soup(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Appends `v` to `out` in the requested byte order.
template <class T>
inline void put(std::string& out, T v, bool big_endian) {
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
inline void put_as(std::string& out, const std::string& type, double v, bool big) {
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

inline std::string cube_stl_ascii() {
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

inline std::string cube_stl_binary(const std::string& header_text, std::uint32_t declared = 12) {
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
inline void check_is_cube(const PolygonSoup& soup) {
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
inline std::string tetra_ply_binary(const std::string& xyz_type, const std::string& count_type,
                                    const std::string& index_type, bool big) {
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

inline void check_is_tetra(const PolygonSoup& soup) {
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

constexpr const char* kTetraOff =
    "OFF\n"
    "4 4 6\n"
    "0 0 0\n1 0 0\n0 2 0\n0 0 3\n"
    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

constexpr const char* kTetraObj =
    "v 0 0 0\nv 1 0 0\nv 0 2 0\nv 0 0 3\n"
    "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

constexpr const char* kTetraPlyAscii =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 2 0\n0 0 3\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

/// Reads every prefix of `bytes` and a set of corrupted copies: each must
/// either read or throw InputError (error_of lets anything else escape).
inline void check_survives_damage(const TempDir& dir, const std::string& name, const std::string& bytes) {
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

/// Directory of the shared read-only test data (the test fails without it:
/// CI always has it, and a skip would pass unseen): the
/// environment variable LE_SHARED_DATA (relative paths from the source dir),
/// else the build's LE_SHARED_DATA definition, else <source>/../shared/data.
inline std::string shared_data_dir() {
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
    FAIL("shared test data not found at " << dir.string() << " (set LE_SHARED_DATA)");
  }
  return dir.string();
#else
  FAIL("LE_SOURCE_DIR not defined: the tests on shared data cannot find it");
  return "";
#endif
}

/// Path of a shared data file; the test fails when it is absent.
inline std::string shared_file(const std::string& relative) {
  const fs::path p = fs::path(shared_data_dir()) / relative;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) FAIL("shared test file " << p.string() << " not found");
  return p.string();
}

}  // namespace
