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
#include <optional>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kNoEmbedding = 3, kInternal = 4 };

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const char* kDescription = R"(Embed a layout into a triangle mesh as non-crossing shortest paths.

LAYOUT is a polygon mesh (OBJ/OFF) whose vertices are landmarks; TARGET is a
closed genus-0 or disk triangle mesh (OBJ, OFF, PLY, STL). Layout vertex i sits
on the target vertex given by line i of --landmarks, or else on the nearest
target vertex. Both meshes are checked first; bad input is refused with a
message naming the file and element.

Outputs in --out DIR (written atomically: all or nothing):
  paths.vtp        one polyline cell per layout edge, cell data "layout_edge"
  patches.vtp      refined target, cell data "patch" (layout face, -1 = none)
  embedding.glb    target coloured by patch, paths as lines (Blender, web viewers)
  refined.obj      refined target mesh (original vertices keep their indices)
  embedding.txt    the embedding, loadable again (docs/FILE_FORMATS.md)
  report.json      inputs, settings, per-edge lengths, timings, cost

Exit codes: 0 ok, 1 usage error, 2 invalid input, 3 no complete embedding
found (outputs are still written, with "complete": false), 4 internal error.

Example:
  embed examples/fish/fish_layout.obj examples/fish/fish.obj --algo kraevoy --out out/fish
)";

nlohmann::ordered_json topology_json(const embed::SurfaceTopology& t) {
  return {{"vertices", t.num_vertices}, {"edges", t.num_edges}, {"faces", t.num_faces},
          {"boundary_loops", t.num_boundary_loops}, {"euler_characteristic", t.euler_characteristic()}};
}

}  // namespace

int main(int argc, char** argv) {
  const auto t_start = Clock::now();
  CLI::App app{kDescription, "embed"};
  std::vector<std::string> positional;
  std::string layout_option, landmarks, out_dir = "embed_out", algo_name = "greedy";
  bool flip = false, keep = false, fit = false, quiet = false;
  app.add_option("files", positional, "LAYOUT TARGET, or just TARGET with --layout")->expected(1, 2);
  app.add_option("--layout", layout_option, "layout mesh (alternative to the first positional argument)");
  app.add_option("--landmarks", landmarks, "landmark file: line i = target vertex of layout vertex i "
                                           "('id', 'id x y z' or 'lk id'; 0-based)");
  const std::map<std::string, embed::GreedyAlgorithm> algorithms = {
      {"greedy", embed::GreedyAlgorithm::ShortestFirst},
      {"praun", embed::GreedyAlgorithm::Praun},
      {"kraevoy", embed::GreedyAlgorithm::Kraevoy},
      {"schreiner", embed::GreedyAlgorithm::Schreiner}};
  app.add_option("--algo", algo_name, "insertion order: greedy (shortest first), praun, kraevoy, schreiner")
      ->check(CLI::IsMember(algorithms))
      ->default_val("greedy");
  app.add_option("--out", out_dir, "output directory")->default_val("embed_out");
  auto* flip_opt = app.add_flag("--flip-layout", flip, "reverse the layout's orientation");
  app.add_flag("--keep-orientation", keep, "never reverse the layout, even if it faces against the target")
      ->excludes(flip_opt);
  app.add_flag("--fit-layout", fit, "move and scale the layout onto the target before snapping "
                                    "(layouts modelled in another frame)");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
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

  try {
    const embed::Problem problem = embed::load_problem(options);
    const double load_s = seconds_since(t_start);
    for (const auto& w : problem.warnings) std::cerr << "warning: " << w << '\n';

    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    embed::GreedyOptions greedy;
    greedy.algorithm = algorithms.at(algo_name);
    const embed::GreedyResult result = embed::embed_greedy(embedding, greedy);

    const auto t_write = Clock::now();
    std::optional<embed::Patches> patches;
    std::vector<std::string> patch_problems;
    if (result.complete) {
      patches = embed::compute_patches(embedding);
      patch_problems = embed::check_patches(embedding, *patches);
    }
    embed::io::AtomicOutputDir out(out_dir);
    const auto surface = embed::io::refined_surface(embedding, patches ? &*patches : nullptr);
    const auto lines = embed::io::path_polylines(embedding);
    embed::io::write_vtp(out.file("paths.vtp").string(), lines, "layout_edge");
    embed::io::write_vtp(out.file("patches.vtp").string(), surface, "patch");
    embed::io::write_glb(out.file("embedding.glb").string(), surface, lines);
    embed::io::write_obj(out.file("refined.obj").string(), surface);
    embed::write_embedding(out.file("embedding.txt").string(), embedding);

    const auto& layout = problem.layout;
    nlohmann::ordered_json edges = nlohmann::ordered_json::array();
    for (auto l_e : layout.edges()) {
      const auto h = layout.halfedge_handle(l_e, 0);
      edges.push_back({{"id", l_e.idx()},
                       {"from", layout.from_vertex_handle(h).idx()},
                       {"to", layout.to_vertex_handle(h).idx()},
                       {"embedded", embedding.is_embedded(l_e.idx())},
                       {"length", embedding.path_length(l_e.idx())},
                       {"path_vertices", embedding.path(l_e.idx()).size()}});
    }
    nlohmann::ordered_json report = {
        {"version", LE_VERSION},
        {"algorithm", algo_name},
        {"cost", result.cost},
        {"complete", result.complete},
        {"inputs",
         {{"layout", options.layout_path},
          {"target", options.target_path},
          {"landmarks", landmarks.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(landmarks)},
          {"target_topology", topology_json(problem.target_topology)},
          {"layout_topology", topology_json(problem.layout_topology)}}},
        {"settings",
         {{"algorithm", algo_name},
          {"orientation", flip ? "flip" : keep ? "keep" : "auto"},
          {"fit_layout", fit},
          {"landmarks", landmarks.empty() ? "nearest target vertex" : "file"}}},
        {"layout_flipped", problem.layout_flipped},
        {"opposed_area_fraction", problem.opposed_area_fraction},
        {"warnings", problem.warnings},
        {"landmarks", problem.landmarks},
        {"insertion_sequence", result.sequence},
        {"missing_edges", result.missing_edges},
        {"edges", edges},
        {"refined_target", {{"vertices", embedding.mesh().num_vertices()}, {"faces", embedding.mesh().num_faces()}}},
        {"patches",
         {{"count", patches ? static_cast<int>(layout.n_faces()) : 0}, {"problems", patch_problems}}},
        {"search", {{"settled_nodes", result.settled_nodes}}},
    };
    report["timings"] = {{"load_s", load_s}, {"embed_s", result.seconds}, {"write_s", seconds_since(t_write)},
                         {"total_s", seconds_since(t_start)}};
    {
      std::ofstream json(out.file("report.json"));
      json << report.dump(2) << '\n';
      if (!json) throw std::runtime_error("cannot write report.json");
    }
    out.commit();
    if (!quiet) {
      std::cout << algo_name << ": " << (result.complete ? "complete" : "INCOMPLETE") << ", cost " << result.cost
                << ", " << result.sequence.size() << "/" << layout.n_edges() << " edges, " << result.seconds
                << " s\n"
                << "wrote " << out_dir << "/{paths.vtp, patches.vtp, embedding.glb, refined.obj, embedding.txt, "
                   "report.json}\n";
    }
    if (!patch_problems.empty()) {
      for (const auto& p : patch_problems) std::cerr << "internal error: " << p << '\n';
      return kInternal;
    }
    if (!result.complete) {
      std::cerr << "error: no complete embedding: " << result.missing_edges.size()
                << " layout edges are blocked (try --algo kraevoy)\n";
      return kNoEmbedding;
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
