// The bench's input files (cases, ephemeris tables, requirements, CAN logs) opened so that what
// is not a regular file cannot hang it: a FIFO blocks open() until a writer comes and read()
// until it writes, a device may never end. The path is stat()ed and refused unless it is a
// regular file; it is then opened with O_NONBLOCK (an open that would wait returns at once) and
// the descriptor fstat()ed again, in case the path changed in between.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace zenith::bench {

/// What identifies a file's contents as read: a log read twice must not have changed.
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  std::uint64_t size_bytes = 0;
  std::int64_t modified_ns = 0;
  bool operator==(const FileIdentity&) const = default;
};

/// A regular file open for reading; closed when destroyed.
class InputFile {
 public:
  /// `what` names the file's role in messages ("case", "log", "ephemeris"). Throws
  /// config::ConfigError: "x.yaml: cannot read the case: it is a FIFO, not a regular file",
  /// "x.log: cannot read the log: No such file or directory".
  InputFile(const std::filesystem::path& path, std::string_view what);
  ~InputFile();
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&&) = delete;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Up to `n` bytes into `buffer`; 0 at the end. Throws config::ConfigError on a read error.
  std::size_t read(char* buffer, std::size_t n);

  const FileIdentity& identity() const noexcept { return identity_; }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
  std::string what_;
  int fd_ = -1;
  FileIdentity identity_;
};

/// "a FIFO", "a directory", "a character device", ...: what a file of this st_mode is.
std::string_view file_kind(unsigned mode) noexcept;

/// The whole of a regular file of at most `max_bytes`. Throws config::ConfigError, also for a
/// larger file ("x.yaml: cannot read the case: 20971520 bytes, more than 16777216").
std::string read_input_file(const std::filesystem::path& path, std::string_view what,
                            std::size_t max_bytes);

}  // namespace zenith::bench
