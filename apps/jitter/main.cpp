// jitter-experiment: the robustness experiment of the paper's Fig. 13.
// Landmarks walk over the target; at each step every algorithm embeds the
// layout again, and sudden cost changes (paths switching homotopy class)
// are counted. The pipeline: parse, load, run the experiment, write.
#include "jitter_report.hpp"

#include "io/embedding_cli.hpp"
#include "io/report.hpp"
#include "io/report_errors.hpp"
#include "jitter/jitter_experiment.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };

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
  // Many runs and no best-so-far to write: an interrupt aborts, leaving no staging folder.
  io::handle_interrupts();
  io::abort_on_interrupt();
  const auto t_start = apps::Clock::now();
  CLI::App app{kDescription, "jitter-experiment"};
  apps::EmbeddingCli cli;
  cli.add_options(app, /*with_algorithm=*/false);
  // Many B&B runs: a finite default keeps the experiment bounded.
  app.get_option("--time-limit")->default_val(10);
  std::string out_dir;
  bool force = false;
  apps::add_output_options(app, out_dir, force, "jitter-experiment");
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
  if (const auto exit_code = apps::parse_command_line(app, argc, argv)) return *exit_code;
  const std::optional<embed::ProblemOptions> problem_options = cli.problem_options();
  if (!problem_options) return kUsage;
  options.settings = cli.embed_settings();
  // One progress line per run instead of the search's own.
  options.settings.branch_and_bound.progress = nullptr;
  if (!cli.quiet())
    options.progress = [](const jitter::JitterProgress& p) {
      std::fprintf(stderr, "[step %d/%d] %-9s %s %.6g  %.2f s\n", p.step, p.steps,
                   embed::to_string(p.run->algorithm).c_str(), p.run->complete ? "cost" : "INCOMPLETE, cost",
                   p.run->cost, p.run->seconds);
    };

  const auto out = apps::open_output(out_dir, "jitter-experiment", force);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    const embed::Problem problem = embed::load_problem(*problem_options);
    const double load_s = apps::seconds_since(t_start);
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
    jitter::write_jitter_csv(out->file("jitter.csv"), result, names, bnb);
    jitter::write_jitter_plot(out->file("jitter.png").string(), result, names, problem_options->target_path);
    apps::Json report = jitter::jitter_report(cli, *problem_options, problem, options, result, names);
    report["timings"] = {{"load_s", load_s},
                         {"experiment_s", result.seconds},
                         {"total_s", apps::seconds_since(t_start)}};
    apps::write_json(out->file("jitter.json"), report);
    out->commit();

    jitter::print_jitter_table(result, names);
    if (!cli.quiet())
      std::printf("mean travel %.4g over %d steps, %.1f s; wrote %s/\n", result.steps.back().mean_travel,
                  walk.steps, result.seconds, out_dir.c_str());
    return kOk;
  });
}
