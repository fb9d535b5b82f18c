#pragma once
// Outputs appear whole or not at all: files are written into a staging
// directory next to the destination and moved into place by commit().
#include <filesystem>
#include <string>

namespace io {

/// Usage: AtomicOutputDir out(dir); write_vtp(out.file("a.vtp").string(), ...);
/// out.commit();  If commit() is never reached (e.g. an exception), the
/// destructor deletes the staged files and the destination is left untouched.
///
/// Each staged file replaces its namesake in the destination with a single
/// rename, so readers see either the old or the new file, never a partial one.
/// Files already in the destination that were not staged are left alone
/// (Merge, for resumable runs) or removed first (Replace: the destination
/// then holds this run's files only).
class AtomicOutputDir {
public:
  enum class Mode { Merge, Replace };
  /// Creates a fresh staging directory on the destination's filesystem:
  /// inside `destination` if it exists (".tmp-" + unique suffix), else
  /// beside it ("." + destination name + ".tmp-" + suffix), creating the
  /// parent directories if needed. Throws std::runtime_error if `destination`
  /// exists and is not a directory, std::filesystem::filesystem_error if the
  /// staging directory cannot be created.
  explicit AtomicOutputDir(std::filesystem::path destination, Mode mode = Mode::Merge);
  /// Removes the staging directory unless commit() succeeded.
  ~AtomicOutputDir();
  AtomicOutputDir(const AtomicOutputDir&) = delete;
  AtomicOutputDir& operator=(const AtomicOutputDir&) = delete;

  /// Path inside the staging directory for a file called `name`. `name` must be
  /// a plain file name (no directory part), else std::invalid_argument;
  /// std::logic_error after commit().
  std::filesystem::path file(const std::string& name) const;
  /// Moves every staged file into the destination directory (created if
  /// missing), each with a rename, then removes the staging directory.
  /// Only regular files are moved. If a rename fails the exception propagates;
  /// files renamed so far stay in the destination, the rest are discarded by
  /// the destructor. A second call does nothing. Replace mode removes every
  /// other entry of the destination first.
  void commit();

  const std::filesystem::path& destination() const { return destination_; }

private:
  std::filesystem::path destination_;
  std::filesystem::path staging_;
  Mode mode_;
  bool committed_ = false;
};

/// Removes the staging directory of every AtomicOutputDir not yet committed
/// (waiting for a commit in progress to finish), for a process about to
/// _exit without running destructors (io/interrupt.hpp). Thread-safe.
void discard_uncommitted_outputs() noexcept;

}  // namespace io
