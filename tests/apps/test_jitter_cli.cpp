// End-to-end tests of the `jitter-experiment` program: outputs, their
// consistency with an independent recomputation of the jump flags, refusals.
#include "embed/shapes.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

using namespace embed;
using namespace embed::testing;
namespace fs = std::filesystem;

namespace {

CommandResult run(const std::string& args, const TempDir& dir) {
  return run_command(std::string(JITTER_EXE) + " " + args, dir);
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

const char* kMethods[] = {"praun", "kraevoy", "schreiner", "greedy", "bnb"};
const char* kOutputs[] = {"jitter.csv", "jitter.json", "jitter.png"};

/// A cube layout on a 720-face sphere, landmarks at the nearest vertices of its corners.
struct SphereCase {
  std::string layout, target, landmarks;
  explicit SphereCase(const TempDir& dir) {
    const PolygonSoup sphere = shapes::icosphere(6), cube = shapes::cube_layout();
    layout = write_obj(dir.file("cube.obj"), cube);
    target = write_obj(dir.file("sphere.obj"), sphere);
    std::string lm;
    for (int v : nearest_vertices(sphere, cube)) lm += std::to_string(v) + "\n";
    landmarks = write_text(dir.file("cube.txt"), lm);
  }
  std::string args() const { return "--layout " + layout + " " + target + " --landmarks " + landmarks; }
};

}  // namespace

TEST_CASE("jitter-experiment: one row per step, B&B's lower bound below every greedy cost, jumps as defined", "[apps]") {
  TempDir dir;
  const SphereCase c(dir);
  const std::string out = dir.file("out");
  const int steps = 4;
  const auto r = run(c.args() + " --steps " + std::to_string(steps) +
                         " --hops 1 --seed 3 --time-limit 10 --threads 1 -q --out " + out,
                     dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* name : kOutputs) REQUIRE(fs::file_size(fs::path(out) / name) > 0);
  for (const char* m : kMethods) REQUIRE(r.output.find(m) != std::string::npos);  // the table

  const auto rows = read_csv(fs::path(out) / "jitter.csv");
  REQUIRE(rows.size() == 1 + steps + 1);
  const auto& header = rows[0];
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<size_t>(it - header.begin());
  };
  for (size_t k = 1; k < rows.size(); ++k) REQUIRE(rows[k].size() == header.size());

  std::ifstream in(fs::path(out) / "jitter.json");
  const auto report = nlohmann::json::parse(in);
  REQUIRE(report["steps"].size() == steps + 1);
  const double slack = report["jump_criterion"]["relative_slack"].get<double>();

  std::map<std::string, int> jumps;
  std::map<std::string, double> ratio;
  for (int k = 0; k <= steps; ++k) {
    const auto& row = rows[k + 1];
    const auto& step = report["steps"][k];
    REQUIRE(std::stoi(row[column("step")]) == k);
    REQUIRE(std::stod(row[column("mean_travel")]) == Approx(step["mean_travel"].get<double>()));
    const double bnb = std::stod(row[column("bnb_cost")]);
    REQUIRE(std::stod(row[column("bnb_lower_bound")]) <= bnb + 1e-9);
    for (const char* m : kMethods) {
      const std::string cost = row[column(std::string(m) + "_cost")];
      REQUIRE(step["runs"][m]["complete"].get<bool>() == !cost.empty());
      // The lower bound, not the cost: B&B starts from the greedy orders.
      if (!cost.empty()) REQUIRE(std::stod(row[column("bnb_lower_bound")]) <= std::stod(cost) + 1e-9);
    }
    if (k == 0) continue;
    // The threshold recomputed from the landmarks' travel: every cube corner
    // has valence 3.
    const auto& before = report["steps"][k - 1];
    double moved = 0;
    for (size_t l = 0; l < 8; ++l)
      moved += step["travel"][l].get<double>() - before["travel"][l].get<double>();
    REQUIRE(moved > 0);
    REQUIRE(std::stod(row[column("motion_bound")]) == Approx(3 * moved));
    for (const char* m : kMethods) {
      const std::string flag = row[column(std::string(m) + "_jump")];
      const std::string now = row[column(std::string(m) + "_cost")], then = rows[k][column(std::string(m) + "_cost")];
      if (now.empty() || then.empty()) {
        REQUIRE(flag.empty());
        continue;
      }
      const double a = std::stod(then), b = std::stod(now);
      const double threshold = 3 * moved + slack * std::max(a, b);
      const bool jump = std::abs(b - a) > threshold;
      ratio[m] = std::max(ratio[m], std::abs(b - a) / threshold);
      REQUIRE(flag == (jump ? "1" : "0"));
      REQUIRE(step["runs"][m]["jump"].get<bool>() == jump);
      jumps[m] += jump;
    }
  }
  for (const char* m : kMethods) {
    REQUIRE(report["jump_counts"][m].get<int>() == jumps[m]);
    REQUIRE(report["max_change_ratio"][m].get<double>() == Approx(ratio[m]));
  }
}

TEST_CASE("jitter-experiment: the same seed gives the same walk", "[apps]") {
  TempDir dir;
  const SphereCase c(dir);
  auto walk = [&](const std::string& name, int seed) {
    const std::string out = dir.file(name);
    const auto r = run(c.args() + " --steps 3 --step-length 0.3 --seed " + std::to_string(seed) +
                           " --time-limit 5 --threads 1 -q --out " + out,
                       dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    std::ifstream in(fs::path(out) / "jitter.json");
    const auto report = nlohmann::json::parse(in);
    REQUIRE(report["settings"]["step_length"].get<double>() == 0.3);
    REQUIRE(report["settings"]["hops_per_step"].is_null());
    nlohmann::json landmarks = nlohmann::json::array();
    for (const auto& s : report["steps"]) landmarks.push_back(s["landmarks"]);
    return landmarks;
  };
  const auto a = walk("a", 5), b = walk("b", 5), other = walk("c", 6);
  REQUIRE(a == b);
  REQUIRE(a != other);
}

TEST_CASE("jitter-experiment: refuses bad input and writes nothing", "[apps]") {
  TempDir dir;
  const SphereCase c(dir);
  const std::string out = dir.file("out");
  auto refused = [&](const std::string& args, int code, const std::string& fragment) {
    const auto r = run(args + " --time-limit 1 --threads 1 -q --out " + out, dir);
    INFO(r.output);
    REQUIRE(r.exit_code == code);
    REQUIRE(r.output.find(fragment) != std::string::npos);
    REQUIRE_FALSE(fs::exists(out));
    for (const auto& entry : fs::directory_iterator(dir.path())) REQUIRE(entry.path().filename().string()[0] != '.');
  };
  SECTION("no steps") { refused(c.args() + " --steps 0", 1, "--steps"); }
  SECTION("a step longer than the target") {
    refused(c.args() + " --steps 1 --step-length 1e9", 1, "exceeds the target's bounding-box diagonal");
  }
  SECTION("hops and step length") { refused(c.args() + " --hops 2 --step-length 0.1", 1, "excludes"); }
  SECTION("missing target") { refused("--layout " + c.layout + " " + dir.file("nope.obj"), 2, "nope.obj"); }
  SECTION("landmarks for another layout") {
    refused("--layout " + c.layout + " " + c.target + " --landmarks " + write_text(dir.file("l.txt"), "1\n2\n3\n"),
            2, "l.txt");
  }
}
