// Writes candump -L logs: one "(SSSSSSSSSS.UUUUUU) IFACE FRAME\n" per frame, readable by
// can-utils (canplayer, log2asc), python-can's CanutilsLogReader and Zenith's LogReader.
//
// Writing a line formats on the stack and does not allocate. The sink is flushed when the log
// time has advanced by flush_interval_ns since the last flush (so that `tail -f` and a crash
// lose at most about that much), on flush() and on destruction; in between, the stream's own
// buffer decides. Log time rather than a clock read keeps this cheap and the same in lockstep.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <string_view>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::can {

struct LogWriterOptions {
  std::int64_t flush_interval_ns = 1'000'000'000;  ///< 0: flush after every line
};

class LogWriter {
 public:
  /// Writes to `out` (not closed by the writer), which must outlive it.
  explicit LogWriter(std::FILE* out, LogWriterOptions options = {});
  explicit LogWriter(std::ostream& out, LogWriterOptions options = {});
  /// Creates or truncates the file. Throws std::runtime_error naming the path on failure.
  explicit LogWriter(const std::filesystem::path& path, LogWriterOptions options = {});
  ~LogWriter();

  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  /// Appends one line. False when the sink reports an error (the line may be partly written);
  /// ok() stays false from then on.
  bool write(std::int64_t t_ns, std::string_view iface, const CanFrame& frame);
  bool flush();

  std::uint64_t lines_written() const noexcept { return lines_; }
  bool ok() const noexcept { return ok_; }

 private:
  bool put(std::string_view text);

  std::FILE* file_ = nullptr;
  std::ostream* stream_ = nullptr;
  bool owns_file_ = false;
  LogWriterOptions options_;
  bool ok_ = true;
  bool flushed_once_ = false;
  std::int64_t last_flush_t_ns_ = 0;
  std::uint64_t lines_ = 0;
};

}  // namespace zenith::can
