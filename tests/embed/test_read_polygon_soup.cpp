// Tests for embed::read_polygon_soup: OBJ, OFF and PLY, every variant it
// accepts and every user error it must name (STL, other files, robustness
// and the shared data: test_read_stl_and_files.cpp).
#include "read_test_util.hpp"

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
  CHECK(soup.corner_normals.empty());  // the first two faces name no normals
}

TEST_CASE("read_polygon_soup: OBJ normals at every corner are kept, in corner order", "[embed][io]") {
  TempDir dir;
  // A flat-shaded pair (one normal per face, as the bundled fish), one of
  // them by a relative index, the other named before its vn record.
  const std::string p = dir.write("flat.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                  "vn 0 0 -1\n"
                                  "f 1//1 3//1 2//1\n"
                                  "f 1/1/2 2/1/2 4/1/2\n"
                                  "vn 0 -2 0\n"
                                  "f 2//-1 3//1 4//2\n");
  const PolygonSoup soup = read_polygon_soup(p);
  REQUIRE(soup.corner_normals.size() == 9);
  for (int k = 0; k < 3; ++k) CHECK(soup.corner_normals[k] == Eigen::Vector3d(0, 0, -1));
  for (int k = 3; k < 6; ++k) CHECK(soup.corner_normals[k] == Eigen::Vector3d(0, -2, 0));
  CHECK(soup.corner_normals[6] == Eigen::Vector3d(0, -2, 0));
  CHECK(soup.corner_normals[7] == Eigen::Vector3d(0, 0, -1));
  CHECK(soup.corner_normals[8] == Eigen::Vector3d(0, -2, 0));
}

TEST_CASE("read_polygon_soup: OBJ normals with any problem are dropped, the geometry kept", "[embed][io]") {
  TempDir dir;
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n";
  const std::string faces = GENERATE(as<std::string>{},
                                     "f 1//1 2//1 3//3\n",         // past the file's normals
                                     "f 1//-2 2//1 3//1\n",        // before the first normal
                                     "f 1//-9223372036854775808 2//1 3//1\n",  // the most negative
                                     "f 1//1 2//0 3//1\n",         // index 0
                                     "f 1//1 2//x 3//1\n",         // garbage
                                     "f 1//1 2// 3//1\n",          // empty field
                                     "f 1//1 2/1/1/1 3//1\n",      // a fourth field
                                     "f 1//1 2 3//1\n",            // a corner without one
                                     "vn 1 0\nf 1//1 2//1 3//1\n",  // a record with two coordinates
                                     "vn 0 nan 1\nf 1//1 2//1 3//1\n");
  INFO(faces);
  const PolygonSoup soup = read_polygon_soup(dir.write("a.obj", head + faces));
  REQUIRE(soup.faces.size() == 1);
  CHECK(soup.faces[0] == std::vector<int>{0, 1, 2});
  CHECK(soup.corner_normals.empty());
  // The same file with usable normals keeps them.
  CHECK(read_polygon_soup(dir.write("b.obj", head + "f 1//1 2//1 3//-1\n")).corner_normals.size() == 3);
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
  CHECK(soup.corner_normals.empty());  // -2//5 names a normal the file does not have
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
  SECTION("the most negative index") {
    const std::string p = dir.write("a.obj", head + "f -9223372036854775808 1 2\n");
    CHECK_THAT(error_of(p), Contains("line 6: face index -9223372036854775808 out of range"));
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

