// embed: embeds a layout into a target mesh and writes what people open.
// The pipeline: parse, load, embed, (smooth), write; the report is built by
// io/report.hpp.
#include "io/embedding_cli.hpp"
#include "io/embedding_export.hpp"
#include "io/gltf_writer.hpp"
#include "io/obj_writer.hpp"
#include "io/report.hpp"
#include "io/report_errors.hpp"
#include "io/vtk_writer.hpp"

#include "embed/embedding_file.hpp"
#include "embed/patches.hpp"
#include "embed/path_network.hpp"
#include "embed/run.hpp"
#include "quad/smoothing.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <optional>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kNoEmbedding = 3, kInternal = 4 };

const char* kDescription = R"(Embed a layout into a triangle mesh as non-crossing shortest paths.

LAYOUT is a polygon mesh (OBJ/OFF) whose vertices are landmarks; TARGET is a
closed genus-0 or disk triangle mesh (OBJ, OFF, PLY, STL). Layout vertex i sits
on the target vertex given by line i of --landmarks, or else on the nearest
target vertex. Both meshes are checked first; bad input is refused with a
message naming the file and element.

The default algorithm, bnb, searches insertion orders by branch-and-bound
(Born et al. 2021) for the shortest total length, starting from the best
greedy order, until the optimality gap is below --gap or --time-limit is
reached; progress goes to stderr. The greedy orders run alone with
--algo greedy (shortest first), praun, kraevoy or schreiner.

Outputs in --out DIR (written atomically: all or nothing):
  paths.vtp        one polyline cell per layout edge, cell data "layout_edge"
  patches.vtp      refined target, cell data "patch" (layout face, -1 = none)
  embedding.glb    target coloured by patch, paths as lines (Blender, web viewers)
  refined.obj      refined target mesh (original vertices keep their indices)
  paths.png        the target coloured by patch, the paths drawn over it (needs an X display,
                   e.g. xvfb-run -a embed ...; skipped with a notice otherwise)
  embedding.txt    the embedding, loadable again (docs/FILE_FORMATS.md); the
                   shortest paths, before any --smooth
  report.json      inputs, settings, per-edge lengths (after --smooth), timings,
                   cost (of the shortest paths), bounds, smoothing lengths
  bounds.csv, bounds.png   (bnb) upper and lower bound over time

--out must be new, empty or written by embed before; its old contents are
replaced whole (--force: whatever it holds).

Branch-and-bound stops at --time-limit (default 30 s) or at the first Ctrl-C
or SIGTERM, and the outputs hold the best embedding found so far with its
bounds ("interrupted": true in report.json); a second signal aborts and
writes nothing.

Exit codes: 0 ok, 1 usage error, 2 invalid input, 3 no complete embedding
found (outputs are still written, with "complete": false), 4 internal error,
130 (143 for SIGTERM) interrupted, outputs written.

Example:
  embed examples/fish/fish_layout.obj examples/fish/fish.obj --time-limit 30 --out out/fish
)";

}  // namespace

int main(int argc, char** argv) {
  using apps::Json;
  const std::atomic<bool>& interrupted = io::handle_interrupts();
  const auto t_start = apps::Clock::now();
  CLI::App app{kDescription, "embed"};
  apps::EmbeddingCli cli;
  cli.add_options(app);
  std::string out_dir;
  bool force = false;
  apps::add_output_options(app, out_dir, force, "embed");
  bool smooth = false;
  quad::SmoothingOptions smoothing;
  app.add_flag("--smooth", smooth, "smooth the paths afterwards (Praun 2001: re-traced through the middle of "
                                   "their two patches, same homotopy class)");
  app.add_option("--smooth-rounds", smoothing.rounds, "passes over all edges when smoothing")
      ->check(CLI::Range(1, 100))
      ->default_val(3);
  if (const auto exit_code = apps::parse_command_line(app, argc, argv)) return *exit_code;
  const std::optional<embed::ProblemOptions> options = cli.problem_options();
  if (!options) return kUsage;
  const embed::EmbedSettings settings = cli.embed_settings(&interrupted);
  const bool bnb = cli.algorithm_name() == "bnb";

  const auto out = apps::open_output(out_dir, "embed", force);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    const embed::Problem problem = embed::load_problem(*options);
    const double load_s = apps::seconds_since(t_start);
    for (const auto& w : problem.warnings) std::cerr << "warning: " << w << '\n';

    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    const embed::EmbedResult outcome = embed::run_embedding(embedding, settings);
    cli.end_progress();

    std::vector<std::string> patch_problems;
    if (embedding.is_complete()) patch_problems = embed::check_patches(embedding, embed::compute_patches(embedding));
    embed::PathNetwork network = embed::make_path_network(embedding);
    std::optional<quad::SmoothingResult> smoothed;
    if (smooth && outcome.complete && patch_problems.empty()) smoothed = quad::smooth_paths(network, smoothing);

    const auto t_write = apps::Clock::now();
    const auto surface = io::refined_surface(network);
    const auto lines = io::path_polylines(network);
    io::write_vtp(out->file("paths.vtp").string(), lines, "layout_edge");
    io::write_vtp(out->file("patches.vtp").string(), surface, "patch");
    io::write_glb(out->file("embedding.glb").string(), surface, lines);
    io::write_obj(out->file("refined.obj").string(), surface);
    const bool rendered = io::write_embedding_png(*out, "paths.png", network);
    embed::write_embedding(out->file("embedding.txt").string(), embedding);
    if (bnb) apps::write_bounds(*out, outcome, "branch-and-bound: " + problem.layout_soup.source);
    Json report = apps::embed_report(cli, *options, problem, settings, embedding, outcome, network, patch_problems,
                                     smoothing, smoothed);
    report["rendered_png"] = rendered;
    report["timings"] = {{"load_s", load_s}, {"embed_s", outcome.seconds},
                         {"smooth_s", smoothed ? Json(smoothed->seconds) : Json(nullptr)},
                         {"write_s", apps::seconds_since(t_write)},
                         {"total_s", apps::seconds_since(t_start)}};
    apps::write_json(out->file("report.json"), report);
    out->commit();

    if (!cli.quiet()) {
      std::cout << cli.algorithm_name() << ": " << (outcome.complete ? "complete" : "INCOMPLETE") << ", cost "
                << report["cost"].get<double>();
      if (report.contains("gap"))
        std::cout << ", lower bound " << report["lower_bound"].get<double>() << ", gap "
                  << 100 * report["gap"].get<double>() << "%" << (report["proven"].get<bool>() ? " (proven)" : "");
      std::cout << ", " << outcome.seconds << " s" << (outcome.interrupted ? " (interrupted)" : "") << "\nwrote "
                << out_dir << "/\n";
    }
    if (!outcome.complete) std::cerr << "error: " << embed::incomplete_reason(outcome) << '\n';
    if (outcome.interrupted) return 128 + io::interrupt_signal();
    if (!outcome.complete) return kNoEmbedding;
    if (!patch_problems.empty()) {
      for (const auto& p : patch_problems) std::cerr << "internal error: " << p << '\n';
      return kInternal;
    }
    return kOk;
  });
}
