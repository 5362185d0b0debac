// Reads candump -L logs (can-utils candump, Zenith's LogWriter, python-can's CanutilsLogWriter)
// line by line. A malformed line is reported with its line number and skipped; reading goes
// on, so that one bad line in a long capture costs one frame, not the replay.
#pragma once

#include <cstddef>
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "can_frames/log/interface_map.hpp"
#include "can_frames/log/log_line.hpp"

namespace zenith::can {

struct LogLineError {
  std::size_t line_number = 0;  ///< 1-based
  std::string message;
};

struct LogReaderOptions {
  InterfaceMap interface_map;  ///< applied to every record's iface
  /// Errors kept in errors(); all are counted in malformed_lines() regardless, so that a file of
  /// garbage cannot exhaust memory.
  std::size_t max_stored_errors = 1000;
};

class LogReader {
 public:
  /// Reads from `in`, which must outlive the reader.
  explicit LogReader(std::istream& in, LogReaderOptions options = {});

  /// Reads on to the next good record. False at the end of the input (or on a read error:
  /// see stream_failed()).
  bool next(LogRecord& record);

  std::size_t lines_read() const noexcept { return lines_; }
  std::size_t records_read() const noexcept { return records_; }
  std::size_t skipped_lines() const noexcept { return skipped_; }  ///< blank and comment
  std::size_t malformed_lines() const noexcept { return malformed_; }
  const std::vector<LogLineError>& errors() const noexcept { return errors_; }
  /// True when reading stopped on an I/O error rather than at the end of the input.
  bool stream_failed() const noexcept { return in_.bad(); }

 private:
  std::istream& in_;
  LogReaderOptions options_;
  std::string line_;
  std::string error_;
  std::size_t lines_ = 0;
  std::size_t records_ = 0;
  std::size_t skipped_ = 0;
  std::size_t malformed_ = 0;
  std::vector<LogLineError> errors_;
};

/// A whole log at once.
struct LogContents {
  std::vector<LogRecord> records;
  std::vector<LogLineError> errors;  ///< up to max_stored_errors
  std::size_t lines = 0;
  std::size_t skipped_lines = 0;
  std::size_t malformed_lines = 0;
};

LogContents read_log(std::istream& in, LogReaderOptions options = {});

/// Throws std::runtime_error naming the path when the file cannot be opened or read.
LogContents read_log_file(const std::filesystem::path& path, LogReaderOptions options = {});

}  // namespace zenith::can
