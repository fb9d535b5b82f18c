#include "modes.hpp"

#include "io/plots.hpp"

#include "embed/greedy.hpp"
#include "embed/run.hpp"
#include "map/surface_map.hpp"
#include "quad/quad_mesh.hpp"
#include "quad/smoothing.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

namespace bench {

namespace {

long peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

}  // namespace

void run_greedy(const std::vector<Case>& cases, const std::vector<std::string>& algo_names) {
  const std::map<std::string, embed::GreedyAlgorithm> algorithms = {
      {"greedy", embed::GreedyAlgorithm::ShortestFirst},
      {"praun", embed::GreedyAlgorithm::Praun},
      {"kraevoy", embed::GreedyAlgorithm::Kraevoy},
      {"schreiner", embed::GreedyAlgorithm::Schreiner}};
  std::printf("%-36s %-10s %8s %7s %6s %12s %10s %12s %8s\n", "case", "algorithm", "layout_E", "target_V", "done",
              "cost", "time_s", "settled", "rss_MiB");
  for (const auto& c : cases) {
    const embed::Problem problem = c.load();
    for (const auto& name : algo_names) {
      embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
      const embed::GreedyResult r = embed::embed_greedy(embedding, {algorithms.at(name)});
      std::printf("%-36s %-10s %8zu %7d %6s %12.4f %10.3f %12lld %8ld\n", c.name.c_str(), name.c_str(),
                  problem.layout.n_edges(), problem.target.num_vertices(), r.complete ? "yes" : "NO", r.cost,
                  r.seconds, r.settled_nodes, peak_rss_mib());
      std::fflush(stdout);
    }
  }
}

void run_bnb(const std::vector<Case>& cases, const embed::BranchAndBoundSettings& settings) {
  std::printf("%-30s %10s %10s %10s %7s %6s %9s %9s %8s %8s %10s %8s\n", "case", "greedy", "bnb", "lower", "gap%",
              "proven", "t_best_s", "t_end_s", "nodes", "nodes/s", "settled_M", "rss_MiB");
  for (const auto& c : cases) {
    const embed::Problem problem = c.load();
    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    const embed::BranchAndBoundResult r = embed::branch_and_bound(embedding, settings);
    double best_greedy = std::numeric_limits<double>::infinity();
    for (const auto& [name, cost] : r.greedy_costs) best_greedy = std::min(best_greedy, cost);
    const double search_s = std::max(1e-9, r.seconds - r.greedy_seconds);
    std::printf("%-30s %10.4f %10.4f %10.4f %7.2f %6s %9.2f %9.2f %8lld %8.1f %10.2f %8ld\n", c.name.c_str(),
                best_greedy, r.cost, r.lower_bound, 100 * r.gap, r.proven ? "yes" : "no", r.time_to_best_s, r.seconds,
                r.nodes, r.nodes / search_s, r.settled_nodes * 1e-6, r.peak_rss_mib);
    std::fflush(stdout);
  }
}

void run_quad(const std::vector<Case>& cases, const std::string& algo_name, double time_limit_s) {
  std::printf("%-32s %-6s %8s %8s %8s %8s %8s %7s %8s %8s %6s %10s\n", "case", "smooth", "embed_s", "smooth_s",
              "quad_s", "qual_s", "quads", "patches", "min_SJ", "mean_SJ", "inv", "hausdorff");
  for (const auto& c : cases) {
    const embed::Problem problem = c.load();
    embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
    embed::EmbedSettings settings;
    settings.algorithm = *embed::parse_algorithm(algo_name);
    settings.branch_and_bound.time_limit_s = time_limit_s;
    settings.branch_and_bound.threads = 1;
    const embed::EmbedResult embedded = embed::run_embedding(embedding, settings);
    if (!embedded.complete) {
      std::printf("%-32s %s: no complete embedding\n", c.name.c_str(), algo_name.c_str());
      continue;
    }
    for (bool smooth : {true, false}) {
      embed::PathNetwork network = embed::make_path_network(embedding);
      const double smooth_s = smooth ? quad::smooth_paths(network).seconds : 0.0;
      try {
        auto t = std::chrono::steady_clock::now();
        const quad::QuadMeshResult q = quad::make_quad_mesh(network);
        const double quad_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        t = std::chrono::steady_clock::now();
        const quad::QuadQuality quality = quad::measure_quality(q.mesh, static_cast<int>(q.layout.patches.size()),
                                                                network.mesh, network.face_patch);
        const double quality_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        std::printf("%-32s %-6s %8.2f %8.2f %8.3f %8.3f %8d %7d %8.3f %8.3f %6d %10.5f\n", c.name.c_str(),
                    smooth ? "yes" : "no", embedded.seconds, smooth_s, quad_s, quality_s, quality.quad_count,
                    quality.patch_count, quality.min_scaled_jacobian, quality.mean_scaled_jacobian,
                    quality.flipped_quads + quality.degenerate_quads, quality.hausdorff_relative);
      } catch (const std::exception& e) {
        std::printf("%-32s %-6s quad mesh failed: %s\n", c.name.c_str(), smooth ? "yes" : "no", e.what());
      }
      std::fflush(stdout);
    }
  }
}

void run_map(const std::string& data, const std::string& filter, const std::string& algo_name, double time_limit_s) {
  std::printf("%-66s %8s %8s %7s %7s %9s %9s %9s %9s %9s %9s %9s\n", "pair", "embed_s", "map_s", "flip_ab", "flip_ba",
              "mean_c_ab", "max_c_ab", "mean_c_ba", "max_c_ba", "mean_area", "mean_SD", "kept");
  for (const MapPair& p : map_pairs(data)) {
    if (!filter.empty() && p.name.find(filter) == std::string::npos) continue;
    const auto missing = std::find_if(p.files.begin(), p.files.end(),
                                      [](const std::string& f) { return !std::filesystem::exists(f); });
    if (missing != p.files.end()) {
      std::printf("%-66s skipped: %s not found\n", p.name.c_str(), missing->c_str());
      continue;
    }
    std::pair<embed::Problem, embed::Problem> problems;
    try {
      problems = p.load();
    } catch (const std::exception& e) {
      std::printf("%-66s skipped: %s\n", p.name.c_str(), e.what());
      continue;
    }
    const embed::Problem &pa = problems.first, &pb = problems.second;
    // crossparam refuses such a pair: the map would be a mirror image.
    if (pa.layout_flipped != pb.layout_flipped) {
      std::printf("%-66s skipped: the layout faces along one model and against the other\n", p.name.c_str());
      continue;
    }
    embed::EmbedSettings settings;
    settings.algorithm = *embed::parse_algorithm(algo_name);
    settings.branch_and_bound.threads = 1;
    settings.branch_and_bound.time_limit_s = time_limit_s;
    const auto t0 = std::chrono::steady_clock::now();
    embed::Embedding ea(pa.layout, pa.target, pa.landmarks), eb(pb.layout, pb.target, pb.landmarks);
    if (!embed::run_embedding(ea, settings).complete || !embed::run_embedding(eb, settings).complete) {
      std::printf("%-66s %s: no complete embedding\n", p.name.c_str(), algo_name.c_str());
      continue;
    }
    embed::PathNetwork na = embed::make_path_network(ea), nb = embed::make_path_network(eb);
    quad::smooth_paths(na);
    quad::smooth_paths(nb);
    const double embed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    map::CrossParameterization m;
    try {
      map::MapSettings settings;
      settings.progress = [&](const std::string& line) { std::fprintf(stderr, "[%s] %s\n", p.name.c_str(), line.c_str()); };
      m = map::cross_parameterize(na, pa.target, nb, pb.target, settings);
    } catch (const std::exception& e) {
      std::printf("%-66s map failed: %s\n", p.name.c_str(), e.what());
      continue;
    }
    const auto &ab = m.distortion_a_to_b, &ba = m.distortion_b_to_a;
    std::printf("%-66s %8.2f %8.3f %7d %7d %9.3f %9.2f %9.3f %9.2f %9.3f %9.3f %9s\n", p.name.c_str(), embed_s,
                m.seconds, ab.flipped_count, ba.flipped_count, ab.mean_conformal_ratio, ab.max_conformal_ratio,
                ba.mean_conformal_ratio, ba.max_conformal_ratio, ab.mean_area_ratio, ab.mean_symmetric_dirichlet,
                m.optimized ? "optimized" : "tutte");
    if (p.same_vertices) {
      // B is A moved vertex for vertex, so the true image of A's vertex v is B's vertex v.
      Eigen::Vector3d lo = pb.target.position(0), hi = lo;
      for (int v = 0; v < pb.target.num_vertices(); ++v) {
        lo = lo.cwiseMin(pb.target.position(v));
        hi = hi.cwiseMax(pb.target.position(v));
      }
      double sum = 0, worst = 0;
      for (int v = 0; v < pa.target.num_vertices(); ++v) {
        const double e = (map::position(pb.target, m.a_to_b.image[v]) - pb.target.position(v)).norm();
        sum += e;
        worst = std::max(worst, e);
      }
      const double diagonal = (hi - lo).norm();
      std::printf("%-66s A -> B against the true map: mean %.2f%%, max %.2f%% of B's bounding-box diagonal\n", "",
                  100 * sum / pa.target.num_vertices() / diagonal, 100 * worst / diagonal);
    }
    std::fflush(stdout);
  }
}

void run_ablation(const std::vector<Case>& cases, embed::BranchAndBoundSettings base, const std::string& plot) {
  // As in the paper's ablation, no greedy incumbent, so that only the
  // search's own features are compared.
  base.greedy_init = false;
  std::vector<std::pair<std::string, embed::BranchAndBoundSettings>> configs = {{"full", base}};
  auto add = [&](const std::string& name, auto change) {
    embed::BranchAndBoundSettings s = base;
    change(s);
    configs.push_back({name, s});
  };
  add("no hashing", [](auto& s) { s.hashing = false; });
  add("no delaying", [](auto& s) { s.delay_nonconflicting = false; });
  add("priority conflicts-lb", [](auto& s) { s.priority = embed::SearchPriority::ConflictsTimesLowerBound; });
  add("priority lb", [](auto& s) { s.priority = embed::SearchPriority::LowerBound; });
  add("lb embedded only", [](auto& s) { s.lower_bound = embed::LowerBoundKind::EmbeddedOnly; });
  std::vector<std::vector<double>> finish(configs.size());
  std::printf("%-30s", "case (time to proof, s)");
  for (const auto& [name, s] : configs) std::printf(" %16s", name.c_str());
  std::printf("\n");
  for (const auto& c : cases) {
    const embed::Problem problem = c.load();
    std::printf("%-30s", c.name.c_str());
    for (size_t k = 0; k < configs.size(); ++k) {
      embed::Embedding embedding(problem.layout, problem.target, problem.landmarks);
      const auto r = embed::branch_and_bound(embedding, configs[k].second);
      if (r.proven) {
        finish[k].push_back(r.seconds);
        std::printf(" %16.2f", r.seconds);
      } else {
        std::printf(" %10s %4.1f%%", "-", 100 * r.gap);
      }
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  if (plot.empty()) return;
  io::StepPlot p;
  p.title = "ablation: share of cases proven within the gap";
  p.x_label = "time [s]";
  p.y_label = "cases finished [%]";
  p.x_max = base.time_limit_s;
  for (size_t k = 0; k < configs.size(); ++k) {
    std::sort(finish[k].begin(), finish[k].end());
    io::StepSeries series{configs[k].first, {{0.0, 0.0}}};
    for (size_t i = 0; i < finish[k].size(); ++i)
      series.points.push_back({finish[k][i], 100.0 * (i + 1) / cases.size()});
    p.series.push_back(series);
  }
  io::write_step_plot(plot, p);
  std::printf("plot: %s\n", plot.c_str());
}

}  // namespace bench
