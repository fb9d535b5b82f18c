// crossparam: one layout embedded into two models gives a patchwise
// compatible bijection between them (paper Sec. 5.4); writes the map, each
// model re-meshed with the other's connectivity, distortion (numbers, and a
// heat map), and with --preview a checkerboard transferred from A to B.
// The pipeline: parse, load and embed both models, map, write.
#include "io/atomic_output.hpp"
#include "io/embedding_cli.hpp"
#include "io/embedding_export.hpp"
#include "io/map_export.hpp"
#include "io/obj_writer.hpp"
#include "io/report.hpp"
#include "io/report_errors.hpp"
#include "io/vtk_writer.hpp"

#include "embed/errors.hpp"
#include "embed/patches.hpp"
#include "map/surface_map.hpp"
#include "quad/smoothing.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };

const char* kDescription = R"(Map two models onto each other through one layout.

The layout is embedded into A and into B (same algorithm) and the paths are
smoothed. Both models are then parametrized onto one domain, every layout
face a regular polygon of unit side glued to its neighbours, with the
landmarks at the polygon corners and the paths free to move; a point of A
goes to the point of B with the same domain coordinates. A's chart is then
optimized for the conformal distortion of the map A -> B itself, no
triangle of either chart ever inverting; of that map and the one through
the plain Tutte charts, the one with fewer flipped triangles is kept
(report.json: optimization.kept). Then the vertex maps are untangled: each
vertex of a flipped triangle moves on the other surface to a nearby point
where fewer of its triangles flip (report.json: untangling). Last, they are
relaxed on the surfaces for lower distortion, no triangle flipping
(report.json: relaxation); they then leave the overlay, the exact map of the
charts, by the shifts reported there (--no-relax: they stay on it but for
the untangling's moves). Progress goes to stderr. Landmarks map exactly
onto landmarks. Layout vertex i sits on line i of --landmarks-a /
--landmarks-b, or on the nearest vertex of the layout's own vertex
positions (--layout for A, --layout-b for B: a layout with the same faces
but positions on B).

Outputs in --out DIR (atomically):
  map.txt             both directions, per vertex: face and barycentric coordinates (reloadable)
  a_as_b.obj          B's connectivity on A's surface (B's vertices mapped to A)
  b_as_a.obj          A's connectivity on B's surface
  overlay.obj         the exact map: the common refinement of both meshes (convex pieces
                      of one triangle of A and one of B), its vertices on A
  overlay_on_b.obj    the same faces with their vertices on B (vertex i of one is vertex i of the other);
                      both left out, with a warning and report.json's overlay_problem, if the
                      clipping fails
  a_distortion.vtp    A with cell data area_ratio, conformal_ratio, symmetric_dirichlet, flipped (map A -> B)
  b_distortion.vtp    the same for B -> A
  paths_a.vtp, paths_b.vtp   the embedded layout on each model
  report.json         flipped_triangles, distortion figures, optimization (energies, rounds,
                      kept), embedding costs, rendered_png, rendered_distortion_png, time
  distortion.png      heat map (needs an X display): A coloured by its A -> B conformal
                      ratio s1/s2, B by its B -> A one, side by side and seen from the
                      same side; log scale from 1 (conformal, pale yellow) to
                      --distortion-max (10, dark red) and above; flipped triangles
                      magenta, counted in the titles
  with --preview: a_textured.glb, b_textured.glb (a checkerboard projected on A,
  carried to B by the map) and preview.png (side by side; needs an X display)
Both PNGs show A upright (--up, or A's principal axis nearest the file's +Y)
and B turned to match A through the map, so both are seen from the same side.

Both models, both landmark files and the layout are read and checked before
any embedding starts. --out must be new, empty or written by crossparam
before; its old contents are replaced whole (--force: whatever it holds).

Branch-and-bound stops at --time-limit (default 30 s per model) or at the
first Ctrl-C or SIGTERM, keeping each model's best embedding so far (a model
not yet started gets its first greedy one); the map is then made from those
("interrupted": true in report.json). Once both searches are over, or at a
second signal, an interrupt aborts and writes nothing.

Exit codes: 0 ok, 1 usage error, 2 invalid input (unreadable meshes, landmark
counts, genus, a layout that cannot be embedded, embeddings that do not
match), 4 internal error, 130 (143 for SIGTERM) interrupted, outputs written.

Example:
  crossparam --layout S/sphere_f5120_fps_s1/layout_cube.obj S/sphere_f5120_fps_s1/target.obj \
    S/ellipsoid_f8000_random_s2/target.obj --landmarks-a S/sphere_f5120_fps_s1/landmarks_cube.vts \
    --landmarks-b S/ellipsoid_f8000_random_s2/landmarks_cube.vts --preview --out out/pair
)";

}  // namespace

int main(int argc, char** argv) {
  const std::atomic<bool>& interrupted = io::handle_interrupts();
  const auto t_start = apps::Clock::now();
  CLI::App app{kDescription, "crossparam"};
  std::vector<std::string> models;
  std::string layout, layout_b, landmarks_a, landmarks_b, out_dir, algo = "bnb";
  bool no_smooth = false, no_relax = false, preview = false, quiet = false, force = false;
  embed::EmbedSettings settings;
  app.add_option("--layout", layout, "layout mesh (its vertex positions place the landmarks on A)")->required();
  app.add_option("models", models, "A B: the two triangle meshes")->expected(2)->required();
  app.add_option("--layout-b", layout_b, "the same layout with vertex positions on B");
  app.add_option("--landmarks-a", landmarks_a, "landmark file for A (line i = vertex of layout vertex i)");
  app.add_option("--landmarks-b", landmarks_b, "landmark file for B");
  app.add_option("--algo", algo, "embedding algorithm: bnb, greedy, praun, kraevoy, schreiner")
      ->check(CLI::IsMember({"bnb", "greedy", "praun", "kraevoy", "schreiner"}))
      ->default_val("bnb");
  app.add_option("--time-limit", settings.branch_and_bound.time_limit_s,
                 "bnb: seconds per model (inf: none); Ctrl-C also stops the search, keeping the best so far")
      ->check(apps::positive_seconds())
      ->default_val(apps::kDefaultTimeLimitS);
  app.add_option("--threads", settings.branch_and_bound.threads, "bnb: worker threads, 0 = all")
      ->check(CLI::Range(0, 256));
  app.add_flag("--no-smooth", no_smooth, "map through the shortest paths (default: smooth them first)");
  app.add_flag("--no-relax", no_relax,
               "keep the vertex maps where the untangling left them, on the overlay (default: relax them "
               "for lower distortion)");
  double distortion_max = 10;
  app.add_option("--distortion-max", distortion_max,
                 "distortion.png: conformal ratio at the top of the colour scale (and above)")
      ->default_val(10);
  app.add_flag("--preview", preview, "texture-transfer preview: a checkerboard from A carried to B");
  apps::add_output_options(app, out_dir, force, "crossparam");
  app.add_flag("-q,--quiet", quiet, "print nothing but warnings and errors");
  std::vector<double> up;
  app.add_option("--up", up, "up direction of A in the PNGs, X,Y,Z (default: from A's principal axes; B follows A)")
      ->delimiter(',')
      ->expected(3);
  if (const auto exit_code = apps::parse_command_line(app, argc, argv)) return *exit_code;
  // Checked here, not by CLI11, whose range check lets NaN through and
  // prints its bounds in full.
  if (!(std::isfinite(distortion_max) && distortion_max > 1)) {
    std::cerr << "error: --distortion-max must be a finite number above 1, got " << distortion_max << '\n';
    return kInvalidInput;  // as quadmesh's --edge-length and --up
  }
  std::optional<Eigen::Vector3d> up_vector;
  if (!apps::read_up_direction(up, up_vector)) return kInvalidInput;
  settings.algorithm = *embed::parse_algorithm(algo);
  settings.branch_and_bound.stop = &interrupted;
  auto say = [&](const std::string& what) {
    if (!quiet) std::cerr << "[crossparam] " << what << " (" << apps::seconds_since(t_start) << " s)\n";
  };

  const auto out = apps::open_output(out_dir, "crossparam", force);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    apps::MappedModel a, b;
    // Every input is checked before the first (long) embedding.
    for (apps::MappedModel* m : {&a, &b}) {
      const bool is_a = m == &a;
      embed::ProblemOptions options;
      options.target_path = m->target_path = is_a ? models[0] : models[1];
      options.layout_path = is_a || layout_b.empty() ? layout : layout_b;
      options.landmarks_path = is_a ? landmarks_a : landmarks_b;
      m->problem = embed::load_problem(options);
      for (const auto& w : m->problem.warnings) std::cerr << "warning: " << (is_a ? "A: " : "B: ") << w << '\n';
    }
    if (a.problem.layout_topology.num_boundary_loops > 0)
      throw embed::InputError("layout '" + layout + "' has a boundary: a disk layout maps only the region inside " +
                              "it, and crossparam maps whole models (use closed layouts)");
    if (a.problem.layout_flipped != b.problem.layout_flipped)
      throw embed::InputError("the layout faces along A's surface but against B's (or the other way round): "
                              "the two models are oriented differently");
    for (apps::MappedModel* m : {&a, &b}) {
      const bool is_a = m == &a;
      m->embedding = std::make_unique<embed::Embedding>(m->problem.layout, m->problem.target, m->problem.landmarks);
      m->embedded = embed::run_embedding(*m->embedding, settings);
      if (!m->embedded.complete || !embed::has_valid_patches(*m->embedding))
        throw embed::InputError("cannot embed layout '" + (is_a || layout_b.empty() ? layout : layout_b) +
                                "' into '" + m->target_path + "' with " + algo + ": " +
                                embed::incomplete_reason(m->embedded));
      m->network = embed::make_path_network(*m->embedding);
      if (!no_smooth) m->smoothing = quad::smooth_paths(m->network);
      say(std::string("embedded the layout into ") + (is_a ? "A" : "B") + ", cost " + std::to_string(m->embedded.cost) +
          (m->embedded.interrupted ? " (search interrupted)" : ""));
    }
    // Mapping has no partial result to keep.
    io::abort_on_interrupt();
    const bool was_interrupted = a.embedded.interrupted || b.embedded.interrupted;
    map::MapSettings map_settings;
    map_settings.overlay = true;
    if (no_relax) map_settings.relaxation.max_sweeps = 0;
    map_settings.progress = [&](const std::string& line) { say(line); };
    const map::CrossParameterization m =
        map::cross_parameterize(a.network, a.problem.target, b.network, b.problem.target, map_settings);
    say("mapped, " + std::to_string(m.distortion_a_to_b.flipped_count + m.distortion_b_to_a.flipped_count) +
        " flipped triangles");

    const auto& ma = a.problem.target;
    const auto& mb = b.problem.target;
    map::write_map(out->file("map.txt").string(), m, ma.num_faces(), mb.num_faces());
    io::write_obj(out->file("a_as_b.obj").string(), io::remeshed_surface(ma, mb, m.b_to_a));
    io::write_obj(out->file("b_as_a.obj").string(), io::remeshed_surface(mb, ma, m.a_to_b));
    if (m.overlay_problem.empty()) {
      io::write_obj(out->file("overlay.obj").string(), io::PolygonSurface{m.overlay.on_a, m.overlay.faces, {}, {}});
      io::write_obj(out->file("overlay_on_b.obj").string(),
                    io::PolygonSurface{m.overlay.on_b, m.overlay.faces, {}, {}});
    }
    io::write_vtp(out->file("a_distortion.vtp").string(), io::distortion_surface(ma, m.distortion_a_to_b));
    io::write_vtp(out->file("b_distortion.vtp").string(), io::distortion_surface(mb, m.distortion_b_to_a));
    io::write_vtp(out->file("paths_a.vtp").string(), io::path_polylines(a.network), "layout_edge");
    io::write_vtp(out->file("paths_b.vtp").string(), io::path_polylines(b.network), "layout_edge");
    io::DistortionImageOptions picture;
    picture.name_a = std::filesystem::path(a.target_path).filename().string();
    picture.name_b = std::filesystem::path(b.target_path).filename().string();
    picture.scale.max_ratio = distortion_max;
    picture.up = up_vector;
    const bool rendered_distortion = io::write_distortion_image(*out, ma, mb, m, picture);
    const bool rendered =
        preview && io::write_texture_preview(*out, ma, mb, m, std::filesystem::path(a.target_path).filename().string(),
                                             std::filesystem::path(b.target_path).filename().string(), up_vector);

    apps::Json report = apps::crossparam_report(m, a, b, algo, preview, rendered);
    report["rendered_distortion_png"] = rendered_distortion;
    report["interrupted"] = was_interrupted;
    report["total_s"] = apps::seconds_since(t_start);
    apps::write_json(out->file("report.json"), report);
    out->commit();
    if (!quiet)
      std::cout << "crossparam: " << report["flipped_triangles"] << " flipped triangles, mean conformal ratio "
                << m.distortion_a_to_b.mean_conformal_ratio << " (A -> B)\nwrote " << out_dir << "/\n";
    if (report["flipped_triangles"].get<int>() > 0)
      std::cerr << "warning: " << report["flipped_triangles"] << " triangles of the maps are flipped\n";
    if (!m.overlay_problem.empty())
      std::cerr << "warning: overlay.obj and overlay_on_b.obj not written: " << m.overlay_problem << '\n';
    return was_interrupted ? 128 + io::interrupt_signal() : kOk;
  });
}
