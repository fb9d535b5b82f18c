// Shape collections: one embed process per model (see collection/collection.hpp).
#include "collection/collection.hpp"

#include "embed/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/plots.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace collection {

namespace fs = std::filesystem;
using embed::InputError;
using io::AtomicOutputDir;
using io::ColumnPlot;
using io::ColumnSeries;
using io::write_column_plot;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

const std::pair<JobOutcome, const char*> kOutcomeNames[] = {
    {JobOutcome::Ok, "ok"},         {JobOutcome::NoEmbedding, "no_embedding"}, {JobOutcome::Failed, "failed"},
    {JobOutcome::Error, "error"},   {JobOutcome::Crashed, "crashed"},          {JobOutcome::Timeout, "timeout"},
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::vector<fs::path> regular_files(const std::string& dir, const std::string& role) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": " + role + " directory not found");
  std::vector<fs::path> files;
  try {
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') files.push_back(entry.path());
  } catch (const fs::filesystem_error& e) {
    throw InputError(dir + ": cannot read the " + role + " directory (" + e.code().message() + ")");
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool is_mesh_file(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

/// FNV-1a over a file's bytes (empty path: nothing).
std::uint64_t hash_file(const std::string& path, std::uint64_t h = 14695981039346656037ull) {
  if (path.empty()) return h;
  std::ifstream in(path, std::ios::binary);
  char buffer[1 << 16];
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buffer[i]);
      h *= 1099511628211ull;
    }
  }
  return h;
}

/// What a model's result depends on: the template's and the landmark file's
/// contents and the model file (path, size, modification time: hashing
/// every mesh on every rerun would cost more than it protects).
std::string inputs_fingerprint(const std::string& layout_path, const CollectionModel& model) {
  std::uint64_t h = hash_file(model.landmarks_path, hash_file(layout_path));
  std::error_code ec;
  const auto size = fs::file_size(model.mesh_path, ec);
  const auto time = fs::last_write_time(model.mesh_path, ec).time_since_epoch().count();
  std::ostringstream s;
  s << std::hex << h << '-' << std::dec << size << '-' << time << '-' << model.mesh_path;
  return s.str();
}

fs::path status_file(const std::string& out_dir, const std::string& name) {
  return fs::path(out_dir) / "status" / (name + ".json");
}

/// The first line of the log that reports an error, without its prefix.
std::string first_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    for (const std::string prefix : {"error: ", "internal error: "})
      if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  }
  return {};
}

/// The log's last non-empty line (embed's latest progress line while it runs).
std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

void write_job_status(const std::string& out_dir, const std::string& name, const JobStatus& status) {
  Json j = {{"name", name},
            {"status", to_string(status.outcome)},
            {"exit_code", status.exit_code},
            {"reason", status.reason},
            {"wall_s", status.wall_s},
            {"inputs", status.inputs}};
  AtomicOutputDir staged(fs::path(out_dir) / "status");
  {
    std::ofstream out(staged.file(name + ".json"));
    out << j.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write the status of " + name);
  }
  staged.commit();
}

/// Outputs a killed run may have left: the model's directory and embed's
/// staging directories beside it.
void remove_partial_outputs(const std::string& out_dir, const std::string& name) {
  const fs::path models = fs::path(out_dir) / "models";
  std::error_code ec;
  fs::remove_all(models / name, ec);
  if (!fs::is_directory(models, ec)) return;
  const std::string staging_prefix = "." + name + ".tmp-";
  for (const auto& entry : fs::directory_iterator(models, ec))
    if (entry.path().filename().string().rfind(staging_prefix, 0) == 0) fs::remove_all(entry.path(), ec);
}

struct RunningJob {
  pid_t pid;
  std::size_t model;
  Clock::time_point start;
  std::string inputs;  ///< fingerprint when it started
  bool killed = false;       ///< sent SIGTERM at the hard limit
  Clock::time_point killed_at;
  bool hard_killed = false;  ///< sent SIGKILL, the grace after SIGTERM over
  std::string last_progress;  ///< the log line last passed to on_progress
};

/// Starts `argv` with stdout and stderr into `log`; the child dies with us.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw std::runtime_error("cannot write " + log.string());
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    ::setpgid(0, 0);  // so a timeout kills the job's own children too
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(log_fd);
  if (pid < 0) throw std::runtime_error("cannot start " + argv[0]);
  return pid;
}

JobStatus status_from_wait(int wait_status, bool killed_for_time, double wall_s, const fs::path& log) {
  JobStatus s;
  s.wall_s = wall_s;
  // The job may have ended on its own just before the signal.
  if (killed_for_time && WIFSIGNALED(wait_status) &&
      (WTERMSIG(wait_status) == SIGKILL || WTERMSIG(wait_status) == SIGTERM)) {
    s.outcome = JobOutcome::Timeout;
    s.reason = "killed after " + std::to_string(static_cast<long>(wall_s)) + " s (hard limit)";
    return s;
  }
  if (killed_for_time && WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 128 + SIGTERM) {
    s.outcome = JobOutcome::Timeout;
    s.exit_code = WEXITSTATUS(wait_status);
    s.reason = "stopped after " + std::to_string(static_cast<long>(wall_s)) +
               " s (hard limit); its best embedding is in its report";
    return s;
  }
  if (WIFSIGNALED(wait_status)) {
    s.outcome = JobOutcome::Crashed;
    s.reason = std::string("killed by signal ") + strsignal(WTERMSIG(wait_status));
    return s;
  }
  s.exit_code = WEXITSTATUS(wait_status);
  s.reason = first_error_line(log);
  switch (s.exit_code) {
    case 0: s.outcome = JobOutcome::Ok; s.reason.clear(); break;
    case 3: s.outcome = JobOutcome::NoEmbedding; break;
    case 1:
    case 2: s.outcome = JobOutcome::Failed; break;
    case 127: s.outcome = JobOutcome::Error; s.reason = "cannot run the embed program"; break;
    default: s.outcome = JobOutcome::Error; break;
  }
  return s;
}

double number_or_nan(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::string csv_number(double x) {
  if (!std::isfinite(x)) return "";
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

std::string csv_text(const std::string& s) {
  std::string quoted = "\"";
  for (char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

Json json_number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

std::string to_string(JobOutcome outcome) {
  for (const auto& [o, name] : kOutcomeNames)
    if (o == outcome) return name;
  return "?";
}

std::optional<JobOutcome> parse_job_outcome(const std::string& name) {
  for (const auto& [o, n] : kOutcomeNames)
    if (name == n) return o;
  return std::nullopt;
}

std::vector<CollectionModel> find_collection(const std::string& models_dir, const std::string& landmarks_dir) {
  const std::vector<fs::path> model_files = regular_files(models_dir, "models");
  std::error_code ec;
  // One directory for both: its meshes are the models, not landmark files.
  const bool shared_dir = fs::equivalent(models_dir, landmarks_dir, ec);
  std::map<std::string, std::string> landmarks;
  for (const auto& f : regular_files(landmarks_dir, "landmarks")) {
    if (shared_dir && is_mesh_file(f)) continue;
    const std::string stem = f.stem().string();
    if (landmarks.count(stem))
      throw InputError(landmarks_dir + ": two landmark files for model '" + stem + "': " +
                       fs::path(landmarks[stem]).filename().string() + " and " + f.filename().string());
    landmarks[stem] = f.string();
  }
  std::vector<CollectionModel> models;
  std::map<std::string, std::string> file_of;
  for (const auto& f : model_files) {
    if (!is_mesh_file(f)) continue;
    const std::string stem = f.stem().string();
    if (file_of.count(stem))
      throw InputError(models_dir + ": two models named '" + stem + "' (" + file_of[stem] + ", " +
                       f.filename().string() + ")");
    file_of[stem] = f.filename().string();
    models.push_back({stem, f.string(), landmarks.count(stem) ? landmarks[stem] : std::string()});
  }
  if (models.empty()) throw InputError(models_dir + ": no mesh files (.obj .off .ply .stl)");
  return models;
}

std::optional<JobStatus> read_job_status(const std::string& out_dir, const std::string& name) {
  std::ifstream in(status_file(out_dir, name));
  if (!in) return std::nullopt;
  try {
    const Json j = Json::parse(in);
    const auto outcome = parse_job_outcome(j.at("status").get<std::string>());
    if (!outcome) return std::nullopt;
    JobStatus s;
    s.outcome = *outcome;
    s.exit_code = j.at("exit_code").get<int>();
    s.reason = j.at("reason").get<std::string>();
    s.wall_s = j.at("wall_s").get<double>();
    s.inputs = j.value("inputs", std::string());
    return s;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: not finished, so it runs again
  }
}

bool is_finished(const CollectionModel& model, const CollectionSettings& settings) {
  const auto status = read_job_status(settings.out_dir, model.name);
  return status && status->inputs == inputs_fingerprint(settings.layout_path, model) &&
         !(settings.retry_failed && status->outcome != JobOutcome::Ok);
}

int run_collection(const std::vector<CollectionModel>& models, const CollectionSettings& settings) {
  // Inherited "ignore" (daemons, some schedulers) would make waitpid fail
  // with ECHILD and the jobs' ends go unseen; the caller's setting comes back after.
  struct DefaultSigchld {
    struct sigaction saved {};
    DefaultSigchld() {
      struct sigaction dfl {};
      dfl.sa_handler = SIG_DFL;
      sigemptyset(&dfl.sa_mask);
      ::sigaction(SIGCHLD, &dfl, &saved);
    }
    ~DefaultSigchld() { ::sigaction(SIGCHLD, &saved, nullptr); }
  } default_sigchld;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (!settings.only.empty() &&
        std::find(settings.only.begin(), settings.only.end(), models[i].name) == settings.only.end())
      continue;
    if (!is_finished(models[i], settings)) todo.push_back(i);
  }
  fs::create_directories(fs::path(settings.out_dir) / "logs");
  fs::create_directories(fs::path(settings.out_dir) / "models");
  fs::create_directories(fs::path(settings.out_dir) / "status");
  const double hard_limit_s =
      settings.kill_after_s > 0 ? settings.kill_after_s : 1.5 * settings.time_limit_s + 60;
  int done = 0;
  const int total = static_cast<int>(todo.size());
  // `inputs` is taken when the job starts: a file edited while it runs makes the result stale.
  auto finish = [&](std::size_t model, JobStatus status, const std::string& inputs) {
    status.inputs = inputs;
    write_job_status(settings.out_dir, models[model].name, status);
    ++done;
    if (settings.on_finished) settings.on_finished(models[model], status, done, total);
  };

  std::vector<RunningJob> running;
  std::size_t next = 0;
  auto last_progress = Clock::now();
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < std::max(1, settings.jobs)) {
      const std::size_t m = todo[next++];
      const CollectionModel& model = models[m];
      // An old status (a retried or changed model) must not outlive its outputs.
      fs::remove(status_file(settings.out_dir, model.name));
      remove_partial_outputs(settings.out_dir, model.name);
      const std::string inputs = inputs_fingerprint(settings.layout_path, model);
      if (model.landmarks_path.empty()) {
        JobStatus s;
        s.outcome = JobOutcome::Failed;
        s.reason = "no landmark file named " + model.name + ".* in the landmarks directory";
        finish(m, s, inputs);
        continue;
      }
      std::ostringstream time_limit, gap;
      time_limit.precision(17);
      gap.precision(17);
      time_limit << settings.time_limit_s;
      gap << settings.gap;
      const std::vector<std::string> argv = {
          settings.embed_exe, "--layout", settings.layout_path, "--landmarks", model.landmarks_path, model.mesh_path,
          "--out", (fs::path(settings.out_dir) / "models" / model.name).string(), "--time-limit", time_limit.str(),
          "--gap", gap.str(), "--threads", std::to_string(settings.threads_per_job)};
      running.push_back(
          {spawn(argv, fs::path(settings.out_dir) / "logs" / (model.name + ".log")), m, Clock::now(), inputs, false, {}, false, {}});
    }
    // Poll: children end on their own, or are killed past the hard limit.
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int wait_status = 0;
      const pid_t r = ::waitpid(it->pid, &wait_status, WNOHANG);
      const double wall = std::chrono::duration<double>(Clock::now() - it->start).count();
      if (r < 0 && errno != EINTR) {
        JobStatus lost;
        lost.reason = std::string("lost track of the job: ") + std::strerror(errno);
        lost.wall_s = wall;
        ::kill(-it->pid, SIGKILL);
        finish(it->model, lost, it->inputs);
        it = running.erase(it);
        reaped = true;
        continue;
      }
      if (r == it->pid) {
        const auto log = fs::path(settings.out_dir) / "logs" / (models[it->model].name + ".log");
        finish(it->model, status_from_wait(wait_status, it->killed, wall, log), it->inputs);
        it = running.erase(it);
        reaped = true;
        continue;
      }
      // SIGTERM first: embed then ends its search and writes its best
      // embedding; SIGKILL if it has not ended after the grace.
      if (!it->killed && wall > hard_limit_s) {
        ::kill(-it->pid, SIGTERM);  // the job's process group
        ::kill(it->pid, SIGTERM);   // in case it died before setpgid
        it->killed = true;
        it->killed_at = Clock::now();
      } else if (it->killed && !it->hard_killed &&
                 std::chrono::duration<double>(Clock::now() - it->killed_at).count() > settings.kill_grace_s) {
        ::kill(-it->pid, SIGKILL);
        ::kill(it->pid, SIGKILL);
        it->hard_killed = true;
      }
      ++it;
    }
    if (settings.on_progress && std::chrono::duration<double>(Clock::now() - last_progress).count() >=
                                    settings.progress_interval_s) {
      last_progress = Clock::now();
      for (RunningJob& job : running) {
        const std::string line = last_line(fs::path(settings.out_dir) / "logs" / (models[job.model].name + ".log"));
        if (!line.empty() && line != job.last_progress) settings.on_progress(models[job.model], line);
        job.last_progress = line;
      }
    }
    if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return total;
}

std::vector<SummaryRow> gather_summary(const std::vector<CollectionModel>& models, const std::string& out_dir,
                                       const std::string& layout_path) {
  std::vector<SummaryRow> rows;
  for (const auto& model : models) {
    SummaryRow row;
    row.name = model.name;
    const auto status = read_job_status(out_dir, model.name);
    if (!status || status->inputs != inputs_fingerprint(layout_path, model)) {
      row.status = "pending";
      rows.push_back(row);
      continue;
    }
    row.status = to_string(status->outcome);
    row.reason = status->reason;
    row.wall_s = status->wall_s;
    std::ifstream in(fs::path(out_dir) / "models" / model.name / "report.json");
    if (in && (status->outcome == JobOutcome::Ok || status->outcome == JobOutcome::NoEmbedding ||
               (status->outcome == JobOutcome::Timeout && status->exit_code == 128 + SIGTERM))) {
      try {
        const Json report = Json::parse(in);
        if (report.value("complete", false)) row.bnb_cost = number_or_nan(report, "cost");
        row.lower_bound = number_or_nan(report, "lower_bound");
        row.gap = number_or_nan(report, "gap");
        row.proven = report.value("proven", false);
        row.time_to_best_s = number_or_nan(report, "time_to_best_s");
        row.nodes = report.value("nodes", 0LL);
        row.landmarks = static_cast<int>(report.value("landmarks", Json::array()).size());
        const Json greedy = report.value("branch_and_bound", Json::object()).value("greedy_costs", Json::object());
        row.praun = number_or_nan(greedy, "praun");
        row.kraevoy = number_or_nan(greedy, "kraevoy");
        row.schreiner = number_or_nan(greedy, "schreiner");
        row.shortest_first = number_or_nan(greedy, "greedy");
      } catch (const std::exception& e) {
        row.status = "error";
        row.reason = std::string("unreadable report.json: ") + e.what();
      }
    }
    rows.push_back(row);
  }
  return rows;
}

CollectionAggregate aggregate(const std::vector<SummaryRow>& rows) {
  CollectionAggregate a;
  a.models = static_cast<int>(rows.size());
  for (const auto& r : rows) {
    if (r.status != "ok" || !std::isfinite(r.bnb_cost)) continue;
    ++a.ok;
    a.proven_1_percent += r.gap <= 0.01;
    a.proven_5_percent += r.gap <= 0.05;
    a.best_within_10_s += r.time_to_best_s <= 10;
    double best_greedy = INFINITY;
    for (double g : {r.praun, r.kraevoy, r.schreiner, r.shortest_first})
      if (std::isfinite(g)) best_greedy = std::min(best_greedy, g);
    if (!std::isfinite(best_greedy)) continue;
    const double improvement = (best_greedy - r.bnb_cost) / best_greedy;
    if (improvement <= 1e-9) continue;
    ++a.bnb_better;
    a.mean_improvement += improvement;
    a.max_improvement = std::max(a.max_improvement, improvement);
  }
  if (a.bnb_better > 0) a.mean_improvement /= a.bnb_better;
  return a;
}

void write_summary(const std::vector<SummaryRow>& rows, const std::string& out_dir, const std::string& title) {
  AtomicOutputDir staged(out_dir);
  {
    std::ofstream csv(staged.file("summary.csv"));
    csv << "model,status,reason,landmarks,praun,kraevoy,schreiner,shortest_first,bnb,lower_bound,gap,proven,"
           "time_to_best_s,nodes,wall_s\n";
    for (const auto& r : rows)
      csv << csv_text(r.name) << ',' << r.status << ',' << csv_text(r.reason) << ',' << r.landmarks << ','
          << csv_number(r.praun) << ',' << csv_number(r.kraevoy) << ',' << csv_number(r.schreiner) << ','
          << csv_number(r.shortest_first) << ',' << csv_number(r.bnb_cost) << ',' << csv_number(r.lower_bound)
          << ',' << csv_number(r.gap) << ',' << (r.proven ? "yes" : "no") << ',' << csv_number(r.time_to_best_s)
          << ',' << r.nodes << ',' << csv_number(r.wall_s) << '\n';
    if (!csv) throw std::runtime_error("cannot write summary.csv");
  }
  Json models = Json::array();
  std::map<std::string, int> counts;
  for (const auto& r : rows) {
    ++counts[r.status];
    models.push_back({{"model", r.name},
                      {"status", r.status},
                      {"reason", r.reason},
                      {"landmarks", r.landmarks},
                      {"greedy_costs",
                       {{"praun", json_number(r.praun)},
                        {"kraevoy", json_number(r.kraevoy)},
                        {"schreiner", json_number(r.schreiner)},
                        {"shortest_first", json_number(r.shortest_first)}}},
                      {"bnb_cost", json_number(r.bnb_cost)},
                      {"lower_bound", json_number(r.lower_bound)},
                      {"gap", json_number(r.gap)},
                      {"proven", r.proven},
                      {"time_to_best_s", json_number(r.time_to_best_s)},
                      {"nodes", r.nodes},
                      {"wall_s", r.wall_s}});
  }
  {
    std::ofstream json(staged.file("summary.json"));
    const CollectionAggregate a = aggregate(rows);
    const Json figures = {{"models", a.models},
                          {"ok", a.ok},
                          {"proven_1_percent", a.proven_1_percent},
                          {"proven_5_percent", a.proven_5_percent},
                          {"best_within_10_s", a.best_within_10_s},
                          {"bnb_better_than_every_greedy", a.bnb_better},
                          {"mean_improvement", a.mean_improvement},
                          {"max_improvement", a.max_improvement}};
    json << Json{{"models", models}, {"status_counts", counts}, {"aggregate", figures}}.dump(2) << '\n';
    if (!json) throw std::runtime_error("cannot write summary.json");
  }
  ColumnPlot plot;
  plot.title = title;
  plot.y_label = "total embedding length";
  ColumnSeries kraevoy{"Kraevoy 2003", {}}, praun{"Praun 2001", {}}, schreiner{"Schreiner 2004", {}},
      shortest{"shortest first", {}}, bnb{"branch-and-bound", {}}, lower{"proven lower bound", {}, true};
  for (const auto& r : rows) {
    plot.categories.push_back(r.name);
    kraevoy.values.push_back(r.kraevoy);
    praun.values.push_back(r.praun);
    schreiner.values.push_back(r.schreiner);
    shortest.values.push_back(r.shortest_first);
    bnb.values.push_back(r.bnb_cost);
    lower.values.push_back(r.lower_bound);
  }
  plot.series = {kraevoy, praun, schreiner, shortest, bnb, lower};
  write_column_plot(staged.file("summary.png").string(), plot);
  staged.commit();
}

}  // namespace collection
