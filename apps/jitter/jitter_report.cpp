#include "jitter_report.hpp"

#include "io/plots.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace jitter {

using apps::Json;

namespace {

int incomplete_runs(const JitterResult& result, size_t a) {
  int n = 0;
  for (const auto& s : result.steps) n += !s.runs[a].complete;
  return n;
}

}  // namespace

void write_jitter_csv(const std::filesystem::path& path, const JitterResult& result,
                      const std::vector<std::string>& names, size_t bnb) {
  std::ofstream csv(path);
  csv.precision(17);
  csv << "step,mean_travel,motion_bound";
  for (const auto& n : names) csv << ',' << n << "_cost";
  csv << ",bnb_lower_bound";
  for (const auto& n : names) csv << ',' << n << "_jump";
  csv << '\n';
  for (size_t k = 0; k < result.steps.size(); ++k) {
    const auto& s = result.steps[k];
    csv << k << ',' << s.mean_travel << ',' << s.motion_bound;
    for (const auto& r : s.runs) {
      csv << ',';
      if (r.complete) csv << r.cost;
    }
    csv << ',' << *s.runs[bnb].lower_bound;
    for (const auto& j : result.jumps) {
      csv << ',';
      if (k > 0 && j.jumps[k - 1]) csv << (*j.jumps[k - 1] ? 1 : 0);
    }
    csv << '\n';
  }
  if (!csv) throw std::runtime_error("cannot write jitter.csv");
}

void write_jitter_plot(const std::string& path, const JitterResult& result, const std::vector<std::string>& names,
                       const std::string& target) {
  io::LinePlot plot;
  // The target's folder and name: enough to tell runs apart, short enough for the title.
  const std::filesystem::path target_path(target);
  plot.title = "cost under landmark motion: " +
               (target_path.parent_path().filename() / target_path.filename()).string();
  plot.x_label = "mean travel distance of the landmarks";
  plot.y_label = "total path length";
  for (size_t a = 0; a < names.size(); ++a) {
    io::LineSeries series{names[a], {}};
    for (const auto& s : result.steps)
      series.points.push_back({s.mean_travel, s.runs[a].complete ? s.runs[a].cost : std::nan("")});
    plot.series.push_back(series);
  }
  io::write_line_plot(path, plot);
}

apps::Json jitter_report(const apps::EmbeddingCli& cli, const embed::ProblemOptions& problem_options,
                         const embed::Problem& problem, const JitterOptions& options, const JitterResult& result,
                         const std::vector<std::string>& names) {
  const auto& walk = options.walk;
  Json steps = Json::array();
  for (size_t k = 0; k < result.steps.size(); ++k) {
    const auto& s = result.steps[k];
    Json runs = Json::object();
    for (size_t a = 0; a < names.size(); ++a) {
      const auto& r = s.runs[a];
      const auto& j = result.jumps[a];
      Json run = {{"complete", r.complete},
                  {"cost", r.complete ? Json(r.cost) : Json(nullptr)},
                  {"seconds", r.seconds},
                  {"jump", k > 0 && j.jumps[k - 1] ? Json(*j.jumps[k - 1]) : Json(nullptr)},
                  {"threshold", k > 0 && j.thresholds[k - 1] ? Json(*j.thresholds[k - 1]) : Json(nullptr)}};
      if (r.lower_bound) {
        run["lower_bound"] = *r.lower_bound;
        run["proven"] = r.proven;
      }
      runs[names[a]] = run;
    }
    steps.push_back({{"step", k},
                     {"mean_travel", s.mean_travel},
                     {"motion_bound", s.motion_bound},
                     {"landmarks", s.landmarks},
                     {"travel", s.travel},
                     {"runs", runs}});
  }
  Json jump_counts = Json::object(), judged = Json::object(), incomplete = Json::object(), ratio = Json::object();
  for (size_t a = 0; a < names.size(); ++a) {
    jump_counts[names[a]] = result.jumps[a].jump_count;
    judged[names[a]] = result.jumps[a].judged_steps;
    ratio[names[a]] = apps::finite_or_null(result.jumps[a].max_change_ratio);
    incomplete[names[a]] = incomplete_runs(result, a);
  }
  Json report = {{"version", LE_VERSION}};
  report["inputs"] = apps::inputs_json(problem_options, problem);
  report["layout_flipped"] = problem.layout_flipped;
  report["warnings"] = problem.warnings;
  report["settings"] = {{"steps", walk.steps},
                        {"hops_per_step", walk.step_length > 0 ? Json(nullptr) : Json(walk.hops_per_step)},
                        {"step_length", walk.step_length > 0 ? Json(walk.step_length) : Json(nullptr)},
                        {"seed", walk.seed},
                        {"orientation", cli.orientation_name()},
                        {"fit_layout", cli.fit_layout()},
                        {"snap", cli.snap_name()},
                        {"algorithms", names},
                        {"branch_and_bound", apps::bnb_settings_json(options.settings.branch_and_bound)}};
  report["jump_criterion"] = {
      {"definition", "jump at step k when |cost_k - cost_(k-1)| > motion_bound_k + relative_slack * "
                     "max(cost_(k-1), cost_k); motion_bound_k = sum over landmarks l of deg(l) * d_l, deg(l) "
                     "the layout valence and d_l the edge length walked by l in step k; steps where either "
                     "embedding is incomplete are not judged"},
      {"relative_slack", options.criterion.relative_slack}};
  report["steps"] = steps;
  report["jump_counts"] = jump_counts;
  report["judged_steps"] = judged;
  report["max_change_ratio"] = ratio;
  report["incomplete_runs"] = incomplete;
  return report;
}

void print_jitter_table(const JitterResult& result, const std::vector<std::string>& names) {
  std::printf("%-10s %6s %7s %11s %10s %10s %10s\n", "method", "jumps", "judged", "incomplete", "max_ratio", "cost_0",
              "cost_K");
  for (size_t a = 0; a < names.size(); ++a) {
    auto cost = [&](const JitterStep& s) {
      return s.runs[a].complete ? s.runs[a].cost : std::nan("");
    };
    std::printf("%-10s %6d %7d %11d %10.3f %10.4f %10.4f\n", names[a].c_str(), result.jumps[a].jump_count,
                result.jumps[a].judged_steps, incomplete_runs(result, a), result.jumps[a].max_change_ratio,
                cost(result.steps.front()), cost(result.steps.back()));
  }
}

}  // namespace jitter
