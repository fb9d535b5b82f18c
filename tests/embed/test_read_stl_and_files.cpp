// Tests for embed::read_polygon_soup, continued: STL, files that are not
// meshes, robustness against truncated or corrupted files (run these under
// ASan/UBSan to catch out-of-bounds reads) and the shared data's meshes.
#include "read_test_util.hpp"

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
    INFO(p);
    const PolygonSoup soup = read_polygon_soup(p);
    CHECK(soup.points.size() == e.vertices);
    CHECK(soup.faces.size() == e.faces);
  }
}

TEST_CASE("read_polygon_soup: geometry-central OBJ polygons", "[embed][io][data]") {
  const std::string p = shared_file("github-geometry-central/test/assets/dodecahedron_poly.obj");
  const PolygonSoup soup = read_polygon_soup(p);
  CHECK(soup.points.size() == 20);
  REQUIRE(soup.faces.size() == 12);
  for (const auto& f : soup.faces) CHECK(f.size() == 5);
}

TEST_CASE("read_polygon_soup: every shared mesh file reads", "[embed][io][data][slow]") {
  const std::string dir = shared_data_dir();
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
