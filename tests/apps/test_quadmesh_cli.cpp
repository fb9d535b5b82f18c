// End-to-end tests of the `quadmesh` program: outputs, report, refusals.
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

using namespace embed;
using namespace embed::testing;
namespace fs = std::filesystem;

namespace {

// No display: the PNG is skipped with a notice (rendering has its own test under xvfb).
CommandResult run(const std::string& args, const TempDir& dir) {
  return run_command("env -u DISPLAY " + std::string(QUADMESH_EXE) + " " + args, dir);
}

const std::string kExample = std::string(LE_SOURCE_DIR) + "/examples/fish/";

nlohmann::json read_report(const std::string& out) {
  std::ifstream in(fs::path(out) / "report.json");
  return nlohmann::json::parse(in);
}

/// Quads of an OBJ written by quadmesh (0-based), and its vertex count.
std::vector<std::vector<int>> read_obj_faces(const std::string& path, int* num_vertices) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::vector<int>> faces;
  *num_vertices = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") ++*num_vertices;
    if (tag != "f") continue;
    std::vector<int> f;
    int i;
    while (s >> i) f.push_back(i - 1);
    faces.push_back(f);
  }
  return faces;
}

}  // namespace

TEST_CASE("quadmesh: the bundled fish gives a closed quad mesh, its quads kept whole, its other faces split", "[apps]") {
  TempDir dir;
  const std::string out = dir.file("out");
  const auto r = run("--layout " + kExample + "fish_layout.obj " + kExample + "fish.obj --algo kraevoy --out " + out, dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* name : {"quads.obj", "quads.vtp", "quads.glb", "paths.vtp", "report.json"})
    REQUIRE(fs::file_size(fs::path(out) / name) > 0);
  REQUIRE(!fs::exists(fs::path(out) / "quads.png"));
  REQUIRE(r.output.find("quads.png not rendered") != std::string::npos);

  const auto report = read_report(out);
  int num_vertices = 0;
  const auto faces = read_obj_faces((fs::path(out) / "quads.obj").string(), &num_vertices);
  REQUIRE(report["quad_count"].get<size_t>() == faces.size());
  // The fish layout has 8 triangles, 100 quads and 4 pentagons: the quads
  // kept whole, the others split, 100 + 8*3 + 4*5 quad patches.
  REQUIRE(report["patch_count"] == 144);
  REQUIRE(report["quad_layout"]["split_faces"] == 12);
  // Closed surface of genus 0: V - E + F = 2, each edge in two quads.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& f : faces) {
    REQUIRE(f.size() == 4);
    for (int k = 0; k < 4; ++k) ++uses[{std::min(f[k], f[(k + 1) % 4]), std::max(f[k], f[(k + 1) % 4])}];
  }
  for (const auto& [e, n] : uses) REQUIRE(n == 2);
  REQUIRE(num_vertices - static_cast<long>(uses.size()) + static_cast<long>(faces.size()) == 2);
  // The valences against quads.obj itself; no quad inverted against the
  // file's normals (one per face); the other figures against bounds.
  std::map<int, int> valence;
  for (const auto& f : faces)
    for (int v : f) ++valence[v];
  std::map<std::string, int> irregular;
  for (const auto& [v, n] : valence)
    if (n != 4) ++irregular[std::to_string(n)];
  REQUIRE(report["irregular_vertices"].get<std::map<std::string, int>>() == irregular);
  REQUIRE(report["degenerate_quads"] == 0);
  REQUIRE(report["flipped_quads"] == 0);
  REQUIRE(report["min_scaled_jacobian"].get<double>() <= report["mean_scaled_jacobian"].get<double>());
  REQUIRE(report["mean_scaled_jacobian"].get<double>() > 0.85);
  REQUIRE(report["hausdorff_relative"].get<double>() > 0);
  REQUIRE(report["hausdorff_relative"].get<double>() < 0.05);
  REQUIRE(report["smoothing"]["retraced"].get<int>() > 0);
  // The relaxation moved layout vertices' points, within one edge of their landmarks.
  REQUIRE(report["relaxation"]["max_landmark_shift"].get<double>() > 0);
  REQUIRE(report["relaxation"]["max_landmark_shift"].get<double>() <= 1.0 + 1e-9);

  // The glTF loads: two triangles per quad.
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, (fs::path(out) / "quads.glb").string()));
  size_t triangles = 0;
  for (const auto& mesh : model.meshes)
    for (const auto& p : mesh.primitives)
      if (p.mode == TINYGLTF_MODE_TRIANGLES) triangles += model.accessors[p.indices].count / 3;
  REQUIRE(triangles == 2 * faces.size());
}

TEST_CASE("quadmesh: a layout's valence-2 vertices are dropped unless kept", "[apps]") {
  // The cube with a vertex at every edge's middle: dropped, it is the cube
  // (6 x 6 quads per face at 0.2, as below); kept, they are 12 more
  // landmarks on the same six patches.
  TempDir dir;
  const std::string sphere = write_obj(dir.file("sphere.obj"), shapes::icosphere(8));
  const std::string octagons = write_obj(dir.file("octagons.obj"), octagon_cube());
  const auto r = run("--layout " + octagons + " " + sphere + " --edge-length 0.2 --out " + dir.file("a"), dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_report(dir.file("a"));
  REQUIRE(report["inputs"]["layout_topology"]["vertices"] == 8);
  REQUIRE(report["quad_count"] == 6 * 36);
  REQUIRE(report["irregular_vertices"] == nlohmann::json{{"3", 8}});
  const auto k = run("--layout " + octagons + " " + sphere + " --edge-length 0.2 --keep-valence-2 --out " +
                         dir.file("b"), dir);
  INFO(k.output);
  REQUIRE(k.exit_code == 0);
  const auto kept = read_report(dir.file("b"));
  REQUIRE(kept["inputs"]["layout_topology"]["vertices"] == 20);
  REQUIRE(kept["patch_count"] == 6);
  REQUIRE(kept["irregular_vertices"] == nlohmann::json{{"3", 8}});
}

TEST_CASE("quadmesh: cube layout on a sphere, --faces and --edge-length", "[apps]") {
  TempDir dir;
  const std::string sphere = write_obj(dir.file("sphere.obj"), shapes::icosphere(8));
  const std::string cube = write_obj(dir.file("cube.obj"), shapes::cube_layout());
  SECTION("--edge-length") {
    // Cube edges on the unit sphere are acos(1/3) = 1.23 long: 0.2 gives 6 per edge.
    const auto r = run("--layout " + cube + " " + sphere + " --edge-length 0.2 --out " + dir.file("a"), dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto report = read_report(dir.file("a"));
    REQUIRE(report["quad_count"] == 6 * 36);
    REQUIRE(report["patch_count"] == 6);
    REQUIRE(report["flipped_quads"] == 0);
    REQUIRE(report["min_scaled_jacobian"].get<double>() > 0.3);
    REQUIRE(report["irregular_vertices"] == nlohmann::json{{"3", 8}});
    REQUIRE(report["parametrization"]["max_aspect"] == 2.0);
  }
  SECTION("--max-aspect 1: squares, no aspect rounds") {
    const auto r = run("--layout " + cube + " " + sphere + " --edge-length 0.2 --max-aspect 1 --out " + dir.file("c"), dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto report = read_report(dir.file("c"));
    REQUIRE(report["parametrization"]["max_aspect"] == 1.0);
    REQUIRE(report["parametrization"]["aspect_iterations"] == 0);
    REQUIRE(report["flipped_quads"] == 0);
  }
  SECTION("--faces") {
    const auto r = run("--layout " + cube + " " + sphere + " --faces 600 --out " + dir.file("b"), dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    // 6 n^2 with n = 10 is exactly 600.
    REQUIRE(read_report(dir.file("b"))["quad_count"] == 600);
  }
}

TEST_CASE("quadmesh: refusals exit with 2 and write nothing", "[apps]") {
  TempDir dir;
  const std::string sphere = write_obj(dir.file("sphere.obj"), shapes::icosphere(8));
  const std::string cube = write_obj(dir.file("cube.obj"), shapes::cube_layout());
  const std::string out = dir.file("out");
  auto refused = [&](const std::string& args, const std::string& message) {
    const auto r = run(args + " --out " + out, dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 2);
    REQUIRE(r.output.find(message) != std::string::npos);
    REQUIRE(!fs::exists(out));
  };
  SECTION("a layout face of degree 2") {
    const std::string bad = write_text(dir.file("bad.obj"), "v 0 0 1\nv 0 1 0\nv 1 0 0\nf 1 2 3\nf 1 2\n");
    refused("--layout " + bad + " " + sphere, "line 5: face has 2 vertices");
  }
  SECTION("edge length zero or negative") {
    refused("--layout " + cube + " " + sphere + " --edge-length 0", "--edge-length must be a positive length");
    refused("--layout " + cube + " " + sphere + " --edge-length -1", "--edge-length must be a positive length");
  }
  SECTION("an edge length asking for too many quads") {
    refused("--layout " + cube + " " + sphere + " --edge-length 1e-9 --algo greedy", "would give");
    refused("--layout " + cube + " " + sphere + " --edge-length 1e-300 --algo greedy", "would give");
  }
  SECTION("a layout that cannot be embedded") {
    // Seeded random landmarks on which shortest-first blocks an edge.
    const PolygonSoup s = shapes::icosphere(8);
    std::string lm;
    for (int v : shapes::random_vertices(8, static_cast<int>(s.points.size()), 3)) lm += std::to_string(v) + "\n";
    refused("--layout " + cube + " " + sphere + " --landmarks " + write_text(dir.file("lm.txt"), lm) +
                " --algo greedy --keep-orientation",
            "cannot embed layout");
  }
  SECTION("an empty target") {
    refused("--layout " + cube + " " + write_text(dir.file("empty.obj"), ""), "empty.obj");
  }
}

TEST_CASE("quadmesh: usage errors exit with 1", "[apps]") {
  TempDir dir;
  REQUIRE(run("--faces 10 --edge-length 0.1 --layout a.obj b.obj", dir).exit_code == 1);
  REQUIRE(run("--max-aspect 0.5 --layout a.obj b.obj", dir).exit_code == 1);
  REQUIRE(run("--max-aspect nan --layout a.obj b.obj", dir).exit_code == 1);
  REQUIRE(run("", dir).exit_code == 1);
  REQUIRE(run("--help", dir).exit_code == 0);
}

TEST_CASE("quadmesh: inverted quads of a reversed layout are blamed on the orientation, first ones named", "[apps]") {
  // The cube layout on a sphere, reversed: it then faces against the
  // sphere everywhere (the fish takes a minute to smooth its mirrored paths).
  // Some of its quads invert; the relaxation, the corners free to move
  // within an edge, unfolded them all on the shared 5120-face sphere (59 of
  // 848, min scaled Jacobian 0.04 after), so it is left out.
  TempDir dir;
  const std::string out = dir.file("out");
  const std::string sphere = write_obj(dir.file("sphere.obj"), shapes::icosphere(8));
  const std::string cube = write_obj(dir.file("cube.obj"), shapes::cube_layout());
  const auto r =
      run("--layout " + cube + " " + sphere + " --flip-layout --edge-length 0.2 --no-relax --out " + out, dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_report(out);
  REQUIRE(report["flipped_quads"].get<int>() > 0);
  REQUIRE(r.output.find("likely cause: the layout is used against the target's orientation") != std::string::npos);
  REQUIRE(r.output.find("reflex or needle") == std::string::npos);
  // The first quad named is one of quads.obj's.
  const auto at = r.output.find("(first: quads ");
  REQUIRE(at != std::string::npos);
  std::istringstream listed(r.output.substr(at + 14));
  int first = -1;
  listed >> first;
  REQUIRE(first >= 0);
  REQUIRE(first < report["quad_count"].get<int>());
  // So are the faces of the layout they lie in: the cube's 6, and the
  // octahedron's 8, whose triangles are split into 24 patches.
  auto layout_faces_named = [](const std::string& output) {
    const auto in = output.find(" in layout faces ");
    REQUIRE(in != std::string::npos);
    std::istringstream listed(output.substr(in + 17, output.find(';', in) - in - 17));
    std::vector<int> faces;
    for (std::string face; std::getline(listed, face, ',');) faces.push_back(std::stoi(face));
    return faces;
  };
  const auto cube_faces = layout_faces_named(r.output);
  REQUIRE(!cube_faces.empty());
  for (int f : cube_faces) REQUIRE((f >= 0 && f < 6));
  const std::string octahedron = write_obj(dir.file("octahedron.obj"), shapes::octahedron_layout());
  const auto o = run("--layout " + octahedron + " " + sphere + " --flip-layout --edge-length 0.2 --no-relax --out " +
                         dir.file("out-octahedron"),
                     dir);
  INFO(o.output);
  REQUIRE(o.exit_code == 0);
  const auto octahedron_faces = layout_faces_named(o.output);
  REQUIRE(!octahedron_faces.empty());
  for (int f : octahedron_faces) REQUIRE((f >= 0 && f < 8));
}

TEST_CASE("quadmesh: an interrupt after the search aborts and leaves nothing", "[apps][interrupt]") {
  TempDir dir;
  const std::string out = dir.file("out");
  const std::string log = dir.file("quadmesh.log");
  const std::string script = "env -u DISPLAY " + std::string(QUADMESH_EXE) + " --layout " + kExample +
                             "fish_layout.obj " + kExample + "fish.obj --algo kraevoy --faces 20000 --out " + out +
                             " 2>" + log + " & pid=$!\nwhile ! grep -q 'quad meshing' " + log +
                             "; do sleep 0.02; done\nkill -TERM $pid\nwait $pid\necho exit=$?\n";
  const auto r = run_command("sh " + write_text(dir.file("interrupt.sh"), script), dir);
  std::ifstream log_in(log);
  std::stringstream text;
  text << log_in.rdbuf();
  INFO(r.output << text.str());
  REQUIRE(r.output.find("exit=143") != std::string::npos);
  REQUIRE(text.str().find("aborted") != std::string::npos);
  REQUIRE_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir.path())) REQUIRE(entry.path().filename().string()[0] != '.');
}
