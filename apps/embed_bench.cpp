// embed-bench: a fixed suite of embedding problems; prints one row per case
// and algorithm (cost, completeness, time, search work, peak memory).
// Not a test: numbers go to docs/BENCHMARKS.md.
#include "embed/greedy.hpp"
#include "embed/problem.hpp"
#include "embed/shapes.hpp"

#include <CLI/CLI.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>

namespace {

struct Case {
  std::string name;
  std::function<embed::Problem()> load;
};

long peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

embed::Problem from_files(const std::string& target, const std::string& layout, const std::string& landmarks,
                          bool fit) {
  embed::ProblemOptions o;
  o.target_path = target;
  o.layout_path = layout;
  o.landmarks_path = landmarks;
  o.fit_layout_to_target = fit;
  return embed::load_problem(o);
}

/// Cube layout on a 20480-face icosphere with seeded random landmarks; the
/// layout orientation is chosen as load_problem would.
embed::Problem sphere_cube(std::uint64_t seed) {
  embed::Problem p;
  p.target_soup = embed::shapes::icosphere(32);
  p.target_topology = embed::validate_target(p.target_soup);
  p.target = embed::RefinableMesh(p.target_soup);
  p.layout_soup = embed::shapes::cube_layout();
  p.layout_topology = embed::validate_layout(p.layout_soup);
  p.layout = embed::make_layout_mesh(p.layout_soup);
  p.landmarks = embed::shapes::random_vertices(8, p.target.num_vertices(), seed);
  p.opposed_area_fraction = embed::opposed_area_fraction(p.layout, p.target, p.landmarks);
  if (p.opposed_area_fraction >= 0.8) {
    p.layout_soup = embed::reversed(p.layout_soup);
    p.layout = embed::make_layout_mesh(p.layout_soup);
    p.layout_flipped = true;
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs the embedding benchmark suite and prints one row per case and algorithm.", "embed-bench"};
  std::string data = "../shared/data", filter;
  std::vector<std::string> algo_names = {"greedy", "praun", "kraevoy", "schreiner"};
  app.add_option("--data", data, "folder of the shared test data")->default_val("../shared/data");
  app.add_option("--filter", filter, "run only cases whose name contains this text");
  app.add_option("--algos", algo_names, "algorithms to run")->default_str("greedy praun kraevoy schreiner");
  CLI11_PARSE(app, argc, argv);

  const std::string alexh = data + "/github-7-AlexH-layout-embedding-optimization/data/";
  const std::string oded = data + "/github-odedstein-meshes/objects/";
  const std::string synth = data + "/synthetic/";
  std::vector<Case> cases;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    cases.push_back({"sphere20k-cube-s" + std::to_string(seed), [seed] { return sphere_cube(seed); }});
  auto file_case = [&](const std::string& name, const std::string& t, const std::string& l, const std::string& lm,
                       bool fit) {
    if (!std::filesystem::exists(t)) return;
    cases.push_back({name, [=] { return from_files(t, l, lm, fit); }});
  };
  file_case("alexh-cube", alexh + "Cube/cube.obj", alexh + "Cube/cube_layout.obj", "", false);
  file_case("alexh-spot", alexh + "Spot/spot.obj", alexh + "Spot/spot_layout.obj", "", false);
  file_case("alexh-bunny", alexh + "Bunny/bunny.obj", alexh + "Bunny/bunny_layout.obj", "", true);
  for (const char* m : {"fish", "spot"})
    file_case(std::string("oded-") + m + "-low", oded + m + "/" + m + "_low_resolution.obj",
              oded + m + "/" + m + "_control_mesh.obj", "", false);
  file_case("oded-penguin", oded + "penguin/penguin.obj", oded + "penguin/penguin_control_mesh.obj", "", false);
  for (const char* s : {"sphere_f5120_fps_s1", "ellipsoid_f8000_random_s2", "bumpy_f20480_fps_s3",
                        "dumbbell_f20480_fps_s4"})
    for (const char* l : {"cube", "octahedron", "icosahedron"})
      file_case(std::string(s) + "-" + l, synth + s + "/target.obj", synth + s + "/layout_" + l + ".obj",
                synth + s + "/landmarks_" + l + ".vts", false);

  const std::map<std::string, embed::GreedyAlgorithm> algorithms = {
      {"greedy", embed::GreedyAlgorithm::ShortestFirst},
      {"praun", embed::GreedyAlgorithm::Praun},
      {"kraevoy", embed::GreedyAlgorithm::Kraevoy},
      {"schreiner", embed::GreedyAlgorithm::Schreiner}};
  std::printf("%-36s %-10s %8s %7s %6s %12s %10s %12s %8s\n", "case", "algorithm", "layout_E", "target_V", "done",
              "cost", "time_s", "settled", "rss_MiB");
  for (const auto& c : cases) {
    if (!filter.empty() && c.name.find(filter) == std::string::npos) continue;
    const embed::Problem problem = c.load();
    for (const auto& name : algo_names) {
      embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
      const embed::GreedyResult r = embed::embed_greedy(embedding, {algorithms.at(name)});
      std::printf("%-36s %-10s %8zu %7d %6s %12.4f %10.3f %12lld %8ld\n", c.name.c_str(), name.c_str(),
                  problem.layout.n_edges(), problem.target.num_vertices(), r.complete ? "yes" : "NO", r.cost,
                  r.seconds, r.settled_nodes, peak_rss_mib());
      std::fflush(stdout);
    }
  }
  return 0;
}
