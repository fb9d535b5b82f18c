// jitter-experiment: the robustness experiment of the paper's Fig. 13.
// Landmarks walk over the target; at each step every algorithm embeds the
// layout again, and sudden cost changes (paths switching homotopy class)
// are counted. Thin by design: parse, call libembed, write.
#include "io/embedding_cli.hpp"
#include "io/report_errors.hpp"

#include "embed/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/bounds_plot.hpp"
#include "jitter/jitter_experiment.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };

using Clock = std::chrono::steady_clock;
using apps::Json;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const char* kDescription = R"(Robustness of the embedding to landmark motion (Born et al. 2021, Fig. 13).

Each landmark walks along target edges (a seeded, non-backtracking random
walk; landmarks stay distinct and interior) in --steps K steps of --hops H
edges or of at least --step-length X. At step 0 (the original landmarks) and
after every step, the layout is embedded with praun, kraevoy, schreiner,
greedy (shortest first) and bnb (branch-and-bound, --time-limit per run).

A step is a jump of a method's cost (a path changed homotopy class) when
  |cost_k - cost_(k-1)| > sum_l deg(l) d_l + slack * max(cost_(k-1), cost_k),
deg(l) the layout valence of landmark l and d_l its travel in the step:
motion alone changes the shortest length within a homotopy class by at most
sum_l deg(l) d_l; --jump-slack absorbs the B&B gap and the discretisation.

Outputs in --out DIR (written atomically: all or nothing):
  jitter.csv   one row per step: mean travel, costs, B&B lower bound, jump flags
  jitter.json  settings, the jump criterion, per step and method cost and
               completeness, jump counts per method
  jitter.png   cost against mean travel distance, one line per method

Exit codes: 0 ok, 1 usage error, 2 invalid input, 4 internal error.

Example:
  jitter-experiment --layout ../shared/data/synthetic/sphere_f5120_fps_s1/layout_cube.obj \
    ../shared/data/synthetic/sphere_f5120_fps_s1/target.obj \
    --landmarks ../shared/data/synthetic/sphere_f5120_fps_s1/landmarks_cube.vts --steps 10 --out out/jitter
)";

}  // namespace

int main(int argc, char** argv) {
  const auto t_start = Clock::now();
  CLI::App app{kDescription, "jitter-experiment"};
  apps::EmbeddingCli cli;
  cli.add_options(app, /*with_algorithm=*/false);
  // Many B&B runs: a finite default keeps the experiment bounded.
  app.get_option("--time-limit")->default_val(10);
  std::string out_dir = "jitter_out";
  app.add_option("--out", out_dir, "output directory")->default_val("jitter_out");
  jitter::JitterOptions options;
  auto& walk = options.walk;
  app.add_option("--steps", walk.steps, "K: steps of the walk after the start")
      ->check(CLI::Range(1, 100000))
      ->default_val(10);
  auto* hops = app.add_option("--hops", walk.hops_per_step, "edges each landmark walks per step")
                   ->check(CLI::Range(1, 100000))
                   ->default_val(2);
  app.add_option("--step-length", walk.step_length,
                 "instead of --hops: each landmark walks until it has travelled this far in the step")
      ->check(CLI::PositiveNumber)
      ->excludes(hops);
  app.add_option("--seed", walk.seed, "seed of the walk")->default_val(1);
  app.add_option("--jump-slack", options.criterion.relative_slack,
                 "relative slack of the jump threshold (>= the B&B --gap)")
      ->check(CLI::Range(0.0, 1.0))
      ->default_val(0.02);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  embed::ProblemOptions problem_options;
  try {
    problem_options = cli.problem_options();
  } catch (const apps::UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kUsage;
  }
  options.settings = cli.embed_settings();
  // One progress line per run instead of the search's own.
  options.settings.branch_and_bound.progress = nullptr;
  const bool quiet = cli.quiet();
  if (!quiet)
    options.progress = [](const jitter::JitterProgress& p) {
      std::fprintf(stderr, "[step %d/%d] %-9s %s %.6g  %.2f s\n", p.step, p.steps,
                   embed::to_string(p.run->algorithm).c_str(), p.run->complete ? "cost" : "INCOMPLETE, cost",
                   p.run->cost, p.run->seconds);
    };

  const auto out = apps::open_output(out_dir);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    const embed::Problem problem = embed::load_problem(problem_options);
    const double load_s = seconds_since(t_start);
    for (const auto& w : problem.warnings) std::cerr << "warning: " << w << '\n';
    // A step longer than the whole target would walk (nearly) for ever.
    Eigen::AlignedBox3d box;
    for (const auto& p : problem.target_soup.points) box.extend(p);
    if (walk.step_length > box.diagonal().norm()) {
      std::cerr << "error: --step-length " << walk.step_length << " exceeds the target's bounding-box diagonal ("
                << box.diagonal().norm() << ")\n";
      return kUsage;
    }

    const jitter::JitterResult result =
        jitter::run_jitter_experiment(problem.layout, problem.target, problem.landmarks, options);

    std::vector<std::string> names;
    for (auto a : options.algorithms) names.push_back(embed::to_string(a));
    const size_t bnb = std::find(options.algorithms.begin(), options.algorithms.end(),
                                 embed::Algorithm::BranchAndBound) - options.algorithms.begin();

    {
      std::ofstream csv(out->file("jitter.csv"));
      csv.precision(17);
      csv << "step,mean_travel,motion_bound";
      for (const auto& n : names) csv << ',' << n << "_cost";
      csv << ",bnb_lower_bound";
      for (const auto& n : names) csv << ',' << n << "_jump";
      csv << '\n';
      for (size_t k = 0; k < result.steps.size(); ++k) {
        const auto& s = result.steps[k];
        csv << k << ',' << s.mean_travel << ',' << s.motion_bound;
        for (const auto& r : s.runs) {
          csv << ',';
          if (r.complete) csv << r.cost;
        }
        csv << ',' << *s.runs[bnb].lower_bound;
        for (const auto& j : result.jumps) {
          csv << ',';
          if (k > 0 && j.jumps[k - 1]) csv << (*j.jumps[k - 1] ? 1 : 0);
        }
        csv << '\n';
      }
      if (!csv) throw std::runtime_error("cannot write jitter.csv");
    }

    io::LinePlot plot;
    // The target's folder and name: enough to tell runs apart, short enough for the title.
    const std::filesystem::path target_path(problem_options.target_path);
    plot.title = "cost under landmark motion: " +
                 (target_path.parent_path().filename() / target_path.filename()).string();
    plot.x_label = "mean travel distance of the landmarks";
    plot.y_label = "total path length";
    for (size_t a = 0; a < names.size(); ++a) {
      io::LineSeries series{names[a], {}};
      for (const auto& s : result.steps)
        series.points.push_back({s.mean_travel, s.runs[a].complete ? s.runs[a].cost : std::nan("")});
      plot.series.push_back(series);
    }
    io::write_line_plot(out->file("jitter.png").string(), plot);

    Json steps = Json::array();
    for (size_t k = 0; k < result.steps.size(); ++k) {
      const auto& s = result.steps[k];
      Json runs = Json::object();
      for (size_t a = 0; a < names.size(); ++a) {
        const auto& r = s.runs[a];
        const auto& j = result.jumps[a];
        Json run = {{"complete", r.complete},
                    {"cost", r.complete ? Json(r.cost) : Json(nullptr)},
                    {"seconds", r.seconds},
                    {"jump", k > 0 && j.jumps[k - 1] ? Json(*j.jumps[k - 1]) : Json(nullptr)},
                    {"threshold", k > 0 && j.thresholds[k - 1] ? Json(*j.thresholds[k - 1]) : Json(nullptr)}};
        if (r.lower_bound) {
          run["lower_bound"] = *r.lower_bound;
          run["proven"] = r.proven;
        }
        runs[names[a]] = run;
      }
      steps.push_back({{"step", k},
                       {"mean_travel", s.mean_travel},
                       {"motion_bound", s.motion_bound},
                       {"landmarks", s.landmarks},
                       {"travel", s.travel},
                       {"runs", runs}});
    }
    Json jump_counts = Json::object(), judged = Json::object(), incomplete = Json::object(), ratio = Json::object();
    for (size_t a = 0; a < names.size(); ++a) {
      jump_counts[names[a]] = result.jumps[a].jump_count;
      judged[names[a]] = result.jumps[a].judged_steps;
      ratio[names[a]] = apps::finite_or_null(result.jumps[a].max_change_ratio);
      int n = 0;
      for (const auto& s : result.steps) n += !s.runs[a].complete;
      incomplete[names[a]] = n;
    }
    Json report = {{"version", LE_VERSION}};
    report["inputs"] = {{"layout", problem_options.layout_path},
                        {"target", problem_options.target_path},
                        {"landmarks", cli.landmarks_path().empty() ? Json(nullptr) : Json(cli.landmarks_path())},
                        {"target_topology", apps::topology_json(problem.target_topology)},
                        {"layout_topology", apps::topology_json(problem.layout_topology)}};
    report["layout_flipped"] = problem.layout_flipped;
    report["warnings"] = problem.warnings;
    report["settings"] = {{"steps", walk.steps},
                          {"hops_per_step", walk.step_length > 0 ? Json(nullptr) : Json(walk.hops_per_step)},
                          {"step_length", walk.step_length > 0 ? Json(walk.step_length) : Json(nullptr)},
                          {"seed", walk.seed},
                          {"orientation", cli.orientation_name()},
                          {"fit_layout", cli.fit_layout()},
                          {"algorithms", names},
                          {"branch_and_bound", apps::bnb_settings_json(options.settings.branch_and_bound)}};
    report["jump_criterion"] = {
        {"definition", "jump at step k when |cost_k - cost_(k-1)| > motion_bound_k + relative_slack * "
                       "max(cost_(k-1), cost_k); motion_bound_k = sum over landmarks l of deg(l) * d_l, deg(l) "
                       "the layout valence and d_l the edge length walked by l in step k; steps where either "
                       "embedding is incomplete are not judged"},
        {"relative_slack", options.criterion.relative_slack}};
    report["steps"] = steps;
    report["jump_counts"] = jump_counts;
    report["judged_steps"] = judged;
    report["max_change_ratio"] = ratio;
    report["incomplete_runs"] = incomplete;
    report["timings"] = {{"load_s", load_s}, {"experiment_s", result.seconds}, {"total_s", seconds_since(t_start)}};
    {
      std::ofstream json(out->file("jitter.json"));
      json << report.dump(2) << '\n';
      if (!json) throw std::runtime_error("cannot write jitter.json");
    }
    out->commit();

    std::printf("%-10s %6s %7s %11s %10s %10s %10s\n", "method", "jumps", "judged", "incomplete", "max_ratio", "cost_0",
                "cost_K");
    for (size_t a = 0; a < names.size(); ++a) {
      auto cost = [&](const jitter::JitterStep& s) {
        return s.runs[a].complete ? s.runs[a].cost : std::nan("");
      };
      std::printf("%-10s %6d %7d %11d %10.3f %10.4f %10.4f\n", names[a].c_str(), result.jumps[a].jump_count,
                  result.jumps[a].judged_steps, incomplete[names[a]].get<int>(), result.jumps[a].max_change_ratio,
                  cost(result.steps.front()), cost(result.steps.back()));
    }
    if (!quiet)
      std::printf("mean travel %.4g over %d steps, %.1f s; wrote %s/\n", result.steps.back().mean_travel,
                  walk.steps, result.seconds, out_dir.c_str());
    return kOk;
  });
}
