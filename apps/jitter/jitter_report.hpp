#pragma once
// What jitter-experiment writes: the per-step table (jitter.csv), the plot
// of cost against travel (jitter.png), the report (jitter.json) and the
// summary table on stdout.
#include "jitter/jitter_experiment.hpp"

#include "io/embedding_cli.hpp"
#include "io/report.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace jitter {

/// One row per step: mean travel, motion bound, each method's cost, the B&B
/// lower bound (`names[bnb]`), each method's jump flag.
void write_jitter_csv(const std::filesystem::path& path, const JitterResult& result,
                      const std::vector<std::string>& names, size_t bnb);

/// Cost against mean travel, one line per method; the title names `target`.
void write_jitter_plot(const std::string& path, const JitterResult& result, const std::vector<std::string>& names,
                       const std::string& target);

/// jitter.json, all but the timings.
apps::Json jitter_report(const apps::EmbeddingCli& cli, const embed::ProblemOptions& problem_options,
                         const embed::Problem& problem, const JitterOptions& options, const JitterResult& result,
                         const std::vector<std::string>& names);

/// Per method: jumps, judged steps, incomplete runs, the largest change
/// ratio, the first and last cost.
void print_jitter_table(const JitterResult& result, const std::vector<std::string>& names);

}  // namespace jitter
