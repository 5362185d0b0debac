// An output file that appears whole or not at all: written beside its path under a temporary
// name and renamed into place once every byte is known to be written. A full disk, a
// read-only folder or a path that is a folder is an error naming the path, never a short file.
// (Not fsync'd: a killed bench leaves whole files; a power cut is not what this guards.)
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace zenith::bench {

/// Writing a result failed; what() names the path and the system's reason.
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class AtomicFile {
 public:
  /// Opens the temporary file (PATH.partial-PID). Throws WriteError.
  explicit AtomicFile(std::filesystem::path path);
  /// Without commit(): the temporary file is removed and `path` is left as it was.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// For fmt::print and the like; commit() finds any error the writes met.
  std::FILE* file() const { return file_; }
  void write(std::string_view text);
  /// Flushes, closes and renames into place. Throws WriteError when any write failed.
  void commit();

 private:
  std::filesystem::path path_, temp_;
  std::FILE* file_ = nullptr;
};

/// Creates `dir` and its parents. Throws WriteError when it cannot, or when `dir` (or a
/// parent) exists and is not a folder.
void create_out_dir(const std::filesystem::path& dir);

/// `text` into `path`, atomically. Throws WriteError.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace zenith::bench
