// embed: embeds a layout into a target mesh and writes what people open.
// Thin by design: parse, call libembed, write.
#include "io/embedding_cli.hpp"
#include "io/report_errors.hpp"

#include "embed/embedding_file.hpp"
#include "embed/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/bounds_plot.hpp"
#include "io/embedding_export.hpp"
#include "io/export.hpp"
#include "embed/patches.hpp"
#include "embed/path_network.hpp"
#include "quad/smoothing.hpp"
#include "embed/run.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>


#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kNoEmbedding = 3, kInternal = 4 };

using Clock = std::chrono::steady_clock;
using apps::Json;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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
  embedding.txt    the embedding, loadable again (docs/FILE_FORMATS.md); the
                   shortest paths, before any --smooth
  report.json      inputs, settings, per-edge lengths (after --smooth), timings,
                   cost (of the shortest paths), bounds, smoothing lengths
  bounds.csv, bounds.png   (bnb) upper and lower bound over time

Exit codes: 0 ok, 1 usage error, 2 invalid input, 3 no complete embedding
found (outputs are still written, with "complete": false), 4 internal error.

Example:
  embed examples/fish/fish_layout.obj examples/fish/fish.obj --time-limit 30 --out out/fish
)";

}  // namespace

int main(int argc, char** argv) {
  const auto t_start = Clock::now();
  CLI::App app{kDescription, "embed"};
  apps::EmbeddingCli cli;
  cli.add_options(app);
  std::string out_dir = "embed_out";
  app.add_option("--out", out_dir, "output directory")->default_val("embed_out");
  bool smooth = false;
  quad::SmoothingOptions smoothing;
  app.add_flag("--smooth", smooth, "smooth the paths afterwards (Praun 2001: re-traced through the middle of "
                                   "their two patches, same homotopy class)");
  app.add_option("--smooth-rounds", smoothing.rounds, "passes over all edges when smoothing")
      ->check(CLI::Range(1, 100))
      ->default_val(3);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  embed::ProblemOptions options;
  try {
    options = cli.problem_options();
  } catch (const apps::UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kUsage;
  }
  const embed::EmbedSettings settings = cli.embed_settings();
  const std::string& algo_name = cli.algorithm_name();
  const bool quiet = cli.quiet();

  const auto out = apps::open_output(out_dir);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    const embed::Problem problem = embed::load_problem(options);
    const double load_s = seconds_since(t_start);
    for (const auto& w : problem.warnings) std::cerr << "warning: " << w << '\n';

    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    const embed::EmbedResult outcome = embed::run_embedding(embedding, settings);
    cli.end_progress();

    std::vector<std::string> patch_problems;
    if (embedding.is_complete()) patch_problems = embed::check_patches(embedding, embed::compute_patches(embedding));
    embed::PathNetwork network = embed::make_path_network(embedding);
    std::optional<quad::SmoothingResult> smoothed;
    if (smooth && outcome.complete && patch_problems.empty()) smoothed = quad::smooth_paths(network, smoothing);

    const auto t_write = Clock::now();
    const auto surface = io::refined_surface(network);
    const auto lines = io::path_polylines(network);
    io::write_vtp(out->file("paths.vtp").string(), lines, "layout_edge");
    io::write_vtp(out->file("patches.vtp").string(), surface, "patch");
    io::write_glb(out->file("embedding.glb").string(), surface, lines);
    io::write_obj(out->file("refined.obj").string(), surface);
    embed::write_embedding(out->file("embedding.txt").string(), embedding);
    if (algo_name == "bnb") {
      std::ofstream csv(out->file("bounds.csv"));
      csv.precision(17);
      csv << "time_s,upper_bound,lower_bound\n";
      std::vector<io::BoundSample> samples;
      for (const auto& e : outcome.branch_and_bound->events) {
        csv << e.time_s << ',' << e.upper_bound << ',' << e.lower_bound << '\n';
        samples.push_back({e.time_s, e.upper_bound, e.lower_bound});
      }
      if (!csv) throw std::runtime_error("cannot write bounds.csv");
      io::write_bounds_plot(out->file("bounds.png").string(), samples, outcome.seconds,
                                   "branch-and-bound: " + problem.layout_soup.source);
    }

    const auto& layout = problem.layout;
    Json edges = Json::array();
    for (auto l_e : layout.edges()) {
      const auto h = layout.halfedge_handle(l_e, 0);
      edges.push_back({{"id", l_e.idx()},
                       {"from", layout.from_vertex_handle(h).idx()},
                       {"to", layout.to_vertex_handle(h).idx()},
                       {"embedded", embedding.is_embedded(l_e.idx())},
                       {"length", network.path_length(l_e.idx())},
                       {"path_vertices", network.paths[l_e.idx()].size()}});
    }
    Json report = {{"version", LE_VERSION},
                   {"algorithm", algo_name},
                   {"cost", outcome.complete ? Json(outcome.cost) : Json(embedding.cost())},
                   {"complete", outcome.complete}};
    apps::add_bound_keys(report, outcome);
    report["inputs"] = {{"layout", options.layout_path},
                        {"target", options.target_path},
                        {"landmarks", cli.landmarks_path().empty() ? Json(nullptr) : Json(cli.landmarks_path())},
                        {"target_topology", apps::topology_json(problem.target_topology)},
                        {"layout_topology", apps::topology_json(problem.layout_topology)}};
    report["settings"] = {{"algorithm", algo_name},
                          {"orientation", cli.orientation_name()},
                          {"fit_layout", cli.fit_layout()},
                          {"landmarks", cli.landmarks_path().empty() ? "nearest target vertex" : "file"}};
    report["layout_flipped"] = problem.layout_flipped;
    report["opposed_area_fraction"] = problem.opposed_area_fraction;
    report["warnings"] = problem.warnings;
    report["landmarks"] = problem.landmarks;
    report["insertion_sequence"] = embedding.insertion_sequence();
    report["missing_edges"] = outcome.missing_edges;
    report["edges"] = edges;
    report["refined_target"] = {{"vertices", network.mesh.num_vertices()}, {"faces", network.mesh.num_faces()}};
    if (smoothed) report["smoothing"] = apps::smoothing_json(smoothing, *smoothed);
    report["patches"] = {{"count", outcome.complete ? static_cast<int>(layout.n_faces()) : 0},
                         {"problems", patch_problems}};
    report[algo_name == "bnb" ? "branch_and_bound" : "greedy"] = apps::algorithm_json(settings, outcome);
    if (algo_name == "bnb") report["bound_events"] = apps::bound_events_json(outcome);
    report["timings"] = {{"load_s", load_s}, {"embed_s", outcome.seconds},
                         {"smooth_s", smoothed ? Json(smoothed->seconds) : Json(nullptr)},
                         {"write_s", seconds_since(t_write)},
                         {"total_s", seconds_since(t_start)}};
    {
      std::ofstream json(out->file("report.json"));
      json << report.dump(2) << '\n';
      if (!json) throw std::runtime_error("cannot write report.json");
    }
    out->commit();
    if (!quiet) {
      std::cout << algo_name << ": " << (outcome.complete ? "complete" : "INCOMPLETE") << ", cost "
                << report["cost"].get<double>();
      if (report.contains("gap"))
        std::cout << ", lower bound " << report["lower_bound"].get<double>() << ", gap "
                  << 100 * report["gap"].get<double>() << "%" << (report["proven"].get<bool>() ? " (proven)" : "");
      std::cout << ", " << outcome.seconds << " s\nwrote " << out_dir << "/\n";
    }
    if (!outcome.complete) {
      std::cerr << "error: " << apps::incomplete_reason(outcome) << '\n';
      return kNoEmbedding;
    }
    if (!patch_problems.empty()) {
      for (const auto& p : patch_problems) std::cerr << "internal error: " << p << '\n';
      return kInternal;
    }
    return kOk;
  });
}
