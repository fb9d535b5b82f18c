// embed: embeds a layout into a target mesh and writes what people open.
// Thin by design: parse, call libembed, write.
#include "embed/branch_and_bound.hpp"
#include "embed/embedding_file.hpp"
#include "embed/errors.hpp"
#include "embed/greedy.hpp"
#include "embed/io/atomic_output.hpp"
#include "embed/io/bounds_plot.hpp"
#include "embed/io/embedding_export.hpp"
#include "embed/io/export.hpp"
#include "embed/patches.hpp"
#include "embed/problem.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kNoEmbedding = 3, kInternal = 4 };

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;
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
  embedding.txt    the embedding, loadable again (docs/FILE_FORMATS.md)
  report.json      inputs, settings, per-edge lengths, timings, cost, bounds
  bounds.csv, bounds.png   (bnb) upper and lower bound over time

Exit codes: 0 ok, 1 usage error, 2 invalid input, 3 no complete embedding
found (outputs are still written, with "complete": false), 4 internal error.

Example:
  embed examples/fish/fish_layout.obj examples/fish/fish.obj --time-limit 30 --out out/fish
)";

Json topology_json(const embed::SurfaceTopology& t) {
  return {{"vertices", t.num_vertices}, {"edges", t.num_edges}, {"faces", t.num_faces},
          {"boundary_loops", t.num_boundary_loops}, {"euler_characteristic", t.euler_characteristic()}};
}

/// What either kind of run produced, for printing and the report.
struct Outcome {
  bool complete = false;
  bool timed_out = false;
  bool invalid_patches = false;
  double cost = 0;
  double seconds = 0;
  std::vector<int> missing_edges;
  Json details;  ///< algorithm-specific report section
};

Json bnb_settings_json(const embed::BranchAndBoundSettings& s) {
  return {{"gap", s.gap},
          {"time_limit_s", std::isfinite(s.time_limit_s) ? Json(s.time_limit_s) : Json(nullptr)},
          {"threads", s.threads},
          {"greedy_init", s.greedy_init},
          {"priority", s.priority == embed::SearchPriority::LowerBound ? "lb" : "conflicts-lb"},
          {"lower_bound", s.lower_bound == embed::LowerBoundKind::EmbeddedOnly ? "embedded-only" : "candidates"},
          {"hashing", s.hashing},
          {"delay_nonconflicting", s.delay_nonconflicting}};
}

void print_progress(const embed::BranchAndBoundProgress& p, bool tty) {
  char line[200];
  std::snprintf(line, sizeof(line), "[%7.1f s] UB %.6g  LB %.6g  gap %5.2f%%  queue %zu  %.0f nodes/s", p.elapsed_s,
                p.upper_bound, p.lower_bound, 100 * p.gap, p.queue_size, p.nodes_per_second);
  if (tty) std::cerr << '\r' << line << "\033[K" << std::flush;
  else std::cerr << line << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  const auto t_start = Clock::now();
  CLI::App app{kDescription, "embed"};
  std::vector<std::string> positional;
  std::string layout_option, landmarks, out_dir = "embed_out", algo_name = "bnb";
  bool flip = false, keep = false, fit = false, quiet = false;
  app.add_option("files", positional, "LAYOUT TARGET, or just TARGET with --layout")->expected(1, 2);
  app.add_option("--layout", layout_option, "layout mesh (alternative to the first positional argument)");
  app.add_option("--landmarks", landmarks, "landmark file: line i = target vertex of layout vertex i "
                                           "('id', 'id x y z' or 'lk id'; 0-based)");
  const std::map<std::string, embed::GreedyAlgorithm> greedy_orders = {
      {"greedy", embed::GreedyAlgorithm::ShortestFirst},
      {"praun", embed::GreedyAlgorithm::Praun},
      {"kraevoy", embed::GreedyAlgorithm::Kraevoy},
      {"schreiner", embed::GreedyAlgorithm::Schreiner}};
  app.add_option("--algo", algo_name, "bnb (branch-and-bound), greedy (shortest first), praun, kraevoy, schreiner")
      ->check(CLI::IsMember({"bnb", "greedy", "praun", "kraevoy", "schreiner"}))
      ->default_val("bnb");
  app.add_option("--out", out_dir, "output directory")->default_val("embed_out");
  auto* flip_opt = app.add_flag("--flip-layout", flip, "reverse the layout's orientation");
  app.add_flag("--keep-orientation", keep, "never reverse the layout, even if it faces against the target")
      ->excludes(flip_opt);
  app.add_flag("--fit-layout", fit, "move and scale the layout onto the target before snapping "
                                    "(layouts modelled in another frame)");
  app.add_flag("-q,--quiet", quiet, "print nothing but warnings and errors (no progress line)");

  embed::BranchAndBoundSettings bnb;
  std::string priority = "conflicts-lb", lower_bound = "candidates";
  bool no_greedy_init = false, no_hashing = false, no_delay = false;
  auto* bnb_group = app.add_option_group("branch-and-bound", "settings of --algo bnb");
  bnb_group->add_option("--gap", bnb.gap, "relative optimality gap for termination and pruning")
      ->check(CLI::Range(0.0, 1.0))
      ->default_val(0.01);
  bnb_group->add_option("--time-limit", bnb.time_limit_s, "wall-clock limit in seconds (whole run)")
      ->check(CLI::PositiveNumber);
  bnb_group->add_option("--threads", bnb.threads, "worker threads, 0 = all cores")
      ->check(CLI::Range(0, 256))
      ->default_val(0);
  bnb_group->add_flag("--no-greedy-init", no_greedy_init, "start without a greedy incumbent");
  bnb_group->add_option("--priority", priority, "conflicts-lb (|C(s)| x lower bound) or lb (best first)")
      ->check(CLI::IsMember({"conflicts-lb", "lb"}))
      ->default_val("conflicts-lb");
  bnb_group->add_flag("--no-hashing", no_hashing, "do not skip states with an embedding seen before");
  bnb_group->add_flag("--no-delay-nonconflicting", no_delay, "branch on every unembedded edge");
  bnb_group->add_option("--lb", lower_bound, "candidates (embedded + candidate lengths) or embedded-only")
      ->check(CLI::IsMember({"candidates", "embedded-only"}))
      ->default_val("candidates");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  bnb.greedy_init = !no_greedy_init;
  bnb.hashing = !no_hashing;
  bnb.delay_nonconflicting = !no_delay;
  bnb.priority = priority == "lb" ? embed::SearchPriority::LowerBound : embed::SearchPriority::ConflictsTimesLowerBound;
  bnb.lower_bound = lower_bound == "embedded-only" ? embed::LowerBoundKind::EmbeddedOnly
                                                   : embed::LowerBoundKind::EmbeddedPlusCandidates;

  embed::ProblemOptions options;
  if (!layout_option.empty()) {
    if (positional.size() != 1) {
      std::cerr << "error: with --layout give exactly one positional argument, the target\n";
      return kUsage;
    }
    options.layout_path = layout_option;
    options.target_path = positional[0];
  } else {
    if (positional.size() != 2) {
      std::cerr << "error: expected LAYOUT TARGET (see --help)\n";
      return kUsage;
    }
    options.layout_path = positional[0];
    options.target_path = positional[1];
  }
  options.landmarks_path = landmarks;
  options.orientation = flip ? embed::OrientationPolicy::Flip
                        : keep ? embed::OrientationPolicy::Keep
                               : embed::OrientationPolicy::Auto;
  options.fit_layout_to_target = fit;

  // The output location is checked before any work; the staging directory
  // disappears again if the run fails.
  std::unique_ptr<embed::io::AtomicOutputDir> out;
  try {
    if (out_dir.empty()) throw std::runtime_error("empty path");
    out = std::make_unique<embed::io::AtomicOutputDir>(out_dir);
  } catch (const std::exception& e) {
    std::cerr << "error: cannot write to --out '" << out_dir << "': " << e.what() << '\n';
    return kUsage;
  }

  try {
    const embed::Problem problem = embed::load_problem(options);
    const double load_s = seconds_since(t_start);
    for (const auto& w : problem.warnings) std::cerr << "warning: " << w << '\n';

    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    Outcome outcome;
    std::vector<embed::BoundEvent> events;
    if (algo_name == "bnb") {
      const bool tty = isatty(STDERR_FILENO);
      if (!quiet) {
        bnb.progress = [tty](const embed::BranchAndBoundProgress& p) { print_progress(p, tty); };
        bnb.progress_interval_s = tty ? 0.5 : 5.0;
      }
      const embed::BranchAndBoundResult r = embed::branch_and_bound(embedding, bnb);
      if (!quiet && tty) std::cerr << '\n';
      outcome.complete = r.complete;
      outcome.timed_out = r.timed_out;
      outcome.cost = r.cost;
      outcome.seconds = r.seconds;
      events = r.events;
      Json greedy = Json::object();
      for (const auto& [name, cost] : r.greedy_costs) greedy[name] = cost;
      outcome.details = {{"settings", bnb_settings_json(bnb)},
                         {"threads", r.threads},
                         {"best_from", r.best_from},
                         {"timed_out", r.timed_out},
                         {"greedy_costs", greedy},
                         {"greedy_s", r.greedy_seconds},
                         {"states_created", r.states_created},
                         {"duplicates_skipped", r.duplicates_skipped},
                         {"peak_queue", r.peak_queue},
                         {"peak_live_states", r.peak_live_states},
                         {"peak_rss_mib", r.peak_rss_mib}};
      outcome.details["top"] = {{"lower_bound", r.lower_bound}, {"gap", r.gap}, {"proven", r.proven},
                                {"time_to_best_s", r.time_to_best_s}, {"nodes", r.nodes}};
    } else {
      embed::GreedyOptions greedy;
      greedy.algorithm = greedy_orders.at(algo_name);
      const embed::GreedyResult r = embed::embed_greedy(embedding, greedy);
      outcome.complete = r.complete;
      outcome.invalid_patches = r.invalid_patches;
      outcome.cost = r.cost;
      outcome.seconds = r.seconds;
      outcome.details = {{"settled_nodes", r.settled_nodes}};
    }
    for (int l_e = 0; l_e < embedding.num_layout_edges(); ++l_e)
      if (!embedding.is_embedded(l_e)) outcome.missing_edges.push_back(l_e);

    const auto t_write = Clock::now();
    std::optional<embed::Patches> patches;
    std::vector<std::string> patch_problems;
    if (embedding.is_complete()) {
      patches = embed::compute_patches(embedding);
      patch_problems = embed::check_patches(embedding, *patches);
    }
    const auto surface = embed::io::refined_surface(embedding, outcome.complete ? &*patches : nullptr);
    const auto lines = embed::io::path_polylines(embedding);
    embed::io::write_vtp(out->file("paths.vtp").string(), lines, "layout_edge");
    embed::io::write_vtp(out->file("patches.vtp").string(), surface, "patch");
    embed::io::write_glb(out->file("embedding.glb").string(), surface, lines);
    embed::io::write_obj(out->file("refined.obj").string(), surface);
    embed::write_embedding(out->file("embedding.txt").string(), embedding);
    if (algo_name == "bnb") {
      std::ofstream csv(out->file("bounds.csv"));
      csv.precision(17);
      csv << "time_s,upper_bound,lower_bound\n";
      std::vector<embed::io::BoundSample> samples;
      for (const auto& e : events) {
        csv << e.time_s << ',' << e.upper_bound << ',' << e.lower_bound << '\n';
        samples.push_back({e.time_s, e.upper_bound, e.lower_bound});
      }
      if (!csv) throw std::runtime_error("cannot write bounds.csv");
      embed::io::write_bounds_plot(out->file("bounds.png").string(), samples, outcome.seconds,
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
                       {"length", embedding.path_length(l_e.idx())},
                       {"path_vertices", embedding.path(l_e.idx()).size()}});
    }
    Json report = {{"version", LE_VERSION},
                   {"algorithm", algo_name},
                   {"cost", outcome.complete ? Json(outcome.cost) : Json(embedding.cost())},
                   {"complete", outcome.complete}};
    if (outcome.details.contains("top")) {
      for (const auto& [k, v] : outcome.details["top"].items()) report[k] = v;
      outcome.details.erase("top");
    }
    report["inputs"] = {{"layout", options.layout_path},
                        {"target", options.target_path},
                        {"landmarks", landmarks.empty() ? Json(nullptr) : Json(landmarks)},
                        {"target_topology", topology_json(problem.target_topology)},
                        {"layout_topology", topology_json(problem.layout_topology)}};
    report["settings"] = {{"algorithm", algo_name},
                          {"orientation", flip ? "flip" : keep ? "keep" : "auto"},
                          {"fit_layout", fit},
                          {"landmarks", landmarks.empty() ? "nearest target vertex" : "file"}};
    report["layout_flipped"] = problem.layout_flipped;
    report["opposed_area_fraction"] = problem.opposed_area_fraction;
    report["warnings"] = problem.warnings;
    report["landmarks"] = problem.landmarks;
    report["insertion_sequence"] = embedding.insertion_sequence();
    report["missing_edges"] = outcome.missing_edges;
    report["edges"] = edges;
    report["refined_target"] = {{"vertices", embedding.mesh().num_vertices()}, {"faces", embedding.mesh().num_faces()}};
    report["patches"] = {{"count", outcome.complete ? static_cast<int>(layout.n_faces()) : 0},
                         {"problems", patch_problems}};
    report[algo_name == "bnb" ? "branch_and_bound" : "greedy"] = outcome.details;
    if (algo_name == "bnb") {
      Json ev = Json::array();
      for (const auto& e : events)
        ev.push_back({{"time_s", e.time_s},
                      {"upper_bound", std::isfinite(e.upper_bound) ? Json(e.upper_bound) : Json(nullptr)},
                      {"lower_bound", std::isfinite(e.lower_bound) ? Json(e.lower_bound) : Json(nullptr)}});
      report["bound_events"] = ev;
    }
    report["timings"] = {{"load_s", load_s}, {"embed_s", outcome.seconds}, {"write_s", seconds_since(t_write)},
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
    if (outcome.invalid_patches) {
      std::cerr << "error: the embedding puts the target boundary inside a layout face (check the landmarks and "
                   "the layout's orientation)\n";
      return kNoEmbedding;
    }
    if (!outcome.complete) {
      if (algo_name != "bnb")
        std::cerr << "error: no complete embedding: " << outcome.missing_edges.size()
                  << " layout edges are blocked (try --algo bnb)\n";
      else if (outcome.timed_out)
        std::cerr << "error: no complete embedding found within the time limit\n";
      else
        std::cerr << "error: no insertion order gives a valid embedding (edges blocked, or the target boundary "
                     "inside a layout face): check the landmarks and the layout's orientation\n";
      return kNoEmbedding;
    }
    if (!patch_problems.empty()) {
      for (const auto& p : patch_problems) std::cerr << "internal error: " << p << '\n';
      return kInternal;
    }
    return kOk;
  } catch (const embed::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return kInternal;
  }
}
