// embed-collection: one template layout into every model of a collection,
// one `embed` process per model, resumable, with a summary (paper Sec. 5.2).
// Thin by design: parse, call the collection runner, report.
#include "io/embedding_cli.hpp"
#include "io/report_errors.hpp"

#include "embed/errors.hpp"
#include "collection/collection.hpp"
#include "embed/mesh_validation.hpp"
#include "embed/polygon_soup.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <thread>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kNotAllOk = 3, kInternal = 4 };

const char* kDescription = R"(Embed one template layout into every model of a collection.

Each mesh in --models-dir (.obj .off .ply .stl) is embedded by its own `embed`
process (branch-and-bound, greedy incumbents from all four orders) with the
landmark file of the same stem from --landmarks-dir; layout vertex i sits on
the model vertex given by line i. A crash, a refusal or a hang in one model
loses nothing else: past 1.5 x --time-limit + 60 s a job gets SIGTERM (embed
then writes its best embedding so far), and SIGKILL 10 s later.

Resumable: a model counts as finished once its status file is written (after
its process ended); a rerun skips finished models (--retry-failed reruns the
ones that did not end "ok") and discards the partial outputs of unfinished ones.

Outputs in --out DIR:
  models/NAME/       embed's outputs per model (report.json, paths.vtp, ...)
  logs/NAME.log      its messages, with a progress line every 5 s (bounds, gap, states);
                     while models run, their latest line is shown every 10 s
  status/NAME.json   status: ok, no_embedding, failed, error, crashed, timeout; reason
  summary.csv, summary.json   per model: greedy costs, B&B cost, lower bound,
                     gap, proven, time to best, status and reason
  summary.png        per model each method's cost and the proven lower bound
                     (the paper's Fig. 10)

--only NAME runs one model and writes no summary (exit 0 once the model has a
status, whatever it is); --gather only writes the summary; --list prints the
models. Together they let a workflow engine schedule the models (see
apps/collection/Snakefile).

Exit codes: 0 all models ok, 1 usage error, 2 invalid input (template,
directories), 3 some models did not end ok (see the summary), 4 internal error.

Example:
  embed-collection --layout template.obj --landmarks-dir lm/ --models-dir meshes/ --jobs 2 --out runs/c1
)";

std::string embed_program() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("embed") : (self.parent_path() / "embed").string();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "embed-collection"};
  collection::CollectionSettings settings;
  std::string landmarks_dir, models_dir;
  bool gather_only = false, list_only = false, quiet = false;
  int threads = 0;
  app.add_option("--layout", settings.layout_path, "template layout (polygon mesh, vertex i = landmark i)")
      ->required();
  app.add_option("--landmarks-dir", landmarks_dir, "landmark files, one per model, named like the model")
      ->required();
  app.add_option("--models-dir", models_dir, "the models")->required();
  app.add_option("--out", settings.out_dir, "output directory (resumed if it holds an earlier run)")->required();
  app.add_option("--time-limit", settings.time_limit_s, "branch-and-bound time limit per model, seconds")
      ->check(apps::positive_seconds())
      ->default_val(300);
  app.add_option("--gap", settings.gap, "relative optimality gap")->check(CLI::Range(0.0, 1.0))->default_val(0.01);
  app.add_option("--jobs", settings.jobs, "models at once")->check(CLI::Range(1, 256))->default_val(1);
  app.add_option("--threads", threads, "threads per model, 0 = cores / jobs")->check(CLI::Range(0, 256))->default_val(0);
  app.add_flag("--retry-failed", settings.retry_failed, "rerun finished models whose status is not ok");
  app.add_option("--only", settings.only, "run only these models (by name); no summary");
  auto* gather = app.add_flag("--gather", gather_only, "run nothing; write the summary of what has finished");
  gather->excludes(app.get_option("--only"));
  app.add_flag("--list", list_only, "print the collection (name, mesh, landmark file; tab-separated) and exit")
      ->excludes(gather);
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  if (const auto exit_code = apps::parse_command_line(app, argc, argv)) return *exit_code;
  std::sort(settings.only.begin(), settings.only.end());
  settings.only.erase(std::unique(settings.only.begin(), settings.only.end()), settings.only.end());
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  settings.threads_per_job = threads > 0 ? threads : std::max(1, cores / settings.jobs);
  settings.embed_exe = embed_program();
  if (::access(settings.embed_exe.c_str(), X_OK) != 0) {
    std::cerr << "internal error: the embed program is not beside embed-collection (" << settings.embed_exe << ")\n";
    return kInternal;
  }
  return apps::report_errors([&]() -> int {
    // A bad template would fail every model the same way: refuse it once.
    embed::validate_layout(embed::read_polygon_soup(settings.layout_path));
    const auto models = collection::find_collection(models_dir, landmarks_dir);
    for (const auto& name : settings.only)
      if (std::none_of(models.begin(), models.end(), [&](const auto& m) { return m.name == name; }))
        throw embed::InputError(models_dir + ": no model named '" + name + "'");
    if (list_only) {
      for (const auto& m : models) std::cout << m.name << '\t' << m.mesh_path << '\t' << m.landmarks_path << '\n';
      return kOk;
    }
    try {
      std::filesystem::create_directories(settings.out_dir);
      if (!std::filesystem::is_directory(settings.out_dir)) throw std::runtime_error("not a directory");
    } catch (const std::exception& e) {
      std::cerr << "error: cannot write to --out '" << settings.out_dir << "': " << e.what() << '\n';
      return kUsage;
    }
    if (!gather_only) {
      if (!quiet)
        settings.on_finished = [](const collection::CollectionModel& m, const collection::JobStatus& s, int done,
                                  int total) {
          std::cerr << '[' << done << '/' << total << "] " << m.name << ": " << collection::to_string(s.outcome)
                    << (s.reason.empty() ? "" : " (" + s.reason + ")") << ", " << s.wall_s << " s\n";
        };
      if (!quiet)
        settings.on_progress = [](const collection::CollectionModel& m, const std::string& line) {
          std::cerr << "  " << m.name << ": " << line << '\n';
        };
      const int ran = collection::run_collection(models, settings);
      if (!quiet) std::cerr << ran << " models run, " << (settings.only.empty() ? models.size() : settings.only.size()) - ran
                            << " already finished\n";
    }
    if (!settings.only.empty()) return kOk;  // each model has its status; the summary tells how it went
    const auto rows = collection::gather_summary(models, settings.out_dir, settings.layout_path);
    // Name the collection by its folder: "spots/models" says more than "models".
    auto models_path = std::filesystem::absolute(models_dir).lexically_normal();
    if (!models_path.has_filename()) models_path = models_path.parent_path();
    const std::string collection = (models_path.parent_path().filename() / models_path.filename()).string();
    collection::write_summary(rows, settings.out_dir,
                             std::filesystem::path(settings.layout_path).filename().string() + " into the " +
                                 std::to_string(models.size()) + " models of " + collection);
    const auto a = collection::aggregate(rows);
    if (!quiet) {
      auto percent = [&](int n) { return std::to_string(rows.empty() ? 0 : (100 * n + a.models / 2) / a.models) + "%"; };
      std::cout << a.ok << " of " << a.models << " models embedded; proven within 1%: " << percent(a.proven_1_percent)
                << ", within 5%: " << percent(a.proven_5_percent)
                << "; best found within 10 s: " << percent(a.best_within_10_s) << "; branch-and-bound shorter than "
                << "every greedy order on " << a.bnb_better << " (mean " << 100 * a.mean_improvement << "%, max "
                << 100 * a.max_improvement << "%)\nwrote " << settings.out_dir
                << "/summary.csv, summary.json, summary.png\n";
    }
    return a.ok == a.models ? kOk : kNotAllOk;
  });
}
