// Staged output directory (see io/atomic_output.hpp).
#include "io/atomic_output.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace io {

namespace fs = std::filesystem;

namespace {

/// Hex suffix that differs between processes, threads and calls.
std::string unique_suffix() {
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t bits = static_cast<std::uint64_t>(::getpid()) << 32;
  bits ^= static_cast<std::uint64_t>(
      std::chrono::steady_clock::now().time_since_epoch().count());
  bits ^= counter.fetch_add(1) * 0x9E3779B97F4A7C15ull;
  try {
    std::random_device device;
    bits ^= (static_cast<std::uint64_t>(device()) << 32) ^ device();
  } catch (...) {
    // No entropy source: pid, time and counter are still unique enough.
  }
  static const char digits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, bits >>= 4) s[static_cast<std::size_t>(i)] = digits[bits & 0xF];
  return s;
}

void require_directory_or_absent(const fs::path& destination) {
  std::error_code ec;
  const fs::file_status status = fs::status(destination, ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw std::runtime_error("output destination '" + destination.string() +
                             "' exists and is not a directory");
  }
}

/// The staging directories not yet committed or discarded; the mutex also
/// spans each commit, so that an abort never interrupts one half-way.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::set<fs::path>& registry() {
  static std::set<fs::path> staged;
  return staged;
}

}  // namespace

void discard_uncommitted_outputs() noexcept {
  std::lock_guard<std::mutex> lock(registry_mutex());
  for (const fs::path& p : registry()) {
    std::error_code ec;
    fs::remove_all(p, ec);
  }
  registry().clear();
}

AtomicOutputDir::AtomicOutputDir(fs::path destination, Mode mode) : mode_(mode) {
  // Normalise so that "out/", "./out" and "." all have a usable file name.
  destination = fs::absolute(destination).lexically_normal();
  if (!destination.has_filename()) destination = destination.parent_path();
  if (!destination.has_filename() || destination == destination.root_path()) {
    throw std::runtime_error("output destination '" + destination.string() +
                             "' cannot be used (no directory name)");
  }
  require_directory_or_absent(destination);
  destination_ = destination;

  // Stage inside an existing destination (the user may write there but not
  // in its parent, e.g. a scratch directory handed out by an admin), else
  // beside it; either way on the destination's filesystem.
  std::error_code ec;
  const bool exists = fs::is_directory(destination_, ec);
  const fs::path parent = exists ? destination_ : destination_.parent_path();
  const std::string prefix = exists ? ".tmp-" : "." + destination_.filename().string() + ".tmp-";
  fs::create_directories(parent);
  // create_directory fails (returns false) if the name is taken, so the
  // staging directory is ours alone; retry on the unlikely collision.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path candidate = parent / (prefix + unique_suffix());
    std::lock_guard<std::mutex> lock(registry_mutex());
    if (fs::create_directory(candidate)) {
      staging_ = std::move(candidate);
      registry().insert(staging_);
      return;
    }
  }
  throw std::runtime_error("cannot create a staging directory for '" + destination_.string() + "'");
}

AtomicOutputDir::~AtomicOutputDir() {
  if (committed_ || staging_.empty()) return;
  std::lock_guard<std::mutex> lock(registry_mutex());
  std::error_code ec;
  fs::remove_all(staging_, ec);  // best effort; never throws
  registry().erase(staging_);
}

fs::path AtomicOutputDir::file(const std::string& name) const {
  const fs::path p(name);
  if (name.empty() || p != p.filename() || name == "." || name == "..") {
    throw std::invalid_argument("AtomicOutputDir::file: '" + name +
                                "' is not a plain file name");
  }
  if (committed_) {
    throw std::logic_error("AtomicOutputDir::file('" + name + "') after commit()");
  }
  return staging_ / p;
}

void AtomicOutputDir::commit() {
  if (committed_) return;
  std::lock_guard<std::mutex> lock(registry_mutex());
  if (!registry().count(staging_)) throw std::runtime_error("output for '" + destination_.string() + "' was discarded");
  require_directory_or_absent(destination_);
  fs::create_directories(destination_);
  if (mode_ == Mode::Replace) {
    std::vector<fs::path> old;
    for (const fs::directory_entry& entry : fs::directory_iterator(destination_))
      if (entry.path() != staging_) old.push_back(entry.path());
    for (const fs::path& p : old) fs::remove_all(p);
  }

  std::vector<fs::path> staged;
  for (const fs::directory_entry& entry : fs::directory_iterator(staging_)) {
    if (entry.is_regular_file()) staged.push_back(entry.path());
  }
  std::sort(staged.begin(), staged.end());
  // Each rename is atomic and replaces an existing file of that name; the
  // staging directory is on the destination's filesystem, so nothing is copied.
  for (const fs::path& from : staged) {
    fs::rename(from, destination_ / from.filename());
  }
  committed_ = true;
  registry().erase(staging_);
  std::error_code ec;
  fs::remove_all(staging_, ec);  // everything of value has been moved
}

}  // namespace io
