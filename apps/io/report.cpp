// Report sections and the apps' whole reports (see io/report.hpp). Key
// order is part of the format (ordered_json): tests and scripts read these.
#include "io/report.hpp"

#include "io/plots.hpp"

#include <cmath>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <iostream>
#include <stdexcept>

namespace apps {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Json finite_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json topology_json(const embed::SurfaceTopology& t) {
  return {{"vertices", t.num_vertices}, {"edges", t.num_edges}, {"faces", t.num_faces},
          {"boundary_loops", t.num_boundary_loops}, {"euler_characteristic", t.euler_characteristic()}};
}

Json bnb_settings_json(const embed::BranchAndBoundSettings& s) {
  return {{"gap", s.gap},
          {"time_limit_s", finite_or_null(s.time_limit_s)},
          {"threads", s.threads},
          {"greedy_init", s.greedy_init},
          {"priority", embed::to_string(s.priority)},
          {"lower_bound", s.lower_bound == embed::LowerBoundKind::EmbeddedOnly ? "embedded-only" : "candidates"},
          {"hashing", s.hashing},
          {"delay_nonconflicting", s.delay_nonconflicting}};
}

Json algorithm_json(const embed::EmbedSettings& settings, const embed::EmbedResult& r) {
  if (r.greedy) return {{"settled_nodes", r.greedy->settled_nodes}};
  const auto& b = *r.branch_and_bound;
  Json greedy = Json::object();
  for (const auto& [name, cost] : b.greedy_costs) greedy[name] = cost;
  return {{"settings", bnb_settings_json(settings.branch_and_bound)},
          {"threads", b.threads},
          {"best_from", b.best_from},
          {"timed_out", b.timed_out},
          {"greedy_costs", greedy},
          {"greedy_s", b.greedy_seconds},
          {"states_created", b.states_created},
          {"duplicates_skipped", b.duplicates_skipped},
          {"peak_queue", b.peak_queue},
          {"peak_live_states", b.peak_live_states},
          {"peak_rss_mib", b.peak_rss_mib}};
}

Json bound_events_json(const embed::EmbedResult& r) {
  Json events = Json::array();
  if (r.branch_and_bound)
    for (const auto& e : r.branch_and_bound->events)
      events.push_back({{"time_s", e.time_s}, {"upper_bound", finite_or_null(e.upper_bound)},
                        {"lower_bound", finite_or_null(e.lower_bound)}});
  return events;
}

void add_bound_keys(Json& report, const embed::EmbedResult& r) {
  if (!r.branch_and_bound) return;
  const auto& b = *r.branch_and_bound;
  report["lower_bound"] = b.lower_bound;
  report["gap"] = b.gap;
  report["proven"] = b.proven;
  report["interrupted"] = b.interrupted;
  report["time_to_best_s"] = b.time_to_best_s;
  report["nodes"] = b.nodes;
}

Json smoothing_json(const quad::SmoothingOptions& options, const quad::SmoothingResult& r) {
  return {{"rounds", options.rounds},
          {"length_before", r.length_before},
          {"length_after", r.length_after},
          {"length_after_round", r.length_after_round},
          {"retraced", r.retraced},
          {"kept", r.kept},
          {"seconds", r.seconds}};
}

Json inputs_json(const embed::ProblemOptions& options, const embed::Problem& problem) {
  return {{"layout", options.layout_path},
          {"target", options.target_path},
          {"landmarks", options.landmarks_path.empty() ? Json(nullptr) : Json(options.landmarks_path)},
          // What the nearest target vertices were found for (ProblemOptions::snap).
          {"snapped_from", !options.landmarks_path.empty() || !options.landmarks.empty() ? Json(nullptr)
                           : problem.snapped_limit_points                              ? Json("limit points")
                                                                                        : Json("layout vertices")},
          {"target_topology", topology_json(problem.target_topology)},
          {"layout_topology", topology_json(problem.layout_topology)}};
}

void write_json(const std::filesystem::path& path, const Json& report) {
  std::ofstream json(path);
  json << report.dump(2) << '\n';
  if (!json) throw std::runtime_error("cannot write " + path.filename().string());
}

void write_bounds(const io::AtomicOutputDir& out, const embed::EmbedResult& outcome, const std::string& title) {
  std::ofstream csv(out.file("bounds.csv"));
  csv.precision(17);
  csv << "time_s,upper_bound,lower_bound\n";
  std::vector<io::BoundSample> samples;
  for (const auto& e : outcome.branch_and_bound->events) {
    csv << e.time_s << ',' << e.upper_bound << ',' << e.lower_bound << '\n';
    samples.push_back({e.time_s, e.upper_bound, e.lower_bound});
  }
  if (!csv) throw std::runtime_error("cannot write bounds.csv");
  io::write_bounds_plot(out.file("bounds.png").string(), samples, outcome.seconds, title);
}

Json embed_report(const EmbeddingCli& cli, const embed::ProblemOptions& options, const embed::Problem& problem,
                  const embed::EmbedSettings& settings, const embed::Embedding& embedding,
                  const embed::EmbedResult& outcome, const embed::PathNetwork& network,
                  const std::vector<std::string>& patch_problems, const quad::SmoothingOptions& smoothing,
                  const std::optional<quad::SmoothingResult>& smoothed) {
  const std::string& algo_name = cli.algorithm_name();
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
  add_bound_keys(report, outcome);
  report["inputs"] = inputs_json(options, problem);
  report["settings"] = {{"algorithm", algo_name},
                        {"orientation", cli.orientation_name()},
                        {"fit_layout", cli.fit_layout()},
                        {"snap", cli.snap_name()},
                        {"landmarks", options.landmarks_path.empty() ? "nearest target vertex" : "file"}};
  report["layout_flipped"] = problem.layout_flipped;
  report["opposed_area_fraction"] = problem.opposed_area_fraction;
  report["warnings"] = problem.warnings;
  report["landmarks"] = problem.landmarks;
  report["insertion_sequence"] = embedding.insertion_sequence();
  report["missing_edges"] = outcome.missing_edges;
  report["edges"] = edges;
  report["refined_target"] = {{"vertices", network.mesh.num_vertices()}, {"faces", network.mesh.num_faces()}};
  if (smoothed) report["smoothing"] = smoothing_json(smoothing, *smoothed);
  report["patches"] = {{"count", outcome.complete ? static_cast<int>(layout.n_faces()) : 0},
                       {"problems", patch_problems}};
  report[algo_name == "bnb" ? "branch_and_bound" : "greedy"] = algorithm_json(settings, outcome);
  if (algo_name == "bnb") report["bound_events"] = bound_events_json(outcome);
  return report;
}

Json quadmesh_report(const EmbeddingCli& cli, const embed::ProblemOptions& options, const embed::Problem& problem,
                     const embed::EmbedSettings& settings, const embed::EmbedResult& embedded,
                     const quad::QuadMeshOptions& quad_options, const quad::QuadMeshResult& quads,
                     const quad::QuadQuality& quality, const quad::SmoothingOptions& smoothing,
                     const std::optional<quad::SmoothingResult>& smoothed, bool rendered) {
  Json valences = Json::object();
  for (const auto& [valence, count] : quality.irregular_valences) valences[std::to_string(valence)] = count;
  Json report = {{"version", LE_VERSION},
                 {"quad_count", quality.quad_count},
                 {"patch_count", quality.patch_count},
                 {"min_scaled_jacobian", quality.min_scaled_jacobian},
                 {"mean_scaled_jacobian", quality.mean_scaled_jacobian},
                 {"max_angle_deviation_deg", quality.max_angle_deviation_deg},
                 {"median_aspect_ratio", finite_or_null(quality.median_aspect_ratio)},
                 {"p90_aspect_ratio", finite_or_null(quality.p90_aspect_ratio)},
                 {"flipped_quads", quality.flipped_quads},
                 {"degenerate_quads", quality.degenerate_quads},
                 {"hausdorff_relative", quality.hausdorff_relative},
                 {"irregular_vertices", valences},
                 {"boundary_vertices", quality.boundary_vertices},
                 {"vertices", quads.mesh.points.size()}};
  report["inputs"] = inputs_json(options, problem);
  report["quad_layout"] = {{"split_faces", quads.layout.split_faces},
                           {"chords", quads.num_chords},
                           {"edge_length", quads.edge_length},
                           {"requested_faces", quad_options.faces > 0 ? Json(quad_options.faces) : Json(nullptr)},
                           {"patch_counts", quads.patch_counts},
                           {"uniform_weight_patches", quads.uniform_weight_patches},
                           {"dividing_edges_split", quads.dividing_edges_split},
                           {"notices", quads.notices}};
  report["parametrization"] = {{"energy_start", quads.parametrization_energy[0]},
                               {"energy_end", quads.parametrization_energy[1]},
                               {"iterations", quads.parametrization_iterations},
                               {"max_aspect", quad_options.max_aspect},
                               {"aspect_iterations", quads.aspect_iterations},
                               {"moved_split_nodes", quads.moved_split_nodes}};
  report["relaxation"] = {{"moves", quads.relaxation.moves},
                          {"inverted_before", quads.relaxation.inverted_before},
                          {"inverted_after", quads.relaxation.inverted_after},
                          {"min_scaled_jacobian_before", quads.relaxation.min_scaled_jacobian_before},
                          {"min_scaled_jacobian_after", quads.relaxation.min_scaled_jacobian_after},
                          {"max_landmark_shift", quads.relaxation.max_anchor_shift},
                          {"untangled", quads.relaxation.untangled}};
  Json embedding_json = {{"algorithm", cli.algorithm_name()},
                         {"cost", embedded.cost},
                         {"layout_flipped", problem.layout_flipped},
                         {"warnings", problem.warnings}};
  add_bound_keys(embedding_json, embedded);
  embedding_json["details"] = algorithm_json(settings, embedded);
  report["embedding"] = embedding_json;
  report["smoothing"] = smoothed ? smoothing_json(smoothing, *smoothed) : Json(nullptr);
  report["rendered_png"] = rendered;
  return report;
}

std::string quad_request_summary(const embed::RefinableMesh& target, const quad::QuadMeshOptions& options) {
  double area = 0, edges = 0;
  for (int f = 0; f < target.num_faces(); ++f) area += 0.5 * target.face_area_normal(f).norm();
  for (int e = 0; e < target.num_edges(); ++e) edges += target.edge_length(e);
  if (options.faces > 0) return "quad meshing for about " + std::to_string(options.faces) + " quads (--faces)";
  const bool given = options.edge_length > 0;
  const double length = given ? options.edge_length : edges / std::max(1, target.num_edges());
  std::ostringstream line;
  line << "quad meshing at edge length " << length << (given ? " (--edge-length)" : " (the target's mean)")
       << ", about " << std::llround(area / (length * length)) << " quads";
  return line.str();
}

void print_quadmesh_summary(const quad::QuadQuality& quality, const std::vector<double>& jacobians,
                            const quad::QuadMeshResult& quads, const embed::Problem& problem,
                            const std::string& out_dir, bool quiet) {
  if (!quiet)
    std::cout << "quadmesh: " << quality.quad_count << " quads, " << quality.patch_count
              << " patches, min scaled Jacobian " << quality.min_scaled_jacobian << ", " << quality.flipped_quads
              << " flipped, Hausdorff " << quality.hausdorff_relative << " of the diagonal\nwrote " << out_dir
              << "/\n";
  if (quality.flipped_quads == 0 && quality.degenerate_quads == 0) return;
  std::string first;
  int listed = 0;
  std::set<int> faces;  // of the input layout
  for (std::size_t q = 0; q < jacobians.size(); ++q) {
    if (jacobians[q] > 0) continue;
    if (listed < 5) first += (listed++ ? ", " : "") + std::to_string(q);
    faces.insert(quads.layout.patch_face[quads.mesh.quad_patch[q]]);
  }
  std::string in_faces;
  int named = 0;
  for (int f : faces) {
    if (named == 8) {
      in_faces += " and " + std::to_string(faces.size() - named) + " more";
      break;
    }
    in_faces += (named++ ? ", " : "") + std::to_string(f);
  }
  const double opposed = embed::opposed_area_fraction_as_used(problem);
  std::ostringstream cause;
  if (opposed > 0.5)
    cause << "the layout is used against the target's orientation (" << std::lround(100 * opposed)
          << "% of its face area faces against the normals" << (problem.layout_flipped ? ", after reversing it" : "")
          << "): check --flip-layout / --keep-orientation";
  else
    cause << "a corner turns against the surface: the layout's patches have reflex or needle corners there, or "
             "the quads are coarser than the surface's creases";
  std::cerr << "warning: " << quality.flipped_quads << " inverted and " << quality.degenerate_quads
            << " degenerate quads" << (first.empty() ? "" : " (first: quads " + first + " of quads.obj, 0-based)")
            << (in_faces.empty() ? "" : " in layout faces " + in_faces) << "; likely cause: " << cause.str() << '\n';
}

namespace {

Json relaxation_json(const map::VertexMapRelaxation& r) {
  return {{"sweeps", r.sweeps},
          {"newton_steps", r.newton_steps},
          {"moves", r.moves},
          {"energy_before", r.energy_before},
          {"energy_after", r.energy_after},
          {"mean_shift", r.mean_shift},
          {"max_shift", r.max_shift}};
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

Json mapped_model_json(const MappedModel& model, const std::string& algorithm) {
  Json j = {{"target", model.target_path},
            {"vertices", model.problem.target.num_vertices()},
            {"faces", model.problem.target.num_faces()},
            {"algorithm", algorithm},
            {"cost", model.embedded.cost},
            {"embed_s", model.embedded.seconds},
            {"layout_flipped", model.problem.layout_flipped}};
  if (model.smoothing)
    j["smoothing"] = {{"length_before", model.smoothing->length_before},
                      {"length_after", model.smoothing->length_after},
                      {"seconds", model.smoothing->seconds}};
  return j;
}

}  // namespace

Json crossparam_report(const map::CrossParameterization& m, const MappedModel& a, const MappedModel& b,
                       const std::string& algorithm, bool preview, bool rendered) {
  Json report = {{"version", LE_VERSION},
                 {"flipped_triangles", m.distortion_a_to_b.flipped_count + m.distortion_b_to_a.flipped_count},
                 {"a_to_b", distortion_json(m.distortion_a_to_b)},
                 {"b_to_a", distortion_json(m.distortion_b_to_a)},
                 {"optimization",
                  {{"energy_start", m.energy_start},
                   {"energy_final", m.energy_final},
                   {"rounds", m.rounds},
                   {"stopped", m.optimization_stopped},
                   {"kept", m.optimized ? "optimized" : "tutte"}}},
                 {"untangling",
                  {{"flipped_before", m.flipped_before_untangling},
                   {"moves", m.untangling_moves},
                   {"unfolding_moves", m.unfolding_moves}}},
                 {"relaxation",
                  {{"a_to_b", relaxation_json(m.relaxation_a_to_b)}, {"b_to_a", relaxation_json(m.relaxation_b_to_a)}}},
                 {"map_s", m.seconds}};
  if (!m.overlay_problem.empty()) report["overlay_problem"] = m.overlay_problem;
  report["a"] = mapped_model_json(a, algorithm);
  report["b"] = mapped_model_json(b, algorithm);
  report["preview"] = preview;
  report["rendered_png"] = rendered;
  return report;
}

}  // namespace apps
