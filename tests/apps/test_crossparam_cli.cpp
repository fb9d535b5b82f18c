// End-to-end tests of the `crossparam` program: outputs, the map file, refusals.
#include "embed/polygon_soup.hpp"
#include "embed/refinable_mesh.hpp"
#include "embed/shapes.hpp"
#include "map/surface_map.hpp"
#include "test_util.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace embed;
using namespace embed::testing;
namespace fs = std::filesystem;

namespace {

CommandResult run(const std::string& args, const TempDir& dir) {
  return run_command("env -u DISPLAY " + std::string(CROSSPARAM_EXE) + " " + args, dir);
}

nlohmann::json read_report(const std::string& out) {
  std::ifstream in(fs::path(out) / "report.json");
  return nlohmann::json::parse(in);
}

int count_faces(const std::string& obj) {
  std::ifstream in(obj);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.rfind("f ", 0) == 0;
  return n;
}

/// A sphere and its affine stretch, the cube layout, the same landmark vertices on both.
struct Pair {
  std::string a, b, layout, landmarks;
  PolygonSoup sphere, stretched;
};

Pair make_pair(const TempDir& dir) {
  Pair p;
  p.sphere = shapes::icosphere(8);
  p.stretched = p.sphere;
  for (auto& x : p.stretched.points) x = x.cwiseProduct(Eigen::Vector3d(1.4, 1.0, 0.7));
  p.a = write_obj(dir.file("a.obj"), p.sphere);
  p.b = write_obj(dir.file("b.obj"), p.stretched);
  const PolygonSoup cube = shapes::cube_layout();
  p.layout = write_obj(dir.file("cube.obj"), cube);
  std::string lm;
  for (int v : nearest_vertices(p.sphere, cube)) lm += std::to_string(v) + "\n";
  p.landmarks = write_text(dir.file("lm.txt"), lm);
  return p;
}

/// crossparam on the pair (Praun's order: fast and complete here), with `options`.
std::string pair_command(const Pair& p, const std::string& options, const std::string& out) {
  return "--layout " + p.layout + " " + p.a + " " + p.b + " --landmarks-a " + p.landmarks + " --landmarks-b " +
         p.landmarks + " --algo praun " + options + " --out " + out;
}

}  // namespace

TEST_CASE("crossparam: a sphere and its stretch, every output and the map file", "[apps]") {
  TempDir dir;
  const Pair p = make_pair(dir);
  const std::string out = dir.file("out");
  const auto r = run(pair_command(p, "--preview", out), dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* name : {"map.txt", "a_as_b.obj", "b_as_a.obj", "overlay.obj", "overlay_on_b.obj", "a_distortion.vtp",
                           "b_distortion.vtp", "paths_a.vtp", "paths_b.vtp", "report.json", "a_textured.glb",
                           "b_textured.glb"})
    REQUIRE(fs::file_size(fs::path(out) / name) > 0);
  REQUIRE(r.output.find("preview.png not rendered") != std::string::npos);
  REQUIRE(r.output.find("distortion.png not rendered") != std::string::npos);
  REQUIRE_FALSE(fs::exists(fs::path(out) / "distortion.png"));
  const auto report = read_report(out);
  REQUIRE(report["rendered_distortion_png"] == false);
  REQUIRE(report["flipped_triangles"] == 0);
  REQUIRE(report["untangling"]["flipped_before"] == 0);  // the charts' map needed no repair here
  REQUIRE(report["untangling"]["moves"] == 0);
  // The stretch's map is not the least distorted one: the relaxation moves
  // the images, but by less than an edge of the sphere (about 0.13, 3.5% of
  // the stretch's diagonal; measured: 1.5% at most).
  for (const char* side : {"a_to_b", "b_to_a"}) {
    const auto& relaxation = report["relaxation"][side];
    REQUIRE(relaxation["sweeps"].get<int>() >= 1);
    REQUIRE(relaxation["max_shift"].get<double>() > 0);
    REQUIRE(relaxation["max_shift"].get<double>() < 0.035);
  }
  REQUIRE(report["a_to_b"]["mean_conformal_ratio"].get<double>() >= 1.0);
  REQUIRE(report["optimization"]["energy_final"].get<double>() <= report["optimization"]["energy_start"].get<double>());

  // The overlay: the same faces on both surfaces, refining both meshes.
  const int overlay_faces = count_faces((fs::path(out) / "overlay.obj").string());
  REQUIRE(overlay_faces == count_faces((fs::path(out) / "overlay_on_b.obj").string()));
  REQUIRE(overlay_faces >= static_cast<int>(std::max(p.sphere.faces.size(), p.stretched.faces.size())));

  // The map file loads; both meshes have the sphere's connectivity, so the
  // re-meshed OBJs have its face count.
  const auto m = map::read_map((fs::path(out) / "map.txt").string());
  REQUIRE(m.a_to_b.image.size() == p.sphere.points.size());
  REQUIRE(m.b_to_a.image.size() == p.stretched.points.size());
  REQUIRE(count_faces((fs::path(out) / "a_as_b.obj").string()) == static_cast<int>(p.stretched.faces.size()));
  // B's vertices mapped to A lie on the unit sphere's polyhedron: within its chord error.
  const RefinableMesh a_mesh(p.sphere);
  for (const auto& x : m.b_to_a.image) {
    const double radius = map::position(a_mesh, x).norm();
    REQUIRE(radius <= 1 + 1e-9);
    REQUIRE(radius > 0.98);
  }

  // B's texture coordinates are A's carried over: one per vertex of B, in the glb.
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, (fs::path(out) / "b_textured.glb").string()));
  const auto& prim = model.meshes.at(0).primitives.at(0);
  REQUIRE(model.accessors[prim.attributes.at("TEXCOORD_0")].count == p.stretched.points.size());
  REQUIRE(model.images.size() == 1);
}

TEST_CASE("crossparam --no-relax: the vertex maps are the overlay's", "[apps]") {
  TempDir dir;
  const Pair p = make_pair(dir);
  const std::string out = dir.file("out");
  const auto r = run(pair_command(p, "--no-relax", out), dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_report(out);
  REQUIRE(report["relaxation"]["a_to_b"]["sweeps"] == 0);
  // Each vertex of A is an overlay vertex, and its point on B there is the
  // vertex map's image (no untangling was needed: report above).
  REQUIRE(report["untangling"]["moves"] == 0);
  const embed::PolygonSoup on_a = embed::read_polygon_soup((fs::path(out) / "overlay.obj").string());
  const embed::PolygonSoup on_b = embed::read_polygon_soup((fs::path(out) / "overlay_on_b.obj").string());
  const auto m = map::read_map((fs::path(out) / "map.txt").string());
  const RefinableMesh b_mesh(p.stretched);
  for (size_t v = 0; v < p.sphere.points.size(); ++v) {
    size_t nearest = 0;
    for (size_t i = 1; i < on_a.points.size(); ++i)
      if ((on_a.points[i] - p.sphere.points[v]).norm() < (on_a.points[nearest] - p.sphere.points[v]).norm()) nearest = i;
    REQUIRE((on_a.points[nearest] - p.sphere.points[v]).norm() < 1e-6);  // OBJ's printed precision
    REQUIRE((on_b.points[nearest] - map::position(b_mesh, m.a_to_b.image[v])).norm() < 1e-6);
  }
}

TEST_CASE("crossparam: refusals exit with 2 and write nothing", "[apps]") {
  TempDir dir;
  const Pair p = make_pair(dir);
  const std::string out = dir.file("out");
  auto refused = [&](const std::string& args, const std::string& message) {
    const auto r = run(args + " --algo praun --out " + out, dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 2);
    REQUIRE(r.output.find(message) != std::string::npos);
    REQUIRE(!fs::exists(out));
  };
  const std::string base = "--layout " + p.layout + " " + p.a + " " + p.b + " --landmarks-a " + p.landmarks;
  SECTION("different landmark counts") {
    refused(base + " --landmarks-b " + write_text(dir.file("seven.txt"), "1\n2\n3\n4\n5\n6\n7\n"), "seven.txt");
  }
  SECTION("a layout for B with other faces") {
    // The cube with one quad split into two triangles: 8 vertices, 7 faces.
    PolygonSoup other = shapes::cube_layout();
    const auto q = other.faces[0];
    other.faces[0] = {q[0], q[1], q[2]};
    other.faces.push_back({q[0], q[2], q[3]});
    refused(base + " --landmarks-b " + p.landmarks + " --layout-b " + write_obj(dir.file("other.obj"), other),
            "layouts differ");
  }
  SECTION("an up direction of the pictures that is no direction") {
    refused(base + " --landmarks-b " + p.landmarks + " --up 0,0,0", "--up must be a finite non-zero vector");
  }
  SECTION("genus mismatch") {
    const std::string torus = shared_data("github-odedstein-meshes/objects/torus/torus.obj");
    refused("--layout " + p.layout + " " + p.a + " " + torus + " --landmarks-a " + p.landmarks, "genus");
  }
}

TEST_CASE("crossparam: a colour scale top that is no ratio above 1 is refused as invalid input", "[apps]") {
  TempDir dir;
  const Pair p = make_pair(dir);
  const std::string out = dir.file("out");
  for (const char* bad : {"1", "0.5", "nan", "inf"}) {
    const auto r = run("--layout " + p.layout + " " + p.a + " " + p.b + " --landmarks-a " + p.landmarks +
                           " --landmarks-b " + p.landmarks + " --distortion-max " + bad + " --out " + out,
                       dir);
    INFO(bad << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--distortion-max must be a finite number above 1") != std::string::npos);
    CHECK(r.output.find("embedded the layout") == std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("crossparam: a bad landmark file for B is refused before A is embedded", "[apps]") {
  TempDir dir;
  const Pair p = make_pair(dir);
  const std::string out = dir.file("out");
  const std::string bad = write_text(dir.file("lm_b.txt"), "0\n1\n2\n");
  const auto r = run("--layout " + p.layout + " " + p.a + " " + p.b + " --landmarks-a " + p.landmarks +
                         " --landmarks-b " + bad + " --out " + out,
                     dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 2);
  REQUIRE(r.output.find("lm_b.txt") != std::string::npos);
  // No embedding ran: neither its message nor branch-and-bound's progress.
  REQUIRE(r.output.find("embedded the layout") == std::string::npos);
  REQUIRE_FALSE(fs::exists(out));
}
