// End-to-end tests of the collection tools: `make-layout`, `make-collection`
// and `embed-collection` (summary, failures, resuming after a kill).
#include "embed/mesh_validation.hpp"
#include "embed/polygon_soup.hpp"
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

using namespace embed;
using namespace embed::testing;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string exe(const char* path) { return std::string(path) + " "; }

std::string write_ids(const std::string& path, const std::vector<int>& ids) {
  std::ofstream out(path);
  for (int v : ids) out << v << '\n';
  return path;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// summary.csv as rows of named fields (the reason column is quoted and may hold commas).
std::vector<std::map<std::string, std::string>> read_summary_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"') {
        if (quoted && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
        else quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.emplace_back();
      } else {
        fields.back() += c;
      }
    }
    REQUIRE(fields.size() == header.size());
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

/// A torus of nu x nv quads, each split into two triangles, outward.
PolygonSoup torus(int nu, int nv) {
  PolygonSoup soup;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      soup.points.emplace_back((1 + 0.4 * std::cos(v)) * std::cos(u), (1 + 0.4 * std::cos(v)) * std::sin(u),
                               0.4 * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      soup.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return soup;
}

/// A collection: the cube layout as template; an easy model (landmarks at
/// the cube's corners on a sphere) and a deformed copy; optionally a hard
/// one (random landmarks on a finer sphere: branch-and-bound runs to its
/// time limit); a torus (genus mismatch); a model without landmarks.
struct Collection {
  std::string layout, models, landmarks;
  explicit Collection(const TempDir& dir, bool hard_model, bool bad_models) {
    layout = write_obj(dir.file("cube.obj"), shapes::cube_layout());
    models = dir.file("models");
    landmarks = dir.file("landmarks");
    fs::create_directories(models);
    fs::create_directories(landmarks);
    const PolygonSoup sphere = shapes::icosphere(8);
    const std::vector<int> corners = nearest_vertices(sphere, shapes::cube_layout());
    write_obj(models + "/a_sphere.obj", sphere);
    write_ids(landmarks + "/a_sphere.txt", corners);
    write_obj(models + "/b_deformed.obj", shapes::smooth_deformation(sphere, 3));
    write_ids(landmarks + "/b_deformed.vts", corners);
    if (hard_model) {
      const PolygonSoup fine = shapes::icosphere(32);
      write_obj(models + "/c_hard.obj", fine);
      write_ids(landmarks + "/c_hard.txt", shapes::random_vertices(8, static_cast<int>(fine.points.size()), 1));
    }
    if (bad_models) {
      write_obj(models + "/d_torus.obj", torus(24, 12));
      write_ids(landmarks + "/d_torus.txt", {0, 10, 20, 30, 40, 50, 60, 70});
      write_obj(models + "/e_no_landmarks.obj", sphere);
    }
  }
  std::string args(const std::string& out) const {
    return "--layout " + layout + " --models-dir " + models + " --landmarks-dir " + landmarks + " --out " + out;
  }
};

}  // namespace

TEST_CASE("make-layout: a sphere with 8 landmarks gives a closed 8-vertex triangle layout", "[apps][collection]") {
  TempDir dir;
  const PolygonSoup sphere = shapes::icosphere(6);
  const std::string mesh = write_obj(dir.file("sphere.obj"), sphere);
  const std::vector<int> landmarks = shapes::random_vertices(8, static_cast<int>(sphere.points.size()), 11);
  const std::string ids = write_ids(dir.file("sphere.txt"), landmarks);
  const auto r = run_command(exe(MAKE_LAYOUT_EXE) + mesh + " " + ids + " --out " + dir.file("layout.obj"), dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const PolygonSoup layout = read_polygon_soup(dir.file("layout.obj"));
  const SurfaceTopology t = validate_layout(layout);  // manifold, consistently oriented, genus 0
  REQUIRE(t.num_vertices == 8);
  REQUIRE(t.is_closed());
  REQUIRE(t.num_faces == 12);
  for (int i = 0; i < 8; ++i) REQUIRE((layout.points[i] - sphere.points[landmarks[i]]).norm() < 1e-12);
  // The same layout embeds into the sphere with the same landmark file.
  REQUIRE(run_command(exe(EMBED_EXE) + dir.file("layout.obj") + " " + mesh + " --landmarks " + ids +
                          " --algo kraevoy --quiet --out " + dir.file("embedded"),
                      dir)
              .exit_code == 0);
}

TEST_CASE("make-layout refuses bad input with exit 2 and writes nothing", "[apps][collection]") {
  TempDir dir;
  const std::string out = dir.file("layout.obj");
  const std::string sphere = write_obj(dir.file("sphere.obj"), shapes::icosphere(4));
  SECTION("too few landmarks for a sphere") {
    const auto r = run_command(exe(MAKE_LAYOUT_EXE) + sphere + " " + write_ids(dir.file("l.txt"), {1, 2, 3}) +
                                   " --out " + out, dir);
    REQUIRE(r.exit_code == 2);
    REQUIRE_THAT(r.output, Contains("needs at least 4 vertices"));
  }
  SECTION("landmark index out of range") {
    const auto r = run_command(exe(MAKE_LAYOUT_EXE) + sphere + " " + write_ids(dir.file("l.txt"), {1, 2, 3, 100000}) +
                                   " --out " + out, dir);
    REQUIRE(r.exit_code == 2);
    REQUIRE_THAT(r.output, Contains("l.txt: line 4: vertex index 100000 out of range"));
  }
  SECTION("a mesh that is not a triangle mesh") {
    const std::string cube = write_obj(dir.file("quads.obj"), shapes::cube_layout());
    const auto r = run_command(exe(MAKE_LAYOUT_EXE) + cube + " " + write_ids(dir.file("l.txt"), {0, 1, 2, 3}) +
                                   " --out " + out, dir);
    REQUIRE(r.exit_code == 2);
    REQUIRE_THAT(r.output, Contains("quads.obj: face 0 has 4 corners"));
  }
  SECTION("missing mesh") {
    const auto r = run_command(exe(MAKE_LAYOUT_EXE) + dir.file("none.obj") + " " + dir.file("none.txt") +
                                   " --out " + out, dir);
    REQUIRE(r.exit_code == 2);
    REQUIRE_THAT(r.output, Contains("none.obj"));
  }
  REQUIRE_FALSE(fs::exists(out));
}

TEST_CASE("make-collection: deformed copies with the same connectivity and landmarks", "[apps][collection]") {
  TempDir dir;
  const PolygonSoup sphere = shapes::icosphere(6);
  const std::string mesh = write_obj(dir.file("ball.obj"), sphere);
  const std::string ids = write_ids(dir.file("ball.txt"), {3, 50, 100, 200});
  const auto r = run_command(exe(MAKE_COLLECTION_EXE) + mesh + " " + ids + " --count 3 --seed 5 --out " +
                                 dir.file("c"), dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::vector<PolygonSoup> models;
  for (int k = 0; k < 3; ++k) {
    const std::string name = "ball_" + std::to_string(k);
    models.push_back(read_polygon_soup(dir.file("c/models/" + name + ".obj")));
    REQUIRE(models.back().faces == sphere.faces);
    validate_target(models.back());  // still closed, outward, no zero-area triangle
    REQUIRE(read_file(dir.file("c/landmarks/" + name + ".txt")) == "3\n50\n100\n200\n");
  }
  for (size_t v = 0; v < sphere.points.size(); ++v) REQUIRE((models[0].points[v] - sphere.points[v]).norm() < 1e-12);
  double moved = 0;
  for (size_t v = 0; v < sphere.points.size(); ++v) moved = std::max(moved, (models[1].points[v] - sphere.points[v]).norm());
  REQUIRE(moved > 0.05);
  // Reproducible: the same seed gives the same copies.
  REQUIRE(run_command(exe(MAKE_COLLECTION_EXE) + mesh + " " + ids + " --count 3 --seed 5 --out " + dir.file("d"), dir)
              .exit_code == 0);
  REQUIRE(read_file(dir.file("c/models/ball_2.obj")) == read_file(dir.file("d/models/ball_2.obj")));
  // A second collection into the same place would mix with the first.
  const auto again = run_command(exe(MAKE_COLLECTION_EXE) + mesh + " " + ids + " --count 2 --out " + dir.file("c"), dir);
  REQUIRE(again.exit_code == 1);
  REQUIRE_THAT(again.output, Contains("is not empty"));
}

TEST_CASE("embed-collection: a complete summary, bad models fail with their reason, the others succeed",
          "[apps][collection]") {
  TempDir dir;
  const Collection c(dir, false, true);
  const std::string out = dir.file("run");
  const auto r = run_command(exe(EMBED_COLLECTION_EXE) + c.args(out) + " --time-limit 20 --jobs 2", dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 3);  // not every model ok
  const auto rows = read_summary_csv(fs::path(out) / "summary.csv");
  REQUIRE(rows.size() == 4);
  std::map<std::string, std::map<std::string, std::string>> by_name;
  for (const auto& row : rows) by_name[row.at("model")] = row;
  for (const char* name : {"a_sphere", "b_deformed"}) {
    const auto& row = by_name.at(name);
    INFO(name);
    REQUIRE(row.at("status") == "ok");
    REQUIRE(row.at("landmarks") == "8");
    const double bnb = std::stod(row.at("bnb")), lower = std::stod(row.at("lower_bound"));
    // The lower bound, not the cost (B&B starts from these greedy costs):
    // LB <= optimum <= every complete embedding.
    for (const char* greedy : {"praun", "kraevoy", "schreiner", "shortest_first"})
      REQUIRE(lower <= std::stod(row.at(greedy)) + 1e-9);
    REQUIRE(lower <= bnb + 1e-9);
    REQUIRE(row.at("proven") == (std::stod(row.at("gap")) <= 0.01 ? "yes" : "no"));
    // The summary's cost is the model's own report's.
    std::ifstream report(fs::path(out) / "models" / name / "report.json");
    REQUIRE(std::abs(nlohmann::json::parse(report).at("cost").get<double>() - bnb) <= 1e-8 * bnb);
    // Its log keeps embed's messages, at least the last progress line (bounds, states).
    REQUIRE_THAT(read_file(fs::path(out) / "logs" / (std::string(name) + ".log")),
                 Contains("UB") && Contains("LB") && Contains("states"));
  }
  REQUIRE(by_name.at("d_torus").at("status") == "failed");
  REQUIRE_THAT(by_name.at("d_torus").at("reason"), Contains("genus 1"));
  REQUIRE(by_name.at("e_no_landmarks").at("status") == "failed");
  REQUIRE_THAT(by_name.at("e_no_landmarks").at("reason"), Contains("no landmark file"));
  std::ifstream json_in(fs::path(out) / "summary.json");
  const auto summary = nlohmann::json::parse(json_in);
  REQUIRE(summary.at("models").size() == 4);
  REQUIRE(summary.at("status_counts").at("ok") == 2);
  REQUIRE(summary.at("status_counts").at("failed") == 2);
  const auto& aggregate = summary.at("aggregate");
  REQUIRE(aggregate.at("models") == 4);
  REQUIRE(aggregate.at("ok") == 2);
  int proven = 0;
  for (const auto& row : rows) proven += row.at("status") == "ok" && std::stod(row.at("gap")) <= 0.01;
  REQUIRE(aggregate.at("proven_1_percent") == proven);
  REQUIRE(fs::file_size(fs::path(out) / "summary.png") > 1000);
}

TEST_CASE("embed-collection: a killed run resumes without redoing finished models", "[apps][collection]") {
  TempDir dir;
  const Collection c(dir, true, false);
  const std::string out = dir.file("run");
  // Start, wait until the first model has finished, kill the run (its
  // running embed process dies with it).
  const std::string script = "(" + exe(EMBED_COLLECTION_EXE) + c.args(out) +
                             " --time-limit 4 --jobs 1 --quiet & pid=$!; "
                             "for i in $(seq 600); do [ -f " + out + "/status/a_sphere.json ] && break; sleep 0.05; done; "
                             "kill -9 $pid; wait $pid; exit 0)";
  REQUIRE(run_command("bash -c '" + script + "'", dir).exit_code == 0);
  REQUIRE(fs::exists(fs::path(out) / "status" / "a_sphere.json"));
  // The job that was running died with the run (its command line names its --out).
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (const auto& entry : fs::directory_iterator("/proc")) {
    std::ifstream cmdline(entry.path() / "cmdline");
    std::string text((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
    REQUIRE(text.find(out + "/models/") == std::string::npos);
  }
  std::map<std::string, std::string> before;
  for (const auto& entry : fs::directory_iterator(fs::path(out) / "status"))
    before[entry.path().filename().string()] = read_file(entry.path());
  REQUIRE(before.size() < 3);  // the hard model runs 4 s: the kill came first

  const auto r = run_command(exe(EMBED_COLLECTION_EXE) + c.args(out) + " --time-limit 4 --jobs 1", dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  REQUIRE_THAT(r.output, Contains(std::to_string(3 - before.size()) + " models run, " +
                                  std::to_string(before.size()) + " already finished"));
  for (const auto& [name, text] : before) REQUIRE(read_file(fs::path(out) / "status" / name) == text);
  const auto rows = read_summary_csv(fs::path(out) / "summary.csv");
  REQUIRE(rows.size() == 3);
  for (const auto& row : rows) REQUIRE(row.at("status") == "ok");
  // No partial outputs are left behind.
  for (const auto& entry : fs::directory_iterator(fs::path(out) / "models"))
    REQUIRE(entry.path().filename().string().find(".tmp-") == std::string::npos);

  // A model whose status is lost counts as unfinished and is run again, alone.
  fs::remove(fs::path(out) / "status" / "b_deformed.json");
  const auto again = run_command(exe(EMBED_COLLECTION_EXE) + c.args(out) + " --time-limit 4", dir);
  REQUIRE_THAT(again.output, Contains("1 models run, 2 already finished"));
}

TEST_CASE("embed-collection refuses a bad template or directories with exit 2", "[apps][collection]") {
  TempDir dir;
  const Collection c(dir, false, false);
  const std::string broken = write_text(dir.file("broken.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  auto r = run_command(exe(EMBED_COLLECTION_EXE) + "--layout " + broken + " --models-dir " + c.models +
                           " --landmarks-dir " + c.landmarks + " --out " + dir.file("o"), dir);
  REQUIRE(r.exit_code == 2);
  REQUIRE_THAT(r.output, Contains("broken.obj"));
  r = run_command(exe(EMBED_COLLECTION_EXE) + "--layout " + c.layout + " --models-dir " + dir.file("nowhere") +
                      " --landmarks-dir " + c.landmarks + " --out " + dir.file("o"), dir);
  REQUIRE(r.exit_code == 2);
  REQUIRE_THAT(r.output, Contains("nowhere: models directory not found"));
  r = run_command(exe(EMBED_COLLECTION_EXE) + c.args(dir.file("o")) + " --only nobody", dir);
  REQUIRE(r.exit_code == 2);
  REQUIRE_THAT(r.output, Contains("no model named 'nobody'"));
  REQUIRE_FALSE(fs::exists(dir.file("o")));
}
