#pragma once
// Shape collections (paper Sec. 5.2): one template layout embedded into
// every model of a collection, each model in its own `embed` process, so a
// crash or a hang in one loses nothing else, and a run can resume.
//
// Directory of a run (--out):
//   models/NAME/      the embed outputs of model NAME (report.json, paths.vtp, ...)
//   logs/NAME.log     its stdout and stderr
//   status/NAME.json  written once the model's job has ended; its presence is
//                     what "finished" means (outputs without it never count)
//   summary.csv, summary.json, summary.png
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace collection {

struct CollectionModel {
  std::string name;            ///< file stem, unique in the collection
  std::string mesh_path;
  std::string landmarks_path;  ///< empty when no landmark file was found
};

/// Every mesh file (.obj .off .ply .stl) in `models_dir`, sorted by name,
/// with the file in `landmarks_dir` that has the same stem (any extension).
/// @throw InputError for a missing directory, an empty collection, two
///        models or two landmark files with one stem
std::vector<CollectionModel> find_collection(const std::string& models_dir, const std::string& landmarks_dir);

/// How a model's job ended.
enum class JobOutcome {
  Ok,           ///< complete embedding (embed exit 0)
  NoEmbedding,  ///< embed ran but found no complete embedding (exit 3)
  Failed,       ///< refused: bad input, missing landmarks, usage (exit 1, 2)
  Error,        ///< internal error (exit 4, other codes)
  Crashed,      ///< killed by a signal
  Timeout,      ///< stopped (SIGTERM, its best embedding written) or killed after the hard time limit
};
std::string to_string(JobOutcome outcome);
std::optional<JobOutcome> parse_job_outcome(const std::string& name);

struct JobStatus {
  JobOutcome outcome = JobOutcome::Error;
  int exit_code = -1;   ///< -1 when killed
  std::string reason;   ///< first error line of the log, or why it was not run
  double wall_s = 0;
  /// Fingerprint of the template, landmark file and model the job ran on;
  /// a status whose inputs changed since does not count as finished.
  std::string inputs;
};

struct CollectionSettings {
  std::string layout_path;
  std::string out_dir;
  std::string embed_exe;  ///< the `embed` program
  double time_limit_s = 300;  ///< per model, passed to embed --time-limit
  double gap = 0.01;
  int jobs = 1;              ///< models at once
  int threads_per_job = 1;   ///< embed --threads
  bool retry_failed = false;  ///< rerun models whose status is not Ok
  /// Stop a job (SIGTERM) after this many seconds; <= 0: 1.5 * time_limit_s + 60.
  double kill_after_s = 0;
  /// Kill it (SIGKILL) if it has not ended this long after the SIGTERM.
  double kill_grace_s = 10;
  /// Only these models (by name); empty = all.
  std::vector<std::string> only;
  /// Called from the calling thread after each job.
  std::function<void(const CollectionModel&, const JobStatus&, int done, int total)> on_finished;
  /// Called about every `progress_interval_s` per running model with the
  /// last line of its log (embed's progress: bounds, gap, queue), if new.
  std::function<void(const CollectionModel&, const std::string& line)> on_progress;
  double progress_interval_s = 10;
};

/// Runs the unfinished models' jobs (at most `jobs` processes at once). A
/// model is finished when its status exists and was made from the same
/// template, landmark file and model file (changed settings such as the
/// time limit do not count: use a new out_dir or retry_failed). Each job's
/// process dies with this one (so a killed run leaves no strays, and its
/// model counts as unfinished); a job past kill_after_s is killed with its
/// process group. Returns how many jobs ran.
int run_collection(const std::vector<CollectionModel>& models, const CollectionSettings& settings);

/// The status of a finished model, or nullopt.
std::optional<JobStatus> read_job_status(const std::string& out_dir, const std::string& name);

/// One summary row per model: status and the embed report's figures.
struct SummaryRow {
  std::string name;
  std::string status;  ///< to_string(JobOutcome), or "pending" when not finished
  std::string reason;
  double wall_s = 0;
  /// NaN where not available.
  double praun = NAN, kraevoy = NAN, schreiner = NAN, shortest_first = NAN;
  double bnb_cost = NAN, lower_bound = NAN, gap = NAN, time_to_best_s = NAN;
  bool proven = false;
  long long nodes = 0;
  int landmarks = 0;
};

/// The collection's figures as the paper reports them (Sec. 5.2).
struct CollectionAggregate {
  int models = 0;
  int ok = 0;                   ///< complete embeddings
  int proven_1_percent = 0;     ///< final gap <= 1%
  int proven_5_percent = 0;     ///< final gap <= 5%
  int best_within_10_s = 0;     ///< final solution found within 10 s
  int bnb_better = 0;           ///< B&B shorter than every greedy order (by more than 1e-9 relative)
  double mean_improvement = 0;  ///< over those: (best greedy - B&B) / best greedy
  double max_improvement = 0;
};
CollectionAggregate aggregate(const std::vector<SummaryRow>& rows);

/// Models without a current status (none, or made from other inputs) are "pending".
std::vector<SummaryRow> gather_summary(const std::vector<CollectionModel>& models, const std::string& out_dir,
                                       const std::string& layout_path);

/// summary.csv, summary.json (rows and aggregate()) and summary.png (the
/// paper's Fig. 10: per model every algorithm's cost and the proven lower
/// bound), atomically.
void write_summary(const std::vector<SummaryRow>& rows, const std::string& out_dir, const std::string& title);

}  // namespace collection
