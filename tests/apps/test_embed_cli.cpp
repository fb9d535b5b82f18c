// End-to-end tests of the `embed` program: exit codes, outputs, refusals.
#include "embed/embedding_file.hpp"
#include "embed/layout.hpp"
#include "embed/polygon_soup.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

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
  return run_command(std::string(EMBED_EXE) + " " + args, dir);
}

const std::string kExample = std::string(LE_SOURCE_DIR) + "/examples/fish/";
nlohmann::json read_report(const std::string& out) {
  std::ifstream in(fs::path(out) / "report.json");
  return nlohmann::json::parse(in);
}

const char* kOutputs[] = {"paths.vtp", "patches.vtp", "embedding.glb", "refined.obj", "embedding.txt", "report.json"};

}  // namespace

TEST_CASE("embed: writes every output for the bundled example", "[apps]") {
  TempDir dir;
  const std::string out = dir.file("out");
  const auto r = run(kExample + "fish_layout.obj " + kExample + "fish.obj --algo kraevoy --out " + out, dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* name : kOutputs) REQUIRE(fs::file_size(fs::path(out) / name) > 0);
  // No staging directory is left behind.
  for (const auto& entry : fs::directory_iterator(dir.path())) REQUIRE(entry.path().filename().string()[0] != '.');

  const auto report = read_report(out);
  REQUIRE(report["algorithm"] == "kraevoy");
  REQUIRE(report["complete"] == true);
  double sum = 0;
  for (const auto& e : report["edges"]) sum += e["length"].get<double>();
  REQUIRE(report["cost"].get<double>() == Approx(sum).epsilon(1e-12));
  REQUIRE(report["edges"].size() == report["inputs"]["layout_topology"]["edges"].get<size_t>());
  REQUIRE(report["patches"]["count"] == report["inputs"]["layout_topology"]["faces"]);
  REQUIRE(report["patches"]["problems"].empty());

  // The embedding file loads back onto the same inputs with the same cost.
  ProblemOptions options;
  options.layout_path = kExample + "fish_layout.obj";
  options.target_path = kExample + "fish.obj";
  const Problem problem = load_problem(options);
  const Embedding loaded = read_embedding((fs::path(out) / "embedding.txt").string(), problem.layout, problem.target);
  REQUIRE(loaded.is_complete());
  REQUIRE(loaded.cost() == Approx(report["cost"].get<double>()).epsilon(1e-12));

  // The glTF loads, and its triangle count matches the refined mesh.
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, (fs::path(out) / "embedding.glb").string()));
  REQUIRE(model.meshes.size() == 1);
  const auto& triangles = model.meshes[0].primitives[0];
  REQUIRE(model.accessors[triangles.indices].count == 3 * report["refined_target"]["faces"].get<size_t>());
}

TEST_CASE("embed: usage errors exit with 1", "[apps]") {
  TempDir dir;
  REQUIRE(run("", dir).exit_code == 1);
  REQUIRE(run(kExample + "fish_layout.obj " + kExample + "fish.obj --algo magic", dir).exit_code == 1);
  REQUIRE(run(kExample + "fish_layout.obj " + kExample + "fish.obj --flip-layout --keep-orientation", dir).exit_code == 1);
  REQUIRE(run("--layout a.obj b.obj c.obj", dir).exit_code == 1);
  const auto help = run("--help", dir);
  REQUIRE(help.exit_code == 0);
  REQUIRE(help.output.find("Example") != std::string::npos);
}

TEST_CASE("embed: invalid input exits with 2, names the file and writes nothing", "[apps]") {
  TempDir dir;
  const std::string out = dir.file("out");
  const std::string layout = kExample + "fish_layout.obj";
  auto refused = [&](const std::string& target, const std::string& fragment, const std::string& extra = "") {
    const auto r = run(layout + " " + target + " --out " + out + " " + extra, dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 2);
    REQUIRE(r.output.find(fragment) != std::string::npos);
    REQUIRE_FALSE(fs::exists(out));
  };
  SECTION("missing file") { refused(dir.file("nope.obj"), "nope.obj"); }
  SECTION("empty file") { refused(write_text(dir.file("empty.obj"), ""), "empty.obj"); }
  SECTION("truncated file") {
    std::ifstream in(kExample + "fish.obj");
    std::stringstream text;
    text << in.rdbuf();
    const std::string half = text.str().substr(0, text.str().size() / 2);
    // Cut in the middle of the face list: faces refer to vertices that exist,
    // but the surface now has holes, so it is not closed any more.
    refused(write_text(dir.file("cut.obj"), half.substr(0, half.rfind('\n'))), "cut.obj");
  }
  SECTION("NaN coordinate") {
    refused(write_text(dir.file("nan.obj"), "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"),
            "non-finite");
  }
  SECTION("absurd header") { refused(write_text(dir.file("huge.off"), "OFF\n1000000000000 1 0\n0 0 0\n"), "huge.off"); }
  SECTION("non-manifold") {
    PolygonSoup s = shapes::icosphere(3);
    s.faces.push_back(s.faces[0]);
    refused(write_obj(dir.file("nm.obj"), s), "non-manifold");
  }
  SECTION("wrong genus") {
    const std::string torus = shared_data("github-odedstein-meshes/objects/torus/torus.obj");
    refused(torus, "genus 1");
  }
  SECTION("layout/landmark mismatch") {
    refused(kExample + "fish.obj", "landmarks", "--landmarks " + write_text(dir.file("l.txt"), "1\n2\n3\n"));
  }
}

TEST_CASE("embed: a blocked greedy order exits with 3 and reports it", "[apps]") {
  // Seeded random cube landmarks on which shortest-first blocks (see the
  // library test of the same situation).
  TempDir dir;
  const PolygonSoup sphere = shapes::icosphere(8);
  const auto landmarks = shapes::random_vertices(8, static_cast<int>(sphere.points.size()), 3);
  std::string lm;
  for (int v : landmarks) lm += std::to_string(v) + "\n";
  const std::string out = dir.file("out");
  const auto r = run(write_obj(dir.file("cube.obj"), shapes::cube_layout()) + " " +
                         write_obj(dir.file("sphere.obj"), sphere) + " --landmarks " +
                         write_text(dir.file("lm.txt"), lm) + " --algo greedy --keep-orientation --out " + out,
                     dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 3);
  const auto report = read_report(out);
  REQUIRE(report["complete"] == false);
  REQUIRE_FALSE(report["missing_edges"].empty());
}

TEST_CASE("embed: branch-and-bound reports bounds and writes their plot", "[apps]") {
  TempDir dir;
  const std::string out = dir.file("out");
  // A gap the greedy start already meets ends the search right after it: a
  // 3 s limit did not leave a loaded machine under the sanitizers the time
  // for the greedy start (no incumbent, exit 3).
  const auto r = run(kExample + "fish_layout.obj " + kExample + "fish.obj --gap 0.3 --time-limit 60 --threads 1 --out " + out,
                     dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_report(out);
  REQUIRE(report["algorithm"] == "bnb");
  REQUIRE(report["branch_and_bound"]["settings"]["priority"] == "mixed");
  for (const char* key : {"cost", "lower_bound", "gap", "proven", "time_to_best_s", "nodes"}) REQUIRE(report.contains(key));
  REQUIRE(report["lower_bound"].get<double>() <= report["cost"].get<double>());
  REQUIRE(report["interrupted"] == false);
  std::ifstream csv(fs::path(out) / "bounds.csv");
  std::string header;
  std::getline(csv, header);
  REQUIRE(header == "time_s,upper_bound,lower_bound");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  REQUIRE(rows == static_cast<int>(report["bound_events"].size()));
  // A PNG signature.
  std::ifstream png(fs::path(out) / "bounds.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  REQUIRE(std::string(magic + 1, 3) == "PNG");
}

TEST_CASE("embed: an unusable --out is a usage error, found before any work", "[apps]") {
  TempDir dir;
  const std::string file = write_text(dir.file("plain"), "x");
  const auto r = run(kExample + "fish_layout.obj " + kExample + "fish.obj --out " + file, dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 1);
  REQUIRE(r.output.find("--out") != std::string::npos);
  REQUIRE(run(kExample + "fish_layout.obj " + kExample + "fish.obj --out ''", dir).exit_code == 1);
}

TEST_CASE("embed --smooth: smoothed paths in the outputs, lengths before and after in the report", "[apps]") {
  TempDir dir;
  const std::string out = dir.file("out");
  const auto r =
      run(kExample + "fish_layout.obj " + kExample + "fish.obj --algo kraevoy --smooth --smooth-rounds 2 --out " + out,
          dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto report = read_report(out);
  const auto& s = report["smoothing"];
  REQUIRE(s["rounds"] == 2);
  REQUIRE(s["length_after_round"].size() == 2);
  REQUIRE(s["length_before"].get<double>() == Approx(report["cost"].get<double>()).epsilon(1e-9));
  // Per-edge lengths are the smoothed paths'.
  double sum = 0;
  for (const auto& e : report["edges"]) sum += e["length"].get<double>();
  REQUIRE(sum == Approx(s["length_after"].get<double>()).epsilon(1e-9));
  REQUIRE(s["retraced"].get<int>() + s["kept"].get<int>() == 2 * static_cast<int>(report["edges"].size()));
  REQUIRE(report["refined_target"]["vertices"].get<int>() > report["inputs"]["target_topology"]["vertices"].get<int>());
}

TEST_CASE("embed: without the greedy start, the lower bound is below every greedy order's cost", "[apps]") {
  // LB <= optimum <= any complete embedding; with the greedy start the cost
  // side would hold by construction, so the search runs from scratch.
  TempDir dir;
  const std::string inputs = kExample + "fish_layout.obj " + kExample + "fish.obj";
  const auto r = run(inputs + " --no-greedy-init --time-limit 3 --threads 1 --out " + dir.file("bnb"), dir);
  INFO(r.output);
  REQUIRE((r.exit_code == 0 || r.exit_code == 3));
  const auto bnb = read_report(dir.file("bnb"));
  REQUIRE(bnb["branch_and_bound"]["greedy_costs"].empty());
  const double lower_bound = bnb["lower_bound"].get<double>();
  REQUIRE(lower_bound > 0);
  int complete = 0;
  for (const char* algo : {"greedy", "praun", "kraevoy", "schreiner"}) {
    const std::string out = dir.file(algo);
    const auto g = run(inputs + " --algo " + algo + " --out " + out, dir);
    if (g.exit_code != 0) continue;
    ++complete;
    INFO(algo);
    REQUIRE(lower_bound <= read_report(out)["cost"].get<double>() + 1e-9);
    for (const auto& e : bnb["bound_events"])
      if (!e["lower_bound"].is_null()) REQUIRE(e["lower_bound"].get<double>() <= read_report(out)["cost"].get<double>() + 1e-9);
  }
  REQUIRE(complete > 0);
}

TEST_CASE("embed: SIGTERM writes the best embedding so far with its bounds, marked interrupted", "[apps][interrupt]") {
  // On the fish with landmarks at the control mesh's vertices (not their
  // limit points, where the greedy start is within 0.1%) the gap stalls
  // near 5%, so without a time limit only the signal ends the run. The
  // signal waits for the staging folder: by then the handler is installed.
  TempDir dir;
  const std::string out = dir.file("out");
  const std::string script = std::string(EMBED_EXE) + " " + kExample + "fish_layout.obj " + kExample +
                             "fish.obj --snap vertices --time-limit inf --out " + out + " 2>" + dir.file("embed.log") +
                             " & pid=$!\ncd " + dir.path().string() +
                             "\nwhile ! ls -a | grep -q '^[.]out[.]tmp-'; do sleep 0.05; done\nsleep 1\n"
                             "kill -TERM $pid\nwait $pid\necho exit=$?\n";
  const auto r = run_command("sh " + write_text(dir.file("interrupt.sh"), script), dir);
  std::ifstream log_in(dir.file("embed.log"));
  std::stringstream log;
  log << log_in.rdbuf();
  INFO(r.output << log.str());
  REQUIRE(r.output.find("exit=143") != std::string::npos);
  REQUIRE(log.str().find("terminated: stopping the search") != std::string::npos);
  const auto report = read_report(out);
  REQUIRE(report["interrupted"] == true);
  REQUIRE(report["complete"] == true);
  REQUIRE(report["branch_and_bound"]["timed_out"] == false);
  REQUIRE(report["lower_bound"].get<double>() <= report["cost"].get<double>());
  REQUIRE_FALSE(report["bound_events"].empty());
  // The written embedding is the reported one.
  ProblemOptions options;
  options.layout_path = kExample + "fish_layout.obj";
  options.target_path = kExample + "fish.obj";
  options.snap = LayoutSnap::Vertices;
  const Problem problem = load_problem(options);
  const Embedding loaded = read_embedding((fs::path(out) / "embedding.txt").string(), problem.layout, problem.target);
  REQUIRE(loaded.is_complete());
  REQUIRE(loaded.cost() == Approx(report["cost"].get<double>()).epsilon(1e-12));
  for (const auto& entry : fs::directory_iterator(dir.path())) REQUIRE(entry.path().filename().string()[0] != '.');
  for (const auto& entry : fs::directory_iterator(out))
    REQUIRE(entry.path().filename().string().rfind(".tmp-", 0) != 0);
}

TEST_CASE("embed: --out refuses another tool's folder, --force and its own folder are replaced whole", "[apps]") {
  TempDir dir;
  const std::string out = dir.file("out");
  const std::string inputs = kExample + "fish_layout.obj " + kExample + "fish.obj --algo kraevoy --out " + out;
  fs::create_directories(out);
  write_text((fs::path(out) / "quads.obj").string(), "v 0 0 0\n");
  const auto refused = run(inputs, dir);
  INFO(refused.output);
  REQUIRE(refused.exit_code == 1);
  REQUIRE(refused.output.find(out) != std::string::npos);
  REQUIRE(refused.output.find("quads.obj") != std::string::npos);
  REQUIRE(refused.output.find("--force") != std::string::npos);
  // Untouched, and no staging folder left inside.
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(out)) names.push_back(entry.path().filename().string());
  REQUIRE(names == std::vector<std::string>{"quads.obj"});

  const auto forced = run(inputs + " --force", dir);
  INFO(forced.output);
  REQUIRE(forced.exit_code == 0);
  REQUIRE_FALSE(fs::exists(fs::path(out) / "quads.obj"));
  REQUIRE(fs::exists(fs::path(out) / "report.json"));

  // A bnb run leaves bounds.png; a greedy run into the same folder replaces
  // it whole, so no stale plot stays beside the new report.
  const std::string fish = kExample + "fish_layout.obj " + kExample + "fish.obj";
  // 5 s: under the sanitizers on a loaded machine 1 s can end before the
  // greedy start has a complete order (exit 3).
  REQUIRE(run(fish + " --time-limit 5 --threads 1 --out " + out, dir).exit_code == 0);
  REQUIRE(fs::exists(fs::path(out) / "bounds.png"));
  REQUIRE(run(inputs, dir).exit_code == 0);
  REQUIRE_FALSE(fs::exists(fs::path(out) / "bounds.png"));
  REQUIRE(read_report(out)["algorithm"] == "kraevoy");
}

TEST_CASE("embed: --time-limit must be positive seconds, said in one short line", "[apps]") {
  TempDir dir;
  const std::string inputs = kExample + "fish_layout.obj " + kExample + "fish.obj --out " + dir.file("out");
  for (const char* bad : {"0", "-1", "soon"}) {
    const auto r = run(inputs + " --time-limit " + bad, dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 1);
    REQUIRE(r.output.find("positive number of seconds") != std::string::npos);
    REQUIRE(r.output.size() < 400);
    REQUIRE_FALSE(fs::exists(dir.file("out")));
  }
  const auto help = run("--help", dir);
  REQUIRE(help.output.find("default 30 s") != std::string::npos);
}

TEST_CASE("embed: a layout used against the target's orientation warns, whatever the flags", "[apps]") {
  // The cube layout on a sphere (fast; the fish behaves the same): mirrored
  // and kept as it is, and the correct one reversed.
  TempDir dir;
  const PolygonSoup layout = shapes::cube_layout();
  const std::string correct = write_obj(dir.file("cube.obj"), layout);
  const std::string mirrored = write_obj(dir.file("mirrored.obj"), reversed(layout));
  const std::string target = write_obj(dir.file("sphere.obj"), shapes::icosphere(8));
  for (const std::string& args : {mirrored + " " + target + " --keep-orientation", correct + " " + target + " --flip-layout"}) {
    const std::string out = dir.file("out");
    const auto r = run(args + " --algo kraevoy --force --out " + out, dir);
    INFO(args << "\n" << r.output);
    REQUIRE(r.output.find("faces against the target's normals: the embedding is then a mirror image") !=
            std::string::npos);
    const auto report = read_report(out);
    bool listed = false;
    for (const auto& w : report["warnings"]) listed |= w.get<std::string>().find("mirror image") != std::string::npos;
    REQUIRE(listed);
  }
  // The correct layout as it is, and the mirrored one left to the automatic flip: no such warning.
  for (const std::string& args : {correct + " " + target, mirrored + " " + target}) {
    const auto plain = run(args + " --algo kraevoy --force --out " + dir.file("out"), dir);
    INFO(args << "\n" << plain.output);
    REQUIRE(plain.exit_code == 0);
    REQUIRE(plain.output.find("mirror image") == std::string::npos);
  }
}
