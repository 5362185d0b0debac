// One line of a candump -L log: "(1700000000.123456) can0 185#45230100".
//
// Fields are separated by blanks (candump right-aligns the interface name with extra spaces
// when it logs several interfaces). An optional fourth field "R" or "T" gives the direction:
// python-can's CanutilsLogWriter and candump -x write it; Zenith's writer does not.
// Blank lines and lines whose first non-blank character is '#' are skipped, not errors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::can {

enum class LogDirection : std::uint8_t {
  kUnspecified,  ///< no direction field (candump -L, Zenith)
  kRx,           ///< "R"
  kTx,           ///< "T"
};

struct LogRecord {
  std::int64_t t_ns = 0;  ///< the log's clock: CLOCK_REALTIME for candump, the bus clock for Zenith
  std::string iface;      ///< after interface remapping
  CanFrame frame;
  std::size_t line_number = 0;  ///< 1-based
  LogDirection direction = LogDirection::kUnspecified;
};

/// "(SSSSSSSSSS.UUUUUU) IFACE FRAME", without a newline (see format_log_timestamp and
/// format_frame_text for the fields).
std::string format_log_line(std::int64_t t_ns, std::string_view iface, const CanFrame& frame);

enum class LogLineKind : std::uint8_t {
  kRecord,     ///< a frame: `record` is filled (all but line_number)
  kSkipped,    ///< blank or comment
  kMalformed,  ///< `error` says why; `record` is unspecified
};

/// Parses one line (a trailing "\n" or "\r\n" is allowed). The interface is stored as written.
LogLineKind parse_log_line(std::string_view line, LogRecord& record, std::string* error);

}  // namespace zenith::can
