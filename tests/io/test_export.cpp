// Tests for the writers of labelled surfaces and polylines (io/vtk_writer.hpp,
// io/gltf_writer.hpp, io/obj_writer.hpp) and io/atomic_output.hpp: every file is
// written into a fresh temporary directory and read back with an independent
// reader (VTK's XML reader, tinygltf's loader, plain text parsing).
#include "io/atomic_output.hpp"
#include "io/gltf_writer.hpp"
#include "io/obj_writer.hpp"
#include "io/surfaces.hpp"
#include "io/vtk_writer.hpp"

#include <catch2/catch.hpp>

#include <tiny_gltf.h>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using io::AtomicOutputDir;
using io::LabeledPolylines;
using io::LabeledSurface;

namespace {

/// A fresh directory under the system temp dir, removed with everything in it.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    for (;;) {
      path = fs::temp_directory_path() /
             ("embed_test_export_" + std::to_string(rd()) + std::to_string(rd()));
      if (fs::create_directory(path)) break;
    }
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

/// Two triangles in the z = 0 plane forming the square [0, 1.5] x [-0.25, 0.1].
LabeledSurface two_triangles() {
  LabeledSurface s;
  s.points = {{0.0, -0.25, 0.0}, {1.5, -0.25, 0.0}, {1.5, 0.1, 0.0}, {0.0, 0.1, 0.0}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.face_labels = {0, 1};
  return s;
}

/// A 3-point polyline and a 2-point polyline sharing point 2.
LabeledPolylines two_lines() {
  LabeledPolylines p;
  p.points = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.5}, {1.0, 2.0, 0.5}, {-1.0, 2.0, 3.0}};
  p.lines = {{0, 1, 2}, {2, 3}};
  p.line_ids = {7, 42};
  return p;
}

vtkNew<vtkXMLPolyDataReader> read_vtp(const std::string& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> list_dir(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// The float at `index` of a tightly packed float accessor.
float accessor_float(const tinygltf::Model& m, int accessor, std::size_t index) {
  const auto& a = m.accessors.at(accessor);
  const auto& v = m.bufferViews.at(a.bufferView);
  const auto& b = m.buffers.at(v.buffer);
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  float f = 0.0f;
  std::memcpy(&f, b.data.data() + v.byteOffset + a.byteOffset + index * sizeof(float), sizeof f);
  return f;
}

std::uint32_t accessor_uint(const tinygltf::Model& m, int accessor, std::size_t index) {
  const auto& a = m.accessors.at(accessor);
  const auto& v = m.bufferViews.at(a.bufferView);
  const auto& b = m.buffers.at(v.buffer);
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  std::uint32_t u = 0;
  std::memcpy(&u, b.data.data() + v.byteOffset + a.byteOffset + index * sizeof u, sizeof u);
  return u;
}

tinygltf::Model load_glb(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromFile(&model, &err, &warn, path);
  INFO("err: " << err << " warn: " << warn);
  REQUIRE(ok);
  REQUIRE(err.empty());
  return model;
}

}  // namespace

// ---------------------------------------------------------------------------
// write_vtp

TEST_CASE("write_vtp: surface with labels reads back") {
  TempDir dir;
  const auto path = dir.file("surface.vtp");
  io::write_vtp(path, two_triangles(), "patch");

  auto reader = read_vtp(path);
  vtkPolyData* poly = reader->GetOutput();
  REQUIRE(poly->GetNumberOfPoints() == 4);
  REQUIRE(poly->GetNumberOfCells() == 2);
  REQUIRE(poly->GetNumberOfPolys() == 2);
  REQUIRE(poly->GetNumberOfLines() == 0);
  CHECK(poly->GetCellType(0) == VTK_TRIANGLE);
  CHECK(poly->GetCellType(1) == VTK_TRIANGLE);

  // Points are stored as doubles: 0.1 survives exactly.
  double p[3];
  poly->GetPoint(2, p);
  CHECK(p[0] == 1.5);
  CHECK(p[1] == 0.1);
  CHECK(p[2] == 0.0);

  vtkNew<vtkIdList> ids;
  poly->GetCellPoints(1, ids);
  REQUIRE(ids->GetNumberOfIds() == 3);
  CHECK(ids->GetId(0) == 0);
  CHECK(ids->GetId(1) == 2);
  CHECK(ids->GetId(2) == 3);

  auto* labels = vtkIntArray::SafeDownCast(poly->GetCellData()->GetArray("patch"));
  REQUIRE(labels != nullptr);
  REQUIRE(labels->GetNumberOfTuples() == 2);
  CHECK(labels->GetValue(0) == 0);
  CHECK(labels->GetValue(1) == 1);
}

TEST_CASE("write_vtp: surface without labels has no label array") {
  TempDir dir;
  auto s = two_triangles();
  s.face_labels.clear();
  const auto path = dir.file("surface.vtp");
  io::write_vtp(path, s, "patch");
  auto reader = read_vtp(path);
  CHECK(reader->GetOutput()->GetNumberOfCells() == 2);
  CHECK(reader->GetOutput()->GetCellData()->GetArray("patch") == nullptr);
}

TEST_CASE("write_vtp: label count mismatch throws invalid_argument") {
  TempDir dir;
  auto s = two_triangles();
  s.face_labels = {0, 1, 2};
  CHECK_THROWS_AS(io::write_vtp(dir.file("bad.vtp"), s, "patch"), std::invalid_argument);
  CHECK_FALSE(fs::exists(dir.file("bad.vtp")));
}

TEST_CASE("write_vtp: out-of-range index throws invalid_argument") {
  TempDir dir;
  auto s = two_triangles();
  s.triangles[1][2] = 4;
  CHECK_THROWS_AS(io::write_vtp(dir.file("bad.vtp"), s, "patch"), std::invalid_argument);
  auto p = two_lines();
  p.lines[0][1] = -1;
  CHECK_THROWS_AS(io::write_vtp(dir.file("bad.vtp"), p, "edge"), std::invalid_argument);
}

TEST_CASE("write_vtp: unwritable path throws runtime_error naming the path") {
  TempDir dir;
  const auto path = dir.file("no_such_dir/surface.vtp");
  try {
    io::write_vtp(path, two_triangles(), "patch");
    FAIL("expected std::runtime_error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
}

TEST_CASE("write_vtp: polylines read back as one cell per line with ids") {
  TempDir dir;
  const auto path = dir.file("lines.vtp");
  io::write_vtp(path, two_lines(), "edge");

  auto reader = read_vtp(path);
  vtkPolyData* poly = reader->GetOutput();
  REQUIRE(poly->GetNumberOfPoints() == 4);
  REQUIRE(poly->GetNumberOfCells() == 2);
  REQUIRE(poly->GetNumberOfLines() == 2);
  CHECK(poly->GetNumberOfPolys() == 0);
  CHECK(poly->GetCellType(0) == VTK_POLY_LINE);
  // A two-point polyline is reported as a line segment by VTK.
  CHECK((poly->GetCellType(1) == VTK_LINE || poly->GetCellType(1) == VTK_POLY_LINE));

  vtkNew<vtkIdList> ids;
  poly->GetCellPoints(0, ids);
  REQUIRE(ids->GetNumberOfIds() == 3);
  CHECK(ids->GetId(0) == 0);
  CHECK(ids->GetId(1) == 1);
  CHECK(ids->GetId(2) == 2);
  poly->GetCellPoints(1, ids);
  REQUIRE(ids->GetNumberOfIds() == 2);
  CHECK(ids->GetId(0) == 2);
  CHECK(ids->GetId(1) == 3);

  double p[3];
  poly->GetPoint(3, p);
  CHECK(p[0] == -1.0);
  CHECK(p[1] == 2.0);
  CHECK(p[2] == 3.0);

  auto* edge = vtkIntArray::SafeDownCast(poly->GetCellData()->GetArray("edge"));
  REQUIRE(edge != nullptr);
  REQUIRE(edge->GetNumberOfTuples() == 2);
  CHECK(edge->GetValue(0) == 7);
  CHECK(edge->GetValue(1) == 42);
}

TEST_CASE("write_vtp: polyline with one point or wrong id count throws") {
  TempDir dir;
  auto p = two_lines();
  p.lines.push_back({1});
  p.line_ids.push_back(3);
  CHECK_THROWS_AS(io::write_vtp(dir.file("bad.vtp"), p, "edge"), std::invalid_argument);
  auto q = two_lines();
  q.line_ids.pop_back();
  CHECK_THROWS_AS(io::write_vtp(dir.file("bad.vtp"), q, "edge"), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// write_glb

TEST_CASE("write_glb: surface and polylines read back with tinygltf") {
  TempDir dir;
  const auto path = dir.file("embedding.glb");
  const auto surface = two_triangles();
  const auto lines = two_lines();
  io::write_glb(path, surface, lines);

  // GLB container: magic, version 2, declared length equals file size.
  {
    const std::string bytes = read_text(path);
    REQUIRE(bytes.size() >= 20);
    CHECK(bytes.compare(0, 4, "glTF") == 0);
    std::uint32_t version = 0, length = 0;
    std::memcpy(&version, bytes.data() + 4, 4);
    std::memcpy(&length, bytes.data() + 8, 4);
    CHECK(version == 2);
    CHECK(length == bytes.size());
    CHECK(length % 4 == 0);
  }

  const tinygltf::Model m = load_glb(path);
  REQUIRE(m.meshes.size() == 1);
  REQUIRE(m.nodes.size() == 1);
  CHECK(m.nodes[0].mesh == 0);
  REQUIRE(m.scenes.size() == 1);
  CHECK(m.scenes[0].nodes == std::vector<int>{0});
  const auto& prims = m.meshes[0].primitives;
  REQUIRE(prims.size() == 2);

  // --- triangles
  const auto& tri = prims[0];
  CHECK(tri.mode == TINYGLTF_MODE_TRIANGLES);
  REQUIRE(tri.attributes.count("POSITION") == 1);
  REQUIRE(tri.attributes.count("NORMAL") == 1);
  REQUIRE(tri.attributes.count("COLOR_0") == 1);
  const int pos = tri.attributes.at("POSITION");
  const int nrm = tri.attributes.at("NORMAL");
  const int col = tri.attributes.at("COLOR_0");
  CHECK(m.accessors[pos].count == 6);  // unwelded: 3 fresh vertices per triangle
  CHECK(m.accessors[nrm].count == 6);
  CHECK(m.accessors[col].count == 6);
  CHECK(m.accessors[pos].type == TINYGLTF_TYPE_VEC3);
  CHECK(m.accessors[col].type == TINYGLTF_TYPE_VEC3);
  CHECK(m.accessors[col].componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  REQUIRE(tri.indices >= 0);
  CHECK(m.accessors[tri.indices].count == 6);
  CHECK(m.accessors[tri.indices].componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);

  REQUIRE(m.accessors[pos].minValues.size() == 3);
  REQUIRE(m.accessors[pos].maxValues.size() == 3);
  CHECK(m.accessors[pos].minValues[0] == 0.0);
  CHECK(m.accessors[pos].minValues[1] == static_cast<double>(-0.25f));
  CHECK(m.accessors[pos].minValues[2] == 0.0);
  CHECK(m.accessors[pos].maxValues[0] == static_cast<double>(1.5f));
  CHECK(m.accessors[pos].maxValues[1] == static_cast<double>(0.1f));
  CHECK(m.accessors[pos].maxValues[2] == 0.0);

  for (std::size_t t = 0; t < 2; ++t) {
    const auto expected = io::label_color(surface.face_labels[t]);
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t vertex = 3 * t + k;
      CHECK(accessor_uint(m, tri.indices, vertex) == vertex);
      const Eigen::Vector3d& p = surface.points[surface.triangles[t][k]];
      for (std::size_t c = 0; c < 3; ++c) {
        CHECK(accessor_float(m, col, 3 * vertex + c) == expected[c]);
        CHECK(accessor_float(m, pos, 3 * vertex + c) == static_cast<float>(p[c]));
      }
      // Counter-clockwise in the z = 0 plane: normal +z.
      CHECK(accessor_float(m, nrm, 3 * vertex + 0) == Approx(0.0f).margin(1e-6));
      CHECK(accessor_float(m, nrm, 3 * vertex + 1) == Approx(0.0f).margin(1e-6));
      CHECK(accessor_float(m, nrm, 3 * vertex + 2) == Approx(1.0f));
    }
  }
  // The two labels give different colours.
  CHECK(io::label_color(0) != io::label_color(1));

  REQUIRE(tri.material >= 0);
  const auto& surface_material = m.materials[tri.material];
  CHECK(surface_material.doubleSided);
  CHECK(surface_material.pbrMetallicRoughness.metallicFactor == 0.0);
  CHECK(surface_material.pbrMetallicRoughness.roughnessFactor == Approx(0.8));

  // --- lines
  const auto& lin = prims[1];
  CHECK(lin.mode == TINYGLTF_MODE_LINE);
  REQUIRE(lin.attributes.count("POSITION") == 1);
  const int lpos = lin.attributes.at("POSITION");
  CHECK(lpos != pos);
  CHECK(m.accessors[lpos].count == lines.points.size());
  REQUIRE(m.accessors[lpos].minValues.size() == 3);
  CHECK(m.accessors[lpos].minValues == std::vector<double>{-1.0, 0.0, 0.0});
  CHECK(m.accessors[lpos].maxValues == std::vector<double>{1.0, 2.0, 3.0});
  REQUIRE(lin.indices >= 0);
  // Segments: 0-1, 1-2 (first polyline) and 2-3 (second).
  REQUIRE(m.accessors[lin.indices].count == 6);
  const std::uint32_t expected_indices[] = {0, 1, 1, 2, 2, 3};
  for (std::size_t i = 0; i < 6; ++i) CHECK(accessor_uint(m, lin.indices, i) == expected_indices[i]);
  REQUIRE(lin.material >= 0);
  const auto& base = m.materials[lin.material].pbrMetallicRoughness.baseColorFactor;
  REQUIRE(base.size() == 4);
  for (int c = 0; c < 3; ++c) CHECK(base[c] < 0.1);
}

TEST_CASE("write_glb: empty polylines omit the LINES primitive") {
  TempDir dir;
  const auto path = dir.file("surface.glb");
  io::write_glb(path, two_triangles(), LabeledPolylines{});
  const tinygltf::Model m = load_glb(path);
  REQUIRE(m.meshes.size() == 1);
  REQUIRE(m.meshes[0].primitives.size() == 1);
  CHECK(m.meshes[0].primitives[0].mode == TINYGLTF_MODE_TRIANGLES);
}

TEST_CASE("write_glb: surface without labels is grey") {
  TempDir dir;
  auto s = two_triangles();
  s.face_labels.clear();
  const auto path = dir.file("grey.glb");
  io::write_glb(path, s, LabeledPolylines{});
  const tinygltf::Model m = load_glb(path);
  const int col = m.meshes.at(0).primitives.at(0).attributes.at("COLOR_0");
  const auto grey = io::label_color(-1);
  for (std::size_t i = 0; i < 18; ++i) CHECK(accessor_float(m, col, i) == grey[i % 3]);
}

TEST_CASE("write_glb: invalid input and unwritable path throw") {
  TempDir dir;
  auto s = two_triangles();
  s.face_labels.pop_back();
  CHECK_THROWS_AS(io::write_glb(dir.file("bad.glb"), s, two_lines()),
                  std::invalid_argument);
  const auto path = dir.file("no_such_dir/x.glb");
  try {
    io::write_glb(path, two_triangles(), two_lines());
    FAIL("expected std::runtime_error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
}

TEST_CASE("write_glb: more than 65535 vertices keep exact uint32 indices") {
  TempDir dir;
  LabeledSurface s;
  LabeledPolylines p;
  const int n = 30000;  // 90000 unwelded vertices
  for (int i = 0; i < n; ++i) {
    const double x = i;
    const int base = static_cast<int>(s.points.size());
    s.points.push_back({x, 0.0, 0.0});
    s.points.push_back({x + 1.0, 0.0, 0.0});
    s.points.push_back({x, 1.0, 0.0});
    s.triangles.push_back({base, base + 1, base + 2});
    s.face_labels.push_back(i % 5 - 1);
  }
  std::vector<int> line;
  for (int i = 0; i < 70000; ++i) {
    p.points.push_back({0.0, 0.0, static_cast<double>(i)});
    line.push_back(i);
  }
  p.lines = {line};
  p.line_ids = {0};
  const auto path = dir.file("big.glb");
  io::write_glb(path, s, p);
  const tinygltf::Model m = load_glb(path);
  const auto& prims = m.meshes.at(0).primitives;
  REQUIRE(prims.size() == 2);
  const int pos = prims[0].attributes.at("POSITION");
  CHECK(m.accessors[pos].count == 3u * n);
  CHECK(m.accessors[pos].maxValues == std::vector<double>{n, 1.0, 0.0});
  CHECK(accessor_uint(m, prims[0].indices, 3u * n - 1) == 3u * n - 1);
  const int col = prims[0].attributes.at("COLOR_0");
  const auto last = io::label_color((n - 1) % 5 - 1);
  for (std::size_t c = 0; c < 3; ++c) CHECK(accessor_float(m, col, 9u * n - 3 + c) == last[c]);
  REQUIRE(m.accessors[prims[1].indices].count == 2u * 69999);
  CHECK(accessor_uint(m, prims[1].indices, 2u * 69999 - 1) == 69999u);
}

TEST_CASE("write_glb: empty input gives a loadable file without meshes") {
  TempDir dir;
  const auto path = dir.file("empty.glb");
  io::write_glb(path, LabeledSurface{}, LabeledPolylines{});
  const tinygltf::Model m = load_glb(path);
  CHECK(m.meshes.empty());
  CHECK(m.scenes.size() == 1);
}

// ---------------------------------------------------------------------------
// write_obj

TEST_CASE("write_obj: vertices with full precision and 1-based faces") {
  TempDir dir;
  const auto path = dir.file("surface.obj");
  io::write_obj(path, two_triangles());
  const std::string expected =
      "v 0 -0.25 0\n"
      "v 1.5 -0.25 0\n"
      "v 1.5 0.10000000000000001 0\n"
      "v 0 0.10000000000000001 0\n"
      "f 1 2 3\n"
      "f 1 3 4\n";
  CHECK(read_text(path) == expected);
}

TEST_CASE("write_obj: coordinates round-trip exactly") {
  TempDir dir;
  LabeledSurface s;
  s.points = {{1.0 / 3.0, -2.0 / 7.0, 1e-300}, {123456789.123456789, 0.1 + 0.2, -0.0}, {1, 2, 3}};
  s.triangles = {{0, 1, 2}};
  const auto path = dir.file("precise.obj");
  io::write_obj(path, s);
  std::istringstream in(read_text(path));
  std::string tag;
  for (const auto& p : s.points) {
    double x, y, z;
    in >> tag >> x >> y >> z;
    CHECK(tag == "v");
    CHECK(x == p.x());
    CHECK(y == p.y());
    CHECK(z == p.z());
  }
  int a, b, c;
  in >> tag >> a >> b >> c;
  CHECK(tag == "f");
  CHECK(a == 1);
  CHECK(b == 2);
  CHECK(c == 3);
}

TEST_CASE("write_obj: bad index and unwritable path throw") {
  TempDir dir;
  auto s = two_triangles();
  s.triangles[0][0] = 17;
  CHECK_THROWS_AS(io::write_obj(dir.file("bad.obj"), s), std::invalid_argument);
  const auto path = dir.file("no_such_dir/x.obj");
  try {
    io::write_obj(path, two_triangles());
    FAIL("expected std::runtime_error");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains(path));
  }
}

// ---------------------------------------------------------------------------
// label_color

TEST_CASE("label_color: deterministic and in range and grey for negative labels") {
  const auto grey = io::label_color(-1);
  CHECK(grey[0] == grey[1]);
  CHECK(grey[1] == grey[2]);
  CHECK(io::label_color(-7) == grey);

  std::vector<std::array<float, 3>> colors;
  for (int i = 0; i < 12; ++i) {
    const auto c = io::label_color(i);
    CHECK(c == io::label_color(i));
    for (float v : c) {
      CHECK(v >= 0.0f);
      CHECK(v <= 1.0f);
    }
    CHECK(c != grey);
    colors.push_back(c);
  }
  // Well separated: consecutive labels differ clearly, and the first dozen
  // are pairwise distinct.
  auto dist = [](const std::array<float, 3>& a, const std::array<float, 3>& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
  };
  for (std::size_t i = 0; i + 1 < colors.size(); ++i) CHECK(dist(colors[i], colors[i + 1]) > 0.3);
  for (std::size_t i = 0; i < colors.size(); ++i) {
    for (std::size_t j = i + 1; j < colors.size(); ++j) CHECK(dist(colors[i], colors[j]) > 0.02);
  }
}

// ---------------------------------------------------------------------------
// AtomicOutputDir

TEST_CASE("AtomicOutputDir: files appear in the destination only on commit") {
  TempDir dir;
  const fs::path destination = dir.path / "out";
  fs::path staging;
  {
    AtomicOutputDir out(destination);
    const fs::path a = out.file("a.txt");
    staging = a.parent_path();
    CHECK(staging.parent_path() == dir.path);
    CHECK(staging.filename().string().rfind(".out.tmp-", 0) == 0);
    CHECK(fs::is_directory(staging));

    std::ofstream(a) << "alpha";
    io::write_obj(out.file("b.obj").string(), two_triangles());
    CHECK(fs::exists(a));
    CHECK_FALSE(fs::exists(destination / "a.txt"));
    CHECK_FALSE(fs::exists(destination / "b.obj"));

    out.commit();
    CHECK(list_dir(destination) == std::vector<std::string>{"a.txt", "b.obj"});
    CHECK(read_text((destination / "a.txt").string()) == "alpha");
    CHECK_FALSE(fs::exists(staging));
    CHECK_NOTHROW(out.commit());  // second commit does nothing
  }
  // The destructor after commit leaves everything in place.
  CHECK(list_dir(destination) == std::vector<std::string>{"a.txt", "b.obj"});
  CHECK(list_dir(dir.path) == std::vector<std::string>{"out"});
}

TEST_CASE("AtomicOutputDir: commit replaces existing files and keeps others") {
  TempDir dir;
  const fs::path destination = dir.path / "out";
  fs::create_directories(destination);
  std::ofstream(destination / "a.txt") << "old";
  std::ofstream(destination / "keep.txt") << "keep";
  {
    AtomicOutputDir out(destination);
    // An existing destination stages inside itself: its parent may not be writable.
    CHECK(out.file("a.txt").parent_path().parent_path() == destination);
    std::ofstream(out.file("a.txt")) << "new";
    CHECK(read_text((destination / "a.txt").string()) == "old");
    out.commit();
  }
  CHECK(read_text((destination / "a.txt").string()) == "new");
  CHECK(read_text((destination / "keep.txt").string()) == "keep");
  CHECK(list_dir(dir.path) == std::vector<std::string>{"out"});
  CHECK(list_dir(destination) == std::vector<std::string>{"a.txt", "keep.txt"});
}

TEST_CASE("AtomicOutputDir: destructor without commit leaves nothing behind") {
  TempDir dir;
  const fs::path destination = dir.path / "nested" / "out";
  fs::path staging;
  {
    AtomicOutputDir out(destination);
    staging = out.file("a.txt").parent_path();
    std::ofstream(out.file("a.txt")) << "alpha";
    io::write_vtp(out.file("s.vtp").string(), two_triangles(), "patch");
    CHECK(fs::exists(staging / "s.vtp"));
  }
  CHECK_FALSE(fs::exists(staging));
  CHECK_FALSE(fs::exists(destination));
  CHECK(list_dir(dir.path / "nested").empty());
}

TEST_CASE("AtomicOutputDir: destructor during an exception discards staged files") {
  TempDir dir;
  const fs::path destination = dir.path / "out";
  fs::path staging;
  try {
    AtomicOutputDir out(destination);
    staging = out.file("x").parent_path();
    std::ofstream(out.file("a.txt")) << "alpha";
    throw std::runtime_error("failure before commit");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(staging));
  CHECK_FALSE(fs::exists(destination / "a.txt"));
  CHECK(list_dir(dir.path).empty());
}

TEST_CASE("AtomicOutputDir: destination that is a file throws runtime_error") {
  TempDir dir;
  const fs::path destination = dir.path / "out";
  std::ofstream(destination) << "not a directory";
  CHECK_THROWS_AS(AtomicOutputDir{destination}, std::runtime_error);
  CHECK(list_dir(dir.path) == std::vector<std::string>{"out"});  // no staging dir left
}

TEST_CASE("AtomicOutputDir: names with a directory part are rejected") {
  TempDir dir;
  AtomicOutputDir out(dir.path / "out");
  CHECK_THROWS_AS(out.file("sub/a.txt"), std::invalid_argument);
  CHECK_THROWS_AS(out.file(""), std::invalid_argument);
  CHECK_THROWS_AS(out.file(".."), std::invalid_argument);
  CHECK_NOTHROW(out.file("a.txt"));
}

TEST_CASE("AtomicOutputDir: trailing separator and separate instances") {
  TempDir dir;
  AtomicOutputDir first(dir.path / "out" / "");
  AtomicOutputDir second(dir.path / "out");
  const fs::path s1 = first.file("a").parent_path();
  const fs::path s2 = second.file("a").parent_path();
  CHECK(s1 != s2);
  CHECK(s1.parent_path() == dir.path);
  std::ofstream(first.file("one.txt")) << "1";
  std::ofstream(second.file("two.txt")) << "2";
  first.commit();
  second.commit();
  CHECK(list_dir(dir.path / "out") == std::vector<std::string>{"one.txt", "two.txt"});
}
