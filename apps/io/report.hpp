#pragma once
// The apps' report.json files: the sections every app shares (inputs,
// branch-and-bound settings and figures, smoothing) and each app's whole
// report, built from its results so that a main only runs the stages.
#include "io/atomic_output.hpp"
#include "io/embedding_cli.hpp"

#include "embed/embedding.hpp"
#include "embed/path_network.hpp"
#include "embed/problem.hpp"
#include "embed/run.hpp"
#include "map/surface_map.hpp"
#include "quad/quad_mesh.hpp"
#include "quad/smoothing.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace apps {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t);

Json finite_or_null(double x);
Json topology_json(const embed::SurfaceTopology& t);
Json bnb_settings_json(const embed::BranchAndBoundSettings& s);
/// The algorithm's own report section.
Json algorithm_json(const embed::EmbedSettings& settings, const embed::EmbedResult& r);
/// Branch-and-bound: every change of the global bounds (empty for greedy).
Json bound_events_json(const embed::EmbedResult& r);
/// Top-level report keys of branch-and-bound: cost bounds and search figures.
void add_bound_keys(Json& report, const embed::EmbedResult& r);
Json smoothing_json(const quad::SmoothingOptions& options, const quad::SmoothingResult& r);
/// Input files and the topology of both meshes.
Json inputs_json(const embed::ProblemOptions& options, const embed::Problem& problem);

/// Writes `report` indented. @throw std::runtime_error naming the file.
void write_json(const std::filesystem::path& path, const Json& report);

/// bounds.csv and bounds.png of a branch-and-bound run.
void write_bounds(const io::AtomicOutputDir& out, const embed::EmbedResult& outcome, const std::string& title);

/// `embed`'s report, all but the timings.
Json embed_report(const EmbeddingCli& cli, const embed::ProblemOptions& options, const embed::Problem& problem,
                  const embed::EmbedSettings& settings, const embed::Embedding& embedding,
                  const embed::EmbedResult& outcome, const embed::PathNetwork& network,
                  const std::vector<std::string>& patch_problems, const quad::SmoothingOptions& smoothing,
                  const std::optional<quad::SmoothingResult>& smoothed);

/// `quadmesh`'s report, all but the timings.
Json quadmesh_report(const EmbeddingCli& cli, const embed::ProblemOptions& options, const embed::Problem& problem,
                     const embed::EmbedSettings& settings, const embed::EmbedResult& embedded,
                     const quad::QuadMeshOptions& quad_options, const quad::QuadMeshResult& quads,
                     const quad::QuadQuality& quality, const quad::SmoothingOptions& smoothing,
                     const std::optional<quad::SmoothingResult>& smoothed, bool rendered);

/// What quad meshing was asked for and about how many quads it makes
/// (the target's area over the squared edge length), said before it starts.
std::string quad_request_summary(const embed::RefinableMesh& target, const quad::QuadMeshOptions& options);

/// `quadmesh`'s last lines: the quality figures (unless `quiet`) and a
/// warning for inverted or degenerate quads naming the first few, the
/// input layout's faces they lie in and the likely cause (a layout used
/// against the target's orientation, else the patches' corners).
void print_quadmesh_summary(const quad::QuadQuality& quality, const std::vector<double>& jacobians,
                            const quad::QuadMeshResult& quads, const embed::Problem& problem,
                            const std::string& out_dir, bool quiet);

/// One of `crossparam`'s two models: its problem, embedding and path network.
struct MappedModel {
  std::string target_path;
  embed::Problem problem;
  std::unique_ptr<embed::Embedding> embedding;
  embed::EmbedResult embedded;
  embed::PathNetwork network;
  std::optional<quad::SmoothingResult> smoothing;
};

/// `crossparam`'s report, all but the total time.
Json crossparam_report(const map::CrossParameterization& m, const MappedModel& a, const MappedModel& b,
                       const std::string& algorithm, bool preview, bool rendered);

}  // namespace apps
