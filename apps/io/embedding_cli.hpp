#pragma once
// Command-line options shared by the tools that embed a layout (`embed`,
// `quadmesh`, `jitter-experiment`): inputs, landmarks, orientation, algorithm and
// branch-and-bound settings, the progress line and the output directory.
#include "io/atomic_output.hpp"
#include "io/interrupt.hpp"
#include "embed/problem.hpp"
#include "embed/run.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace apps {

/// The branch-and-bound time limit of every app unless told otherwise: on
/// the bundled fish the best embedding comes after about 1.5 s while the
/// gap stalls near 5% for good, so without a limit the run would not end.
constexpr double kDefaultTimeLimitS = 30;

/// A positive number of seconds, or inf; the message says so (CLI11's own
/// range check prints the largest double in full).
inline CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double x = 0;
        std::size_t used = 0;
        try {
          x = std::stod(text, &used);
        } catch (const std::exception&) {
        }
        if (used != text.size() || !(x > 0))
          return "expected a positive number of seconds (or inf for no limit), got '" + text + "'";
        return {};
      },
      "SECONDS>0");
}

class EmbeddingCli {
public:
  /// Registers the options on `app`; without --algo for tools that run
  /// every algorithm.
  void add_options(CLI::App& app, bool with_algorithm = true) {
    app.add_option("files", positional_, "LAYOUT TARGET, or just TARGET with --layout")->expected(1, 2);
    app.add_option("--layout", layout_, "layout mesh (alternative to the first positional argument)");
    app.add_option("--landmarks", landmarks_, "landmark file: line i = target vertex of layout vertex i "
                                              "('id', 'id x y z' or 'lk id'; 0-based)");
    if (with_algorithm)
      app.add_option("--algo", algo_, "bnb (branch-and-bound), greedy (shortest first), praun, kraevoy, schreiner")
          ->check(CLI::IsMember({"bnb", "greedy", "praun", "kraevoy", "schreiner"}))
          ->default_val("bnb");
    auto* flip_opt = app.add_flag("--flip-layout", flip_, "reverse the layout's orientation");
    app.add_flag("--keep-orientation", keep_, "never reverse the layout, even if it faces against the target")
        ->excludes(flip_opt);
    app.add_flag("--fit-layout", fit_, "move and scale the layout onto the target before snapping "
                                       "(layouts modelled in another frame)");
    app.add_option("--snap", snap_,
                   "without --landmarks, snap to the nearest target vertex each layout vertex (vertices), its "
                   "Catmull-Clark limit point (limit: a subdivision control mesh round the target), or whichever "
                   "of the two lies nearer the target on average (auto)")
        ->check(CLI::IsMember({"auto", "vertices", "limit"}))
        ->default_val("auto");
    app.add_flag("-q,--quiet", quiet_, "print nothing but warnings and errors (no progress)");
    auto& bnb = settings_.branch_and_bound;
    auto* group = app.add_option_group("branch-and-bound", with_algorithm ? "settings of --algo bnb" : "settings of the bnb runs");
    group->add_option("--gap", bnb.gap, "relative optimality gap for termination and pruning")
        ->check(CLI::Range(0.0, 1.0))
        ->default_val(0.01);
    group->add_option("--time-limit", bnb.time_limit_s,
                      "wall-clock limit in seconds for the whole search, greedy start included (inf: none); "
                      "Ctrl-C also stops it, keeping the best embedding so far")
        ->check(positive_seconds())
        ->default_val(kDefaultTimeLimitS);
    group->add_option("--threads", bnb.threads, "worker threads, 0 = all cores")->check(CLI::Range(0, 256))->default_val(0);
    group->add_flag("--no-greedy-init", no_greedy_init_, "start without a greedy incumbent");
    group->add_option("--priority", priority_,
                      "mixed (the next two in turn), conflicts-lb (|C(s)| x lower bound, the paper's) or lb (best first)")
        ->check(CLI::IsMember({"mixed", "conflicts-lb", "lb"}))
        ->default_val("mixed");
    group->add_flag("--no-hashing", no_hashing_, "do not skip states with an embedding seen before");
    group->add_flag("--no-delay-nonconflicting", no_delay_, "branch on every unembedded edge");
    group->add_option("--lb", lower_bound_, "candidates (embedded + candidate lengths) or embedded-only")
        ->check(CLI::IsMember({"candidates", "embedded-only"}))
        ->default_val("candidates");
  }

  /// After parsing; nullopt, after an error line, for a wrong number of inputs.
  std::optional<embed::ProblemOptions> problem_options() const {
    const bool with_layout = !layout_.empty();
    if (positional_.size() != (with_layout ? 1u : 2u)) {
      std::cerr << "error: "
                << (with_layout ? "with --layout give exactly one positional argument, the target"
                                : "expected LAYOUT TARGET (see --help)")
                << '\n';
      return std::nullopt;
    }
    embed::ProblemOptions options;
    options.layout_path = with_layout ? layout_ : positional_[0];
    options.target_path = positional_.back();
    options.landmarks_path = landmarks_;
    options.orientation = flip_ ? embed::OrientationPolicy::Flip
                          : keep_ ? embed::OrientationPolicy::Keep
                                  : embed::OrientationPolicy::Auto;
    options.fit_layout_to_target = fit_;
    options.snap = embed::layout_snap_named(snap_);
    return options;
  }

  /// After parsing; the progress line goes to stderr unless --quiet. `stop`
  /// (io::handle_interrupts()) ends the search early.
  embed::EmbedSettings embed_settings(const std::atomic<bool>* stop = nullptr) const {
    embed::EmbedSettings s = settings_;
    s.branch_and_bound.stop = stop;
    s.algorithm = *embed::parse_algorithm(algo_);
    auto& bnb = s.branch_and_bound;
    bnb.greedy_init = !no_greedy_init_;
    bnb.hashing = !no_hashing_;
    bnb.delay_nonconflicting = !no_delay_;
    bnb.priority = *embed::parse_priority(priority_);
    bnb.lower_bound = lower_bound_ == "embedded-only" ? embed::LowerBoundKind::EmbeddedOnly
                                                      : embed::LowerBoundKind::EmbeddedPlusCandidates;
    if (!quiet_) {
      const bool tty = isatty(STDERR_FILENO);
      bnb.progress = [tty](const embed::BranchAndBoundProgress& p) { print_progress(p, tty); };
      bnb.progress_interval_s = tty ? 0.5 : 5.0;
    }
    return s;
  }

  bool quiet() const { return quiet_; }
  const std::string& algorithm_name() const { return algo_; }
  const std::string& landmarks_path() const { return landmarks_; }
  /// "flip", "keep" or "auto".
  std::string orientation_name() const { return flip_ ? "flip" : keep_ ? "keep" : "auto"; }
  bool fit_layout() const { return fit_; }
  /// "auto", "vertices" or "limit".
  const std::string& snap_name() const { return snap_; }

  /// Ends the \r-updated progress line on a terminal.
  void end_progress() const {
    if (!quiet_ && algo_ == "bnb" && isatty(STDERR_FILENO)) std::cerr << '\n';
  }

  static void print_progress(const embed::BranchAndBoundProgress& p, bool tty) {
    char line[200];
    std::snprintf(line, sizeof(line), "[%7.1f s] UB %.6g  LB %.6g  gap %5.2f%%  states %lld  queue %zu  %.0f nodes/s",
                  p.elapsed_s, p.upper_bound, p.lower_bound, 100 * p.gap, p.nodes, p.queue_size, p.nodes_per_second);
    if (tty) std::cerr << '\r' << line << "\033[K" << std::flush;
    else std::cerr << line << '\n';
  }

private:
  std::vector<std::string> positional_;
  std::string layout_, landmarks_, algo_ = "bnb", snap_ = "auto";
  bool flip_ = false, keep_ = false, fit_ = false, quiet_ = false;
  embed::EmbedSettings settings_;
  std::string priority_ = "mixed", lower_bound_ = "candidates";
  bool no_greedy_init_ = false, no_hashing_ = false, no_delay_ = false;
};

/// The file that tells a result folder's tool; an app replaces only folders
/// it wrote itself (or any, with --force).
constexpr const char* kWrittenByFile = ".written-by";

/// The --up option's value (empty: not given) as a direction; false, with
/// the error printed, if it is not a finite non-zero vector.
inline bool read_up_direction(const std::vector<double>& up, std::optional<Eigen::Vector3d>& direction) {
  if (up.empty()) return true;
  direction = Eigen::Vector3d(up[0], up[1], up[2]);
  if (direction->allFinite() && direction->norm() > 0) return true;
  std::cerr << "error: --up must be a finite non-zero vector X,Y,Z\n";
  return false;
}

/// --out (required: results land only where asked) and --force.
inline void add_output_options(CLI::App& app, std::string& out_dir, bool& force, const std::string& tool) {
  app.add_option("--out", out_dir,
                 "output directory: new, empty, or written by " + tool + " before (then replaced whole)")
      ->required();
  app.add_flag("--force", force, "replace --out whole even if it holds other files");
}

/// The output directory, staged before any work so that a bad --out fails
/// at once; null (after an error line) if it cannot be created, or if it
/// holds files that `tool` did not write and `force` is not set. The
/// result replaces the folder's old contents whole.
inline std::unique_ptr<io::AtomicOutputDir> open_output(const std::string& out_dir, const std::string& tool,
                                                        bool force) {
  namespace fs = std::filesystem;
  try {
    if (out_dir.empty()) throw std::runtime_error("empty path");
    const fs::path dir = fs::absolute(out_dir).lexically_normal();
    std::error_code ec;
    if (fs::is_directory(dir, ec)) {
      std::vector<std::string> others;  // what a replace would delete, stale staging folders aside
      for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(".tmp-", 0) != 0 && name != kWrittenByFile) others.push_back(name);
      }
      std::string writer;
      std::ifstream(dir / kWrittenByFile) >> writer;
      const fs::path cwd = fs::current_path();
      const auto rel = cwd.lexically_relative(dir);
      if (!others.empty() && (rel.empty() || *rel.begin() != "..") )
        throw std::runtime_error("it contains the current directory; give a folder of its own");
      if (!others.empty() && fs::exists(dir / ".git"))
        throw std::runtime_error("it is a git repository; give a folder of its own");
      if (!others.empty() && writer != tool && !force) {
        std::sort(others.begin(), others.end());
        std::string listed = writer.empty() ? "" : "written by " + writer + ": ";
        for (std::size_t i = 0; i < others.size() && i < 3; ++i) listed += (i ? ", " : "") + others[i];
        if (others.size() > 3) listed += ", ...";
        throw std::runtime_error("the folder holds files " + tool + " did not write (" + listed +
                                 "); give a new or empty folder, or --force to replace it whole");
      }
    }
    auto out = std::make_unique<io::AtomicOutputDir>(out_dir, io::AtomicOutputDir::Mode::Replace);
    std::ofstream(out->file(kWrittenByFile)) << tool << '\n';
    return out;
  } catch (const std::exception& e) {
    std::cerr << "error: cannot write to --out '" << out_dir << "': " << e.what() << '\n';
    return nullptr;
  }
}

}  // namespace apps
