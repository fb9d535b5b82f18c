// The collection driver with stand-in `embed` programs (shell scripts): every
// way a job can end, the hard time limit, resuming, inputs that changed.
#include "embed/errors.hpp"
#include "collection/collection.hpp"
#include "test_util.hpp"

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <thread>

using namespace embed;
using namespace collection;
using namespace embed::testing;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

/// A directory with models m1..mN, their landmark files and a template.
struct FakeCollection {
  std::string models, landmarks, layout, out;
  std::vector<CollectionModel> list;
  FakeCollection(const TempDir& dir, int n) {
    models = dir.file("models");
    landmarks = dir.file("landmarks");
    out = dir.file("out");
    fs::create_directories(models);
    fs::create_directories(landmarks);
    layout = write_text(dir.file("layout.obj"), "v 0 0 0\n");
    for (int i = 1; i <= n; ++i) {
      write_text(models + "/m" + std::to_string(i) + ".obj", "v 0 0 0\n");
      write_text(landmarks + "/m" + std::to_string(i) + ".txt", "0\n");
    }
    list = find_collection(models, landmarks);
  }
  CollectionSettings settings(const std::string& embed_exe) const {
    CollectionSettings s;
    s.layout_path = layout;
    s.out_dir = out;
    s.embed_exe = embed_exe;
    s.time_limit_s = 1;
    return s;
  }
};

/// An executable shell script standing in for `embed`.
std::string fake_embed(const TempDir& dir, const std::string& name, const std::string& body) {
  const std::string path = write_text(dir.file(name), "#!/bin/sh\n" + body + "\n");
  ::chmod(path.c_str(), 0755);
  return path;
}

}  // namespace

TEST_CASE("collection: every way a job ends gets its status and reason", "[collection]") {
  TempDir dir;
  const FakeCollection c(dir, 5);
  // The model is argument 5 (embed --layout L --landmarks F MODEL ...).
  const std::string exe = fake_embed(dir, "embed", R"(case "$5" in
  *m1.obj) exit 0 ;;
  *m2.obj) echo "error: no complete embedding" >&2; exit 3 ;;
  *m3.obj) echo "error: m3.obj: target: has genus 1" >&2; exit 2 ;;
  *m4.obj) kill -SEGV $$ ;;
  *m5.obj) echo "internal error: bug" >&2; exit 4 ;;
esac)");
  CollectionSettings s = c.settings(exe);
  s.jobs = 2;
  REQUIRE(run_collection(c.list, s) == 5);
  auto outcome = [&](const char* name) { return read_job_status(c.out, name).value(); };
  REQUIRE(outcome("m1").outcome == JobOutcome::Ok);
  REQUIRE(outcome("m2").outcome == JobOutcome::NoEmbedding);
  REQUIRE(outcome("m3").outcome == JobOutcome::Failed);
  REQUIRE(outcome("m3").reason == "m3.obj: target: has genus 1");
  REQUIRE(outcome("m3").exit_code == 2);
  REQUIRE(outcome("m4").outcome == JobOutcome::Crashed);
  REQUIRE_THAT(outcome("m4").reason, Contains("Segmentation"));
  REQUIRE(outcome("m5").outcome == JobOutcome::Error);
  REQUIRE(outcome("m5").reason == "bug");
  // Finished models are not run again.
  REQUIRE(run_collection(c.list, s) == 0);
  // Retrying reruns those that did not end ok.
  s.retry_failed = true;
  REQUIRE(run_collection(c.list, s) == 4);
}

TEST_CASE("collection: a job past the hard limit is killed with its children", "[collection]") {
  TempDir dir;
  const FakeCollection c(dir, 1);
  const std::string marker = dir.file("child_survived");
  // The job's own child would touch the marker after 3 s unless killed too.
  const std::string exe = fake_embed(dir, "embed", "(sleep 3; touch " + marker + ") & sleep 30");
  CollectionSettings s = c.settings(exe);
  s.kill_after_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(run_collection(c.list, s) == 1);
  REQUIRE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 20);
  const JobStatus status = read_job_status(c.out, "m1").value();
  REQUIRE(status.outcome == JobOutcome::Timeout);
  std::this_thread::sleep_for(std::chrono::milliseconds(3500));
  REQUIRE_FALSE(fs::exists(marker));
}

TEST_CASE("collection: a job past the hard limit is stopped first and keeps what it wrote", "[collection]") {
  TempDir dir;
  const FakeCollection c(dir, 1);
  // Like embed on SIGTERM: write the best embedding so far, exit 128 + 15.
  const std::string exe = fake_embed(dir, "embed", R"(out="$7"
report='{"complete": true, "cost": 12.5, "interrupted": true}'
trap 'mkdir -p "$out"; echo "$report" > "$out/report.json"; exit 143' TERM
sleep 30 &
wait)");
  CollectionSettings s = c.settings(exe);
  s.kill_after_s = 0.5;
  REQUIRE(run_collection(c.list, s) == 1);
  const JobStatus status = read_job_status(c.out, "m1").value();
  REQUIRE(status.outcome == JobOutcome::Timeout);
  REQUIRE(status.exit_code == 143);
  REQUIRE_THAT(status.reason, Contains("best embedding"));
  const auto rows = gather_summary(c.list, c.out, c.layout);
  REQUIRE(rows.size() == 1);
  REQUIRE(rows[0].status == "timeout");
  REQUIRE(rows[0].bnb_cost == 12.5);
}

TEST_CASE("collection: a job that ignores SIGTERM is killed after the grace", "[collection]") {
  TempDir dir;
  const FakeCollection c(dir, 1);
  const std::string exe = fake_embed(dir, "embed", "trap '' TERM\nsleep 30");
  CollectionSettings s = c.settings(exe);
  s.kill_after_s = 0.5;
  s.kill_grace_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(run_collection(c.list, s) == 1);
  REQUIRE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 20);
  const JobStatus status = read_job_status(c.out, "m1").value();
  REQUIRE(status.outcome == JobOutcome::Timeout);
  REQUIRE_THAT(status.reason, Contains("killed after"));
}

TEST_CASE("collection: jobs are seen to end even when SIGCHLD was inherited as ignored", "[collection]") {
  TempDir dir;
  const FakeCollection c(dir, 2);
  const std::string exe = fake_embed(dir, "embed", "exit 0");
  ::signal(SIGCHLD, SIG_IGN);
  const int ran = run_collection(c.list, c.settings(exe));
  struct sigaction after {};
  ::sigaction(SIGCHLD, nullptr, &after);
  ::signal(SIGCHLD, SIG_DFL);
  REQUIRE(ran == 2);
  REQUIRE(after.sa_handler == SIG_IGN);  // the caller's setting is back
  REQUIRE(read_job_status(c.out, "m2").value().outcome == JobOutcome::Ok);
}

TEST_CASE("collection: a changed template or landmark file makes a model unfinished", "[collection]") {
  TempDir dir;
  const FakeCollection c(dir, 3);
  const std::string exe = fake_embed(dir, "embed", "exit 0");
  const CollectionSettings s = c.settings(exe);
  REQUIRE(run_collection(c.list, s) == 3);
  write_text(c.landmarks + "/m2.txt", "1\n");
  REQUIRE(run_collection(c.list, s) == 1);
  REQUIRE(gather_summary(c.list, c.out, c.layout)[1].status == "ok");
  write_text(c.layout, "v 1 1 1\n");
  for (const auto& row : gather_summary(c.list, c.out, c.layout)) REQUIRE(row.status == "pending");
  REQUIRE(run_collection(c.list, s) == 3);
}

TEST_CASE("collection: models are found by stem, clashes are refused", "[collection]") {
  TempDir dir;
  const FakeCollection c(dir, 2);
  write_text(c.models + "/notes.txt", "not a mesh\n");
  const auto list = find_collection(c.models, c.landmarks);
  REQUIRE(list.size() == 2);
  REQUIRE(list[0].name == "m1");
  REQUIRE(list[0].landmarks_path == c.landmarks + "/m1.txt");
  SECTION("two meshes with one stem, even with other files between them in name order") {
    write_text(c.models + "/m1.old.obj", "v 0 0 0\n");
    write_text(c.models + "/m1.stl", "solid\n");
    REQUIRE_THROWS_WITH(find_collection(c.models, c.landmarks), Contains("two models named 'm1'"));
  }
  SECTION("two landmark files for one model") {
    write_text(c.landmarks + "/m1.vts", "0 0 0 0\n");
    REQUIRE_THROWS_WITH(find_collection(c.models, c.landmarks), Contains("two landmark files for model 'm1'"));
  }
  SECTION("models and landmarks in one directory") {
    write_text(c.models + "/m1.txt", "0\n");
    const auto shared = find_collection(c.models, c.models);
    REQUIRE(shared[0].landmarks_path == c.models + "/m1.txt");
    REQUIRE(shared[1].landmarks_path.empty());
  }
  SECTION("an empty or missing directory") {
    REQUIRE_THROWS_WITH(find_collection(dir.file("none"), c.landmarks), Contains("models directory not found"));
    fs::create_directories(dir.file("empty"));
    REQUIRE_THROWS_WITH(find_collection(dir.file("empty"), c.landmarks), Contains("no mesh files"));
  }
}
