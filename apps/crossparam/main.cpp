// crossparam: one layout embedded into two models gives a patchwise
// compatible bijection between them (paper Sec. 5.4); writes the map, each
// model re-meshed with the other's connectivity, distortion, and with
// --preview a checkerboard transferred from A to B.
// Thin by design: parse, call libembed and libmap, write.
#include "io/embedding_cli.hpp"
#include "io/report_errors.hpp"

#include "embed/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/embedding_export.hpp"
#include "io/export.hpp"
#include "io/polygon_export.hpp"
#include "io/textured_export.hpp"
#include "embed/patches.hpp"
#include "embed/problem.hpp"
#include "embed/run.hpp"
#include "quad/smoothing.hpp"
#include "map/surface_map.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };
using apps::Json;
using Clock = std::chrono::steady_clock;

const char* kDescription = R"(Map two models onto each other through one layout.

The layout is embedded into A and into B (same algorithm), the paths are
smoothed, and every patch of A and its partner on B are mapped onto the same
polygon; a point of A goes to the point of B with the same polygon
coordinates. Landmarks map to landmarks, points on a layout edge to the same
arc-length fraction of the partner path. Layout vertex i sits on line i of
--landmarks-a / --landmarks-b, or on the nearest vertex of the layout's own
vertex positions (--layout for A, --layout-b for B: a layout with the same
faces but positions on B).

Outputs in --out DIR (atomically):
  map.txt             both directions, per vertex: face and barycentric coordinates (reloadable)
  a_as_b.obj          B's connectivity on A's surface (B's vertices mapped to A)
  b_as_a.obj          A's connectivity on B's surface
  a_distortion.vtp    A with cell data area_ratio, conformal_ratio, symmetric_dirichlet, flipped (map A -> B)
  b_distortion.vtp    the same for B -> A
  paths_a.vtp, paths_b.vtp   the embedded layout on each model
  report.json         flipped_triangles, distortion figures, embedding costs, time
  with --preview: a_textured.glb, b_textured.glb (a checkerboard projected on A,
  carried to B by the map) and preview.png (side by side; needs an X display)

Exit codes: 0 ok, 1 usage error, 2 invalid input (unreadable meshes, landmark
counts, genus, a layout that cannot be embedded, embeddings that do not
match), 4 internal error.

Example:
  crossparam --layout S/sphere_f5120_fps_s1/layout_cube.obj S/sphere_f5120_fps_s1/target.obj \
    S/ellipsoid_f8000_random_s2/target.obj --landmarks-a S/sphere_f5120_fps_s1/landmarks_cube.vts \
    --landmarks-b S/ellipsoid_f8000_random_s2/landmarks_cube.vts --preview --out out/pair
)";

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// `mesh`'s positions with `connectivity`'s faces: connectivity's vertices mapped by `map`.
io::LabeledSurface remeshed(const embed::RefinableMesh& mesh, const embed::RefinableMesh& connectivity,
                                   const map::VertexMap& to_mesh) {
  io::LabeledSurface s;
  for (const auto& p : to_mesh.image) s.points.push_back(map::position(mesh, p));
  for (int f = 0; f < connectivity.num_faces(); ++f) s.triangles.push_back(connectivity.face_vertices(f));
  return s;
}

io::PolygonSurface distortion_surface(const embed::RefinableMesh& mesh, const map::Distortion& d) {
  io::PolygonSurface s;
  for (int v = 0; v < mesh.num_vertices(); ++v) s.points.push_back(mesh.position(v));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto fv = mesh.face_vertices(f);
    s.polygons.push_back({fv[0], fv[1], fv[2]});
  }
  s.double_cell_data = {{"area_ratio", d.area_ratio},
                        {"conformal_ratio", d.conformal_ratio},
                        {"symmetric_dirichlet", d.symmetric_dirichlet}};
  s.int_cell_data = {{"flipped", std::vector<int>(d.flipped.begin(), d.flipped.end())}};
  return s;
}

Json distortion_json(const map::Distortion& d) {
  return {{"flipped_triangles", d.flipped_count},
          {"max_area_ratio", d.max_area_ratio},
          {"mean_area_ratio", d.mean_area_ratio},
          {"max_conformal_ratio", d.max_conformal_ratio},
          {"mean_conformal_ratio", d.mean_conformal_ratio},
          {"max_symmetric_dirichlet", d.max_symmetric_dirichlet},
          {"mean_symmetric_dirichlet", d.mean_symmetric_dirichlet}};
}

/// Texture coordinates of A: a planar projection along A's shortest
/// bounding-box axis, `squares` checker squares across the longest side.
std::vector<Eigen::Vector2d> projected_texcoords(const embed::RefinableMesh& mesh) {
  Eigen::Vector3d lo = mesh.position(0), hi = lo;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    lo = lo.cwiseMin(mesh.position(v));
    hi = hi.cwiseMax(mesh.position(v));
  }
  const Eigen::Vector3d extent = hi - lo;
  int normal_axis;
  extent.minCoeff(&normal_axis);
  const int u = (normal_axis + 1) % 3, w = (normal_axis + 2) % 3;
  const double size = std::max(extent[u], extent[w]);
  std::vector<Eigen::Vector2d> uv;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    uv.emplace_back((mesh.position(v)[u] - lo[u]) / size, (mesh.position(v)[w] - lo[w]) / size);
  return uv;
}

io::TexturedSurface textured(const embed::RefinableMesh& mesh, std::vector<Eigen::Vector2d> uv) {
  io::TexturedSurface s;
  for (int v = 0; v < mesh.num_vertices(); ++v) s.points.push_back(mesh.position(v));
  for (int f = 0; f < mesh.num_faces(); ++f) s.triangles.push_back(mesh.face_vertices(f));
  s.texcoords = std::move(uv);
  return s;
}

struct Model {
  embed::Problem problem;
  std::unique_ptr<embed::Embedding> embedding;
  embed::EmbedResult embedded;
  embed::PathNetwork network;
  std::optional<quad::SmoothingResult> smoothing;
};

}  // namespace

int main(int argc, char** argv) {
  const auto t_start = Clock::now();
  CLI::App app{kDescription, "crossparam"};
  std::vector<std::string> models;
  std::string layout, layout_b, landmarks_a, landmarks_b, out_dir = "crossparam_out", algo = "bnb";
  bool no_smooth = false, preview = false, quiet = false;
  embed::EmbedSettings settings;
  app.add_option("--layout", layout, "layout mesh (its vertex positions place the landmarks on A)")->required();
  app.add_option("models", models, "A B: the two triangle meshes")->expected(2)->required();
  app.add_option("--layout-b", layout_b, "the same layout with vertex positions on B");
  app.add_option("--landmarks-a", landmarks_a, "landmark file for A (line i = vertex of layout vertex i)");
  app.add_option("--landmarks-b", landmarks_b, "landmark file for B");
  app.add_option("--algo", algo, "embedding algorithm: bnb, greedy, praun, kraevoy, schreiner")
      ->check(CLI::IsMember({"bnb", "greedy", "praun", "kraevoy", "schreiner"}))
      ->default_val("bnb");
  app.add_option("--time-limit", settings.branch_and_bound.time_limit_s, "bnb: seconds per model")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", settings.branch_and_bound.threads, "bnb: worker threads, 0 = all")
      ->check(CLI::Range(0, 256));
  app.add_flag("--no-smooth", no_smooth, "map through the shortest paths (default: smooth them first)");
  app.add_flag("--preview", preview, "texture-transfer preview: a checkerboard from A carried to B");
  app.add_option("--out", out_dir, "output directory")->default_val("crossparam_out");
  app.add_flag("-q,--quiet", quiet, "print nothing but warnings and errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  settings.algorithm = *embed::parse_algorithm(algo);
  auto say = [&](const std::string& what) {
    if (!quiet) std::cerr << "[crossparam] " << what << " (" << seconds_since(t_start) << " s)\n";
  };

  const auto out = apps::open_output(out_dir);
  if (!out) return kUsage;

  return apps::report_errors([&]() -> int {
    Model a, b;
    for (Model* m : {&a, &b}) {
      const bool is_a = m == &a;
      embed::ProblemOptions options;
      options.target_path = is_a ? models[0] : models[1];
      options.layout_path = is_a || layout_b.empty() ? layout : layout_b;
      options.landmarks_path = is_a ? landmarks_a : landmarks_b;
      m->problem = embed::load_problem(options);
      for (const auto& w : m->problem.warnings) std::cerr << "warning: " << (is_a ? "A: " : "B: ") << w << '\n';
      m->embedding = std::make_unique<embed::Embedding>(m->problem.layout, m->problem.target, m->problem.landmarks);
      m->embedded = embed::run_embedding(*m->embedding, settings);
      if (!m->embedded.complete || !embed::has_valid_patches(*m->embedding))
        throw embed::InputError("cannot embed layout '" + options.layout_path + "' into '" + options.target_path +
                                "' with " + algo);
      m->network = embed::make_path_network(*m->embedding);
      if (!no_smooth) m->smoothing = quad::smooth_paths(m->network);
      say(std::string("embedded the layout into ") + (is_a ? "A" : "B") + ", cost " + std::to_string(m->embedded.cost));
    }
    if (a.problem.layout_topology.num_boundary_loops > 0)
      throw embed::InputError("layout '" + layout + "' has a boundary: a disk layout maps only the region inside " +
                              "it, and crossparam maps whole models (use closed layouts)");
    if (a.problem.layout_flipped != b.problem.layout_flipped)
      throw embed::InputError("the layout faces along A's surface but against B's (or the other way round): "
                              "the two models are oriented differently");
    const map::CrossParameterization m =
        map::cross_parameterize(a.network, a.problem.target, b.network, b.problem.target);
    say("mapped, " + std::to_string(m.distortion_a_to_b.flipped_count + m.distortion_b_to_a.flipped_count) +
        " flipped triangles");

    const auto& ma = a.problem.target;
    const auto& mb = b.problem.target;
    map::write_map(out->file("map.txt").string(), m, ma.num_faces(), mb.num_faces());
    io::write_obj(out->file("a_as_b.obj").string(), remeshed(ma, mb, m.b_to_a));
    io::write_obj(out->file("b_as_a.obj").string(), remeshed(mb, ma, m.a_to_b));
    io::write_vtp(out->file("a_distortion.vtp").string(), distortion_surface(ma, m.distortion_a_to_b));
    io::write_vtp(out->file("b_distortion.vtp").string(), distortion_surface(mb, m.distortion_b_to_a));
    io::write_vtp(out->file("paths_a.vtp").string(), io::path_polylines(a.network), "layout_edge");
    io::write_vtp(out->file("paths_b.vtp").string(), io::path_polylines(b.network), "layout_edge");
    bool rendered = false;
    if (preview) {
      const std::vector<Eigen::Vector2d> uv_a = projected_texcoords(ma);
      std::vector<Eigen::Vector2d> uv_b;
      for (const auto& p : m.b_to_a.image) {
        const auto fv = ma.face_vertices(p.face);
        uv_b.push_back(p.barycentric[0] * uv_a[fv[0]] + p.barycentric[1] * uv_a[fv[1]] + p.barycentric[2] * uv_a[fv[2]]);
      }
      const io::RgbImage checker = io::checkerboard_image(512, 8);
      const auto ta = textured(ma, uv_a), tb = textured(mb, uv_b);
      io::write_textured_glb(out->file("a_textured.glb").string(), ta, checker);
      io::write_textured_glb(out->file("b_textured.glb").string(), tb, checker);
      if (io::display_available()) {
        io::RenderOptions options;
        options.width = 1600;
        options.height = 800;
        io::render_textured_png(out->file("preview.png").string(), {ta, tb}, checker, options);
        rendered = true;
      } else {
        std::cerr << "notice: no X display, preview.png not rendered (run under xvfb-run -a for it)\n";
      }
    }

    Json report = {{"version", LE_VERSION},
                   {"flipped_triangles", m.distortion_a_to_b.flipped_count + m.distortion_b_to_a.flipped_count},
                   {"a_to_b", distortion_json(m.distortion_a_to_b)},
                   {"b_to_a", distortion_json(m.distortion_b_to_a)},
                   {"map_s", m.seconds}};
    for (const Model* model : {&a, &b}) {
      const bool is_a = model == &a;
      Json j = {{"target", is_a ? models[0] : models[1]},
                {"vertices", model->problem.target.num_vertices()},
                {"faces", model->problem.target.num_faces()},
                {"algorithm", algo},
                {"cost", model->embedded.cost},
                {"embed_s", model->embedded.seconds},
                {"layout_flipped", model->problem.layout_flipped}};
      if (model->smoothing)
        j["smoothing"] = {{"length_before", model->smoothing->length_before},
                          {"length_after", model->smoothing->length_after},
                          {"seconds", model->smoothing->seconds}};
      report[is_a ? "a" : "b"] = j;
    }
    report["preview"] = preview;
    report["rendered_png"] = rendered;
    report["total_s"] = seconds_since(t_start);
    {
      std::ofstream json(out->file("report.json"));
      json << report.dump(2) << '\n';
      if (!json) throw std::runtime_error("cannot write report.json");
    }
    out->commit();
    if (!quiet)
      std::cout << "crossparam: " << report["flipped_triangles"] << " flipped triangles, mean conformal ratio "
                << m.distortion_a_to_b.mean_conformal_ratio << " (A -> B)\nwrote " << out_dir << "/\n";
    if (report["flipped_triangles"].get<int>() > 0)
      std::cerr << "warning: " << report["flipped_triangles"] << " triangles of the maps are flipped\n";
    return kOk;
  });
}
