// quadmesh: embeds a layout, then resamples each patch into a regular grid
// of quads, giving a quad mesh whose base complex is the layout.
// The pipeline: parse, load, embed, smooth, quad mesh, measure, write.
#include "io/embedding_cli.hpp"
#include "io/quad_export.hpp"
#include "io/report.hpp"
#include "io/report_errors.hpp"

#include "embed/patches.hpp"
#include "embed/path_network.hpp"
#include "quad/quad_mesh.hpp"
#include "quad/smoothing.hpp"

#include <cmath>
#include <iostream>
#include <optional>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };

const char* kDescription = R"(Quad-remesh a triangle mesh along an embedded layout.

The layout (a polygon mesh whose vertices are landmarks) is embedded into the
target as non-crossing shortest paths (as `embed` does; branch-and-bound by
default), without its vertices of valence 2 (--keep-valence-2 keeps them),
then the paths are smoothed (Praun 2001: each re-traced through the
middle of its two patches, same homotopy class; --no-smooth keeps them).
Each patch gets an a x b rectangle and all patches are parametrized together
and seamlessly: the layout edges may move across the surface, no triangle
inverts, distortion (mostly angles) is minimized, quads may become up to
--max-aspect times longer than wide (default 2; 1: squares) where that
lowers their shear. The integer grid of every
rectangle is lifted to the surface, so the quad mesh's base complex is
exactly the layout; last, points around poor quads are relaxed on the
surface, then all points for squarer quads (--no-relax keeps the grid as
lifted). In a layout with faces other
than quads, those are first split on the surface, every n-gon into n quads
around a centre point; its quads stay whole.
Quads per layout edge come from --edge-length (default: the target's mean
edge length) or --faces; opposite sides of every patch get equal counts.

Outputs in --out DIR (written atomically: all or nothing):
  quads.obj      the quad mesh
  quads.vtp      the quad mesh with cell data "patch", "layout_face", "scaled_jacobian" (ParaView)
  quads.glb      the quad mesh coloured by patch, quad edges as lines (Blender, web viewers)
  paths.vtp      the embedded layout edges on the target
  quads.png      render of the quad mesh by patch, patch boundaries drawn wide
  quads_quality.png  the same view coloured by scaled Jacobian (green 1, yellow 0.5,
                 orange 0, red inverted); both renders need an X display (e.g.
                 xvfb-run -a quadmesh ...; skipped with a notice otherwise) and show
                 the model upright: --up, or the principal axis nearest the file's +Y
  report.json    quad_count, patch_count, min_scaled_jacobian, flipped_quads,
                 Hausdorff distance, valences, embedding figures, timings

--out must be new, empty or written by quadmesh before; its old contents
are replaced whole (--force: whatever it holds).

Branch-and-bound stops at --time-limit (default 30 s) or at the first Ctrl-C
or SIGTERM; the quad mesh is then made from the best embedding so far
("interrupted": true in report.json). Once the search is over, or at a
second signal, an interrupt aborts and writes nothing.

Exit codes: 0 ok, 1 usage error, 2 invalid input (including a layout that
cannot be embedded, or --edge-length <= 0), 4 internal error, 130 (143 for
SIGTERM) interrupted, outputs written.

Example:
  quadmesh --layout examples/fish/fish_layout.obj examples/fish/fish.obj --time-limit 20 --out out/fish-quads
)";

}  // namespace

int main(int argc, char** argv) {
  using apps::seconds_since;
  const std::atomic<bool>& interrupted = io::handle_interrupts();
  const auto t_start = apps::Clock::now();
  CLI::App app{kDescription, "quadmesh"};
  apps::EmbeddingCli cli;
  cli.add_options(app);
  std::string out_dir;
  bool force = false;
  quad::QuadMeshOptions quad_options;
  bool no_smooth = false;
  quad::SmoothingOptions smoothing;
  app.add_flag("--no-smooth", no_smooth, "keep the shortest paths (default: smooth them first, Praun 2001)");
  bool no_relax = false;
  app.add_flag("--no-relax", no_relax, "skip the final relaxation of the points on the surface");
  bool keep_valence_two = false;
  app.add_flag("--keep-valence-2", keep_valence_two,
               "keep the layout's vertices with two edges as landmarks (default: drop them, their two edges "
               "become one)");
  app.add_option("--smooth-rounds", smoothing.rounds, "passes over all edges when smoothing")
      ->check(CLI::Range(1, 100))
      ->default_val(3);
  apps::add_output_options(app, out_dir, force, "quadmesh");
  auto* length_opt = app.add_option("--edge-length", quad_options.edge_length,
                                    "target quad edge length in model units (default: mean target edge length)");
  app.add_option("--faces", quad_options.faces, "approximate number of quads instead of --edge-length")
      ->excludes(length_opt);
  app.add_option("--max-aspect", quad_options.max_aspect,
                 "how much longer than wide quads may be made where that lowers their shear (1: squares)")
      ->check(CLI::Range(1.0, 100.0))
      ->default_val(quad_options.max_aspect);
  std::vector<double> up;
  app.add_option("--up", up, "up direction of the renders, X,Y,Z (default: from the principal axes)")
      ->delimiter(',')
      ->expected(3);
  if (const auto exit_code = apps::parse_command_line(app, argc, argv)) return *exit_code;
  std::optional<Eigen::Vector3d> up_vector;
  if (!apps::read_up_direction(up, up_vector)) return kInvalidInput;
  if (length_opt->count() > 0 && !(quad_options.edge_length > 0 && std::isfinite(quad_options.edge_length))) {
    std::cerr << "error: --edge-length must be a positive length, got " << quad_options.edge_length << '\n';
    return kInvalidInput;
  }
  if (app.count("--faces") > 0 && quad_options.faces <= 0) {
    std::cerr << "error: --faces must be a positive count, got " << quad_options.faces << '\n';
    return kInvalidInput;
  }
  std::optional<embed::ProblemOptions> options = cli.problem_options();
  if (!options) return kUsage;
  options->drop_valence_two = !keep_valence_two;
  const embed::EmbedSettings settings = cli.embed_settings(&interrupted);
  auto stage = [&](const std::string& what, double seconds) {
    if (!cli.quiet()) std::cerr << "[quadmesh] " << what << " (" << seconds << " s)\n";
  };

  const auto out = apps::open_output(out_dir, "quadmesh", force);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    const embed::Problem problem = embed::load_problem(*options);
    for (const auto& w : problem.warnings) std::cerr << "warning: " << w << '\n';
    const double load_s = seconds_since(t_start);
    stage("loaded " + options->target_path + " and " + options->layout_path, load_s);

    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    const embed::EmbedResult embedded = embed::run_embedding(embedding, settings);
    cli.end_progress();
    // The stages below have no partial result to keep.
    io::abort_on_interrupt();
    if (!embedded.complete) {
      std::cerr << "error: cannot embed layout '" << options->layout_path << "' into '" << options->target_path
                << "': " << embed::incomplete_reason(embedded) << '\n';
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

    if (!cli.quiet()) std::cerr << "[quadmesh] " << apps::quad_request_summary(problem.target, quad_options) << '\n';
    const auto t_quad = apps::Clock::now();
    quad_options.relax = !no_relax;
    const quad::QuadMeshResult quads = quad::make_quad_mesh(network, quad_options);
    const double quad_s = seconds_since(t_quad);
    for (const auto& n : quads.notices) std::cerr << "notice: " << n << '\n';
    stage("resampled " + std::to_string(quads.mesh.quads.size()) + " quads in " +
              std::to_string(quads.layout.patches.size()) + " patches",
          quad_s);

    const auto t_quality = apps::Clock::now();
    const int patch_count = static_cast<int>(quads.layout.patches.size());
    const quad::QuadQuality quality = quad::measure_quality(quads.mesh, patch_count, network.mesh, network.face_patch);
    const auto jacobians = quad::scaled_jacobians(quads.mesh);
    const double quality_s = seconds_since(t_quality);
    stage("measured quality", quality_s);

    const auto t_write = apps::Clock::now();
    const bool rendered = io::write_quad_files(*out, quads, jacobians, network, up_vector);

    apps::Json report = apps::quadmesh_report(cli, *options, problem, settings, embedded, quad_options, quads,
                                              quality, smoothing, smoothed, rendered);
    report["timings"] = {{"load_s", load_s},
                         {"embed_s", embedded.seconds},
                         {"smooth_s", smoothed ? smoothed->seconds : 0.0},
                         {"quad_mesh_s", quad_s},
                         {"quality_s", quality_s},
                         {"write_s", seconds_since(t_write)},
                         {"total_s", seconds_since(t_start)}};
    apps::write_json(out->file("report.json"), report);
    out->commit();
    apps::print_quadmesh_summary(quality, jacobians, quads, problem, out_dir, cli.quiet());
    return embedded.interrupted ? 128 + io::interrupt_signal() : kOk;
  });
}
