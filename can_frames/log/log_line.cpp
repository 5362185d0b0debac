#include "can_frames/log/log_line.hpp"

#include <fmt/format.h>

#include <array>

#include "can_frames/log/frame_text.hpp"
#include "can_frames/log/log_timestamp.hpp"

namespace zenith::can {
namespace {

bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/// Splits on runs of blanks; returns how many fields there were (up to `fields.size()` kept).
std::size_t split_fields(std::string_view line, std::array<std::string_view, 5>& fields) {
  std::size_t count = 0;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && is_blank(line[pos])) ++pos;
    if (pos == line.size()) break;
    const std::size_t start = pos;
    while (pos < line.size() && !is_blank(line[pos])) ++pos;
    if (count < fields.size()) fields[count] = line.substr(start, pos - start);
    ++count;
  }
  return count;
}

}  // namespace

std::string format_log_line(std::int64_t t_ns, std::string_view iface, const CanFrame& frame) {
  const LogTimestampText t = format_log_timestamp(t_ns);
  const FrameText f = format_frame_text(frame);
  std::string line;
  line.reserve(t.size + 1 + iface.size() + 1 + f.size);
  line.append(t.view()).append(" ").append(iface).append(" ").append(f.view());
  return line;
}

LogLineKind parse_log_line(std::string_view line, LogRecord& record, std::string* error) {
  std::array<std::string_view, 5> fields;
  const std::size_t count = split_fields(line, fields);
  if (count == 0 || fields[0].front() == '#') return LogLineKind::kSkipped;

  const auto malformed = [&](std::string message) {
    if (error != nullptr) *error = std::move(message);
    return LogLineKind::kMalformed;
  };
  if (count < 3) {
    return malformed(fmt::format("expected '(timestamp) interface frame', found {} field{}", count,
                                 count == 1 ? "" : "s"));
  }
  if (count > 4) {
    return malformed(fmt::format("unexpected '{}' after the frame and direction", fields[4]));
  }

  std::string detail;
  if (!parse_log_timestamp(fields[0], record.t_ns, &detail)) return malformed(detail);
  if (!parse_frame(fields[2], record.frame, &detail)) {
    return malformed(fmt::format("frame '{}': {}", fields[2], detail));
  }
  record.direction = LogDirection::kUnspecified;
  if (count == 4) {
    const std::string_view d = fields[3];
    if (d == "R" || d == "r") {
      record.direction = LogDirection::kRx;
    } else if (d == "T" || d == "t") {
      record.direction = LogDirection::kTx;
    } else {
      return malformed(fmt::format("unexpected '{}' after the frame (a direction is R or T)", d));
    }
  }
  record.iface.assign(fields[1]);
  return LogLineKind::kRecord;
}

}  // namespace zenith::can
