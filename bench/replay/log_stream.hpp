// A candump -L log read frame by frame in bounded memory: a fixed line buffer, at most
// max_stored_errors error messages, each echoing at most kMaxEchoChars of its line. Frames are
// checked to be in time order on each interface (candump logging several interfaces interleaves
// their sockets, so two interfaces may step back against each other by a little).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cases/input_file.hpp"
#include "bench/cases/line_reader.hpp"
#include "can_frames/log/interface_map.hpp"
#include "can_frames/log/log_line.hpp"
#include "can_frames/log/log_reader.hpp"

namespace zenith::bench::replay {

/// The longest line read as a line: a candump -L line of a classic frame is under 80 bytes.
inline constexpr std::size_t kMaxLogLineBytes = 1024;
/// The longest field (timestamp, interface, frame, direction): a timestamp to the nanosecond is
/// 32 characters, a frame 25, an interface name 15 (IFNAMSIZ).
inline constexpr std::size_t kMaxLogFieldChars = 64;
/// Interface names one log may hold.
inline constexpr std::size_t kMaxLogInterfaces = 256;

/// A log that cannot be read as one: a timestamp going back, too many interfaces, a file that
/// changed while it was read.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LogStreamOptions {
  can::InterfaceMap interface_map;  ///< applied to every record's iface
  std::size_t max_stored_errors = 1000;
};

class LogStream {
 public:
  /// Opens the log (a regular file only: config::ConfigError otherwise).
  explicit LogStream(const std::filesystem::path& path, LogStreamOptions options = {});

  /// The next frame; false at the end. Malformed lines are counted, kept in errors() (the first
  /// max_stored_errors) and skipped. Throws LogError for a frame older than the one before it on
  /// its interface: "run.log:7: timestamp (1700000000.002000) is before (1700000000.003000), the
  /// previous frame on can0 (line 5): ...".
  bool next(can::LogRecord& record);

  std::size_t lines() const noexcept { return lines_; }
  std::size_t skipped_lines() const noexcept { return skipped_; }
  std::size_t malformed_lines() const noexcept { return malformed_; }
  const std::vector<can::LogLineError>& errors() const noexcept { return errors_; }
  const FileIdentity& identity() const noexcept { return file_.identity(); }
  /// The bytes it holds, whatever it has read (the line buffer; errors and interfaces aside).
  std::size_t footprint_bytes() const noexcept { return lines_reader_.footprint_bytes(); }

 private:
  struct LastFrame {
    std::int64_t t_ns = 0;
    std::size_t line = 0;
    std::string stamp;  ///< as written
  };
  void malformed(std::size_t line, std::string message);

  std::filesystem::path path_;
  LogStreamOptions options_;
  InputFile file_;
  LineReader lines_reader_;
  std::map<std::string, LastFrame, std::less<>> last_;  ///< per interface, as written
  std::string error_;
  std::size_t lines_ = 0, skipped_ = 0, malformed_ = 0;
  std::vector<can::LogLineError> errors_;
};

}  // namespace zenith::bench::replay
