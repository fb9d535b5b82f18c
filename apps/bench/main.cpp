// embed-bench: a fixed suite of embedding problems. Modes:
//   greedy    one row per case and greedy order (cost, time, search work)
//   bnb       one row per case: greedy costs, B&B cost, bounds, gap, times, nodes
//   ablation  B&B per case with each feature switched off in turn (paper
//             Fig. 12), a table of times to proof and a PNG of the share of
//             cases finished over time
//   quad      embedding (--embed-algo), smoothing, quad mesh and its quality,
//             with and without smoothing, one row each
//   map       model pairs with a common layout (synthetic, yang2020, a
//             make-collection copy): embedding both, smoothing, the
//             cross-parameterization, its flips and distortion both ways
// Not a test: numbers go to docs/BENCHMARKS.md. The suite is in suite.cpp,
// the modes in modes.cpp.
#include "modes.hpp"
#include "suite.hpp"

#include "embed/branch_and_bound.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"Runs the embedding benchmark suite and prints one row per case (and algorithm).", "embed-bench"};
  std::string data = "../shared/data", filter, mode = "greedy", plot;
  std::vector<std::string> algo_names = {"greedy", "praun", "kraevoy", "schreiner"};
  embed::BranchAndBoundSettings bnb;
  bnb.time_limit_s = 60;
  app.add_option("--mode", mode, "greedy, bnb, ablation, quad or map")
      ->check(CLI::IsMember({"greedy", "bnb", "ablation", "quad", "map"}));
  std::string embed_algo = "kraevoy";
  app.add_option("--embed-algo", embed_algo, "quad and map modes: embedding algorithm (bnb uses --time-limit)")
      ->check(CLI::IsMember({"bnb", "greedy", "praun", "kraevoy", "schreiner"}))
      ->default_val("kraevoy");
  app.add_option("--data", data, "folder of the shared test data")->default_val("../shared/data");
  app.add_option("--filter", filter, "run only cases whose name contains this text");
  app.add_option("--algos", algo_names, "greedy mode: algorithms to run")->default_str("greedy praun kraevoy schreiner");
  app.add_option("--time-limit", bnb.time_limit_s, "bnb/ablation: seconds per run (quad, map with --embed-algo bnb: per model)")->default_val(60);
  app.add_option("--node-limit", bnb.node_limit, "bnb/ablation: states expanded per run (for comparisons that must not depend on the machine's speed)");
  app.add_option("--threads", bnb.threads, "bnb/ablation: worker threads (0 = all)")->default_val(1);
  app.add_option("--gap", bnb.gap, "bnb/ablation: relative optimality gap")->default_val(0.01);
  app.add_option("--plot", plot, "ablation: PNG of the share of cases finished over time");
  std::string priority = "mixed";
  app.add_option("--priority", priority, "bnb: mixed, conflicts-lb (|C(s)| x lower bound) or lb (best first)")
      ->check(CLI::IsMember({"mixed", "conflicts-lb", "lb"}))
      ->default_val("mixed");
  CLI11_PARSE(app, argc, argv);
  bnb.priority = *embed::parse_priority(priority);
  // Without its data the suite would shrink to the synthetic spheres, a
  // table that looks complete.
  if (!std::filesystem::is_directory(data)) {
    std::cerr << "error: data folder '" << data << "' not found (--data; see docs/DATA.md)\n";
    return 2;
  }

  std::vector<bench::Case> cases;
  for (auto& c : bench::suite(data, mode == "quad"))
    if (filter.empty() || c.name.find(filter) != std::string::npos) cases.push_back(std::move(c));
  if (cases.empty() && mode != "map") {
    std::cerr << "error: no case of the suite matches --filter '" << filter << "'\n";
    return 2;
  }
  if (mode == "greedy") bench::run_greedy(cases, algo_names);
  else if (mode == "bnb") bench::run_bnb(cases, bnb);
  else if (mode == "quad") bench::run_quad(cases, embed_algo, bnb.time_limit_s);
  else if (mode == "map") bench::run_map(data, filter, embed_algo, bnb.time_limit_s);
  else bench::run_ablation(cases, bnb, plot);
  return 0;
}
