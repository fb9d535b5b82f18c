// quadmesh: embeds a layout, then resamples each patch into a regular grid
// of quads, giving a quad mesh whose base complex is the layout.
// Thin by design: parse, call libembed and libquad, write.
#include "io/embedding_cli.hpp"
#include "io/report_errors.hpp"

#include "embed/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/embedding_export.hpp"
#include "io/export.hpp"
#include "io/polygon_export.hpp"
#include "embed/patches.hpp"
#include "embed/path_network.hpp"
#include "quad/smoothing.hpp"
#include "quad/quad_mesh.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };

using apps::Json;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const char* kDescription = R"(Quad-remesh a triangle mesh along an embedded layout.

The layout (a polygon mesh whose vertices are landmarks) is embedded into the
target as non-crossing shortest paths (as `embed` does; branch-and-bound by
default), then the paths are smoothed (Praun 2001: each re-traced through the
middle of its two patches, same homotopy class; --no-smooth keeps them). Each patch is mapped onto a polygon (mean-value Tutte map, certified
injective with exact predicates) and resampled as a regular grid, so the
quad mesh's base complex is exactly the layout. A layout with faces other
than quads is first split: every n-gon into n quads around a centre point.
Quads per layout edge come from --edge-length (default: the target's mean
edge length) or --faces; opposite sides of every patch get equal counts.

Outputs in --out DIR (written atomically: all or nothing):
  quads.obj      the quad mesh
  quads.vtp      the quad mesh with cell data "patch", "layout_face", "scaled_jacobian" (ParaView)
  quads.glb      the quad mesh coloured by patch, quad edges as lines (Blender, web viewers)
  paths.vtp      the embedded layout edges on the target
  quads.png      render of the quad mesh by patch, edges drawn (needs an X display,
                 e.g. xvfb-run -a quadmesh ...; skipped with a notice otherwise)
  report.json    quad_count, patch_count, min_scaled_jacobian, flipped_quads,
                 Hausdorff distance, valences, embedding figures, timings

Exit codes: 0 ok, 1 usage error, 2 invalid input (including a layout that
cannot be embedded, or --edge-length <= 0), 4 internal error.

Example:
  quadmesh --layout examples/fish/fish_layout.obj examples/fish/fish.obj --time-limit 20 --out out/fish-quads
)";

/// The quad mesh as polygons, with its cell data.
io::PolygonSurface quad_surface(const quad::QuadMeshResult& r, const std::vector<double>& jacobians) {
  io::PolygonSurface s;
  s.points = r.mesh.points;
  std::vector<int> faces;
  for (size_t i = 0; i < r.mesh.quads.size(); ++i) {
    s.polygons.emplace_back(r.mesh.quads[i].begin(), r.mesh.quads[i].end());
    faces.push_back(r.layout.patch_face[r.mesh.quad_patch[i]]);
  }
  s.int_cell_data = {{"patch", r.mesh.quad_patch}, {"layout_face", faces}};
  s.double_cell_data = {{"scaled_jacobian", jacobians}};
  return s;
}

void write_glb(const std::string& path, const quad::QuadMeshResult& r) {
  io::LabeledSurface triangles;
  io::LabeledPolylines lines;
  triangles.points = lines.points = r.mesh.points;
  for (size_t i = 0; i < r.mesh.quads.size(); ++i) {
    const auto& q = r.mesh.quads[i];
    triangles.triangles.push_back({q[0], q[1], q[2]});
    triangles.triangles.push_back({q[0], q[2], q[3]});
    triangles.face_labels.insert(triangles.face_labels.end(), 2, r.mesh.quad_patch[i]);
    for (int k = 0; k < 4; ++k)
      if (q[k] < q[(k + 1) % 4]) lines.lines.push_back({q[k], q[(k + 1) % 4]});  // each shared edge once
  }
  // Boundary edges of a disk are used by one quad only, possibly in the
  // direction skipped above: add them too.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& q : r.mesh.quads)
    for (int k = 0; k < 4; ++k) ++uses[{std::min(q[k], q[(k + 1) % 4]), std::max(q[k], q[(k + 1) % 4])}];
  for (const auto& q : r.mesh.quads)
    for (int k = 0; k < 4; ++k)
      if (q[k] > q[(k + 1) % 4] && uses[{q[(k + 1) % 4], q[k]}] == 1) lines.lines.push_back({q[k], q[(k + 1) % 4]});
  io::write_glb(path, triangles, lines);
}

/// The quad mesh coloured by patch with its edges drawn; it lies on the
/// target, so drawing the target as well would only z-fight with it.
void render(const std::string& path, const quad::QuadMeshResult& r, const io::PolygonSurface& quads) {
  io::RenderLayer mesh;
  mesh.surface.points = quads.points;
  mesh.surface.polygons = quads.polygons;
  mesh.labels = r.mesh.quad_patch;
  mesh.show_edges = true;
  io::render_png(path, {mesh});
}

}  // namespace

int main(int argc, char** argv) {
  const auto t_start = Clock::now();
  CLI::App app{kDescription, "quadmesh"};
  apps::EmbeddingCli cli;
  cli.add_options(app);
  std::string out_dir = "quadmesh_out";
  quad::QuadMeshOptions quad_options;
  bool no_smooth = false;
  quad::SmoothingOptions smoothing;
  app.add_flag("--no-smooth", no_smooth, "keep the shortest paths (default: smooth them first, Praun 2001)");
  app.add_option("--smooth-rounds", smoothing.rounds, "passes over all edges when smoothing")
      ->check(CLI::Range(1, 100))
      ->default_val(3);
  app.add_option("--out", out_dir, "output directory")->default_val("quadmesh_out");
  auto* length_opt = app.add_option("--edge-length", quad_options.edge_length,
                                    "target quad edge length in model units (default: mean target edge length)");
  app.add_option("--faces", quad_options.faces, "approximate number of quads instead of --edge-length")
      ->excludes(length_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  if (length_opt->count() > 0 && !(quad_options.edge_length > 0 && std::isfinite(quad_options.edge_length))) {
    std::cerr << "error: --edge-length must be a positive length, got " << quad_options.edge_length << '\n';
    return kInvalidInput;
  }
  if (app.count("--faces") > 0 && quad_options.faces <= 0) {
    std::cerr << "error: --faces must be a positive count, got " << quad_options.faces << '\n';
    return kInvalidInput;
  }
  embed::ProblemOptions options;
  try {
    options = cli.problem_options();
  } catch (const apps::UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kUsage;
  }
  const embed::EmbedSettings settings = cli.embed_settings();
  const bool quiet = cli.quiet();
  auto stage = [&](const std::string& what, double seconds) {
    if (!quiet) std::cerr << "[quadmesh] " << what << " (" << seconds << " s)\n";
  };

  const auto out = apps::open_output(out_dir);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    const embed::Problem problem = embed::load_problem(options);
    for (const auto& w : problem.warnings) std::cerr << "warning: " << w << '\n';
    const double load_s = seconds_since(t_start);
    stage("loaded " + options.target_path + " and " + options.layout_path, load_s);

    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    const embed::EmbedResult embedded = embed::run_embedding(embedding, settings);
    cli.end_progress();
    if (!embedded.complete) {
      std::cerr << "error: cannot embed layout '" << options.layout_path << "' into '" << options.target_path
                << "': " << apps::incomplete_reason(embedded) << '\n';
      return kInvalidInput;
    }
    const auto patch_problems = embed::check_patches(embedding, embed::compute_patches(embedding));
    if (!patch_problems.empty()) throw std::logic_error(patch_problems.front());
    stage("embedded with " + cli.algorithm_name() + ", cost " + std::to_string(embedded.cost), embedded.seconds);
    embed::PathNetwork network = embed::make_path_network(embedding);
    std::optional<quad::SmoothingResult> smoothed;
    if (!no_smooth) {
      smoothed = quad::smooth_paths(network, smoothing);
      stage("smoothed paths: length " + std::to_string(smoothed->length_before) + " -> " +
                std::to_string(smoothed->length_after),
            smoothed->seconds);
    }

    const auto t_quad = Clock::now();
    const quad::QuadMeshResult quads = quad::make_quad_mesh(network, quad_options);
    const double quad_s = seconds_since(t_quad);
    for (const auto& n : quads.notices) std::cerr << "notice: " << n << '\n';
    stage("resampled " + std::to_string(quads.mesh.quads.size()) + " quads in " +
              std::to_string(quads.layout.patches.size()) + " patches",
          quad_s);

    const auto t_quality = Clock::now();
    const int patch_count = static_cast<int>(quads.layout.patches.size());
    const quad::QuadQuality quality = quad::measure_quality(quads.mesh, patch_count, network.mesh, network.face_patch);
    const auto jacobians = quad::scaled_jacobians(quads.mesh);
    const double quality_s = seconds_since(t_quality);
    stage("measured quality", quality_s);

    const auto t_write = Clock::now();
    const io::PolygonSurface surface = quad_surface(quads, jacobians);
    io::write_obj(out->file("quads.obj").string(), surface);
    io::write_vtp(out->file("quads.vtp").string(), surface);
    write_glb(out->file("quads.glb").string(), quads);
    io::write_vtp(out->file("paths.vtp").string(), io::path_polylines(network), "layout_edge");
    bool rendered = false;
    if (io::display_available()) {
      render(out->file("quads.png").string(), quads, surface);
      rendered = true;
    } else {
      std::cerr << "notice: no X display, quads.png not rendered (run under xvfb-run -a for it)\n";
    }

    Json valences = Json::object();
    for (const auto& [valence, count] : quality.irregular_valences) valences[std::to_string(valence)] = count;
    Json report = {{"version", LE_VERSION},
                   {"quad_count", quality.quad_count},
                   {"patch_count", quality.patch_count},
                   {"min_scaled_jacobian", quality.min_scaled_jacobian},
                   {"mean_scaled_jacobian", quality.mean_scaled_jacobian},
                   {"max_angle_deviation_deg", quality.max_angle_deviation_deg},
                   {"flipped_quads", quality.flipped_quads},
                   {"degenerate_quads", quality.degenerate_quads},
                   {"hausdorff_relative", quality.hausdorff_relative},
                   {"irregular_vertices", valences},
                   {"boundary_vertices", quality.boundary_vertices},
                   {"vertices", quads.mesh.points.size()}};
    report["inputs"] = {{"layout", options.layout_path},
                        {"target", options.target_path},
                        {"landmarks", cli.landmarks_path().empty() ? Json(nullptr) : Json(cli.landmarks_path())},
                        {"target_topology", apps::topology_json(problem.target_topology)},
                        {"layout_topology", apps::topology_json(problem.layout_topology)}};
    report["quad_layout"] = {{"split_ngons", quads.layout.split},
                             {"chords", quads.num_chords},
                             {"edge_length", quads.edge_length},
                             {"requested_faces", quad_options.faces > 0 ? Json(quad_options.faces) : Json(nullptr)},
                             {"patch_counts", quads.patch_counts},
                             {"uniform_weight_patches", quads.uniform_weight_patches},
                             {"dividing_edges_split", quads.dividing_edges_split},
                             {"notices", quads.notices}};
    Json embedding_json = {{"algorithm", cli.algorithm_name()},
                           {"cost", embedded.cost},
                           {"layout_flipped", problem.layout_flipped},
                           {"warnings", problem.warnings}};
    apps::add_bound_keys(embedding_json, embedded);
    embedding_json["details"] = apps::algorithm_json(settings, embedded);
    report["embedding"] = embedding_json;
    report["smoothing"] = smoothed ? apps::smoothing_json(smoothing, *smoothed) : Json(nullptr);
    report["rendered_png"] = rendered;
    report["timings"] = {{"load_s", load_s},
                         {"embed_s", embedded.seconds},
                         {"smooth_s", smoothed ? smoothed->seconds : 0.0},
                         {"quad_mesh_s", quad_s},
                         {"quality_s", quality_s},
                         {"write_s", seconds_since(t_write)},
                         {"total_s", seconds_since(t_start)}};
    {
      std::ofstream json(out->file("report.json"));
      json << report.dump(2) << '\n';
      if (!json) throw std::runtime_error("cannot write report.json");
    }
    out->commit();
    if (!quiet)
      std::cout << "quadmesh: " << quality.quad_count << " quads, " << quality.patch_count
                << " patches, min scaled Jacobian " << quality.min_scaled_jacobian << ", " << quality.flipped_quads
                << " flipped, Hausdorff " << quality.hausdorff_relative << " of the diagonal\nwrote " << out_dir
                << "/\n";
    if (quality.flipped_quads > 0 || quality.degenerate_quads > 0)
      std::cerr << "warning: " << quality.flipped_quads << " inverted and " << quality.degenerate_quads
                << " degenerate quads (a corner turns against the surface: the layout's patches have reflex or "
                   "needle corners there, or the quads are coarser than the surface's creases)\n";
    return kOk;
  });
}
