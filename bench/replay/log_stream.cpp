#include "bench/replay/log_stream.hpp"

#include <fmt/format.h>

#include "bench/cases/excerpt.hpp"

namespace zenith::bench::replay {
namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The first field longer than kMaxLogFieldChars, and its number (1-based); empty if none.
std::string_view long_field(std::string_view line, std::size_t& number) {
  number = 0;
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && blank(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t end = i;
    while (end < line.size() && !blank(line[end])) ++end;
    ++number;
    if (end - i > kMaxLogFieldChars) return line.substr(i, end - i);
    i = end;
  }
  return {};
}

std::string_view first_field(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && blank(line[i])) ++i;
  std::size_t end = i;
  while (end < line.size() && !blank(line[end])) ++end;
  return line.substr(i, end - i);
}

}  // namespace

LogStream::LogStream(const std::filesystem::path& path, LogStreamOptions options)
    : path_(path),
      options_(std::move(options)),
      file_(path, "log"),
      lines_reader_(file_, kMaxLogLineBytes) {}

void LogStream::malformed(std::size_t line, std::string message) {
  ++malformed_;
  if (errors_.size() < options_.max_stored_errors) errors_.push_back({line, std::move(message)});
}

bool LogStream::next(can::LogRecord& record) {
  InputLine line;
  while (lines_reader_.next(line)) {
    ++lines_;
    if (const std::string_view first = first_field(line.text);
        !first.empty() && first.front() == '#') {  // a comment, however long
      ++skipped_;
      continue;
    }
    if (line.too_long()) {
      malformed(line.number,
                fmt::format("a line of {} bytes, longer than a candump -L line can be ({}): {}",
                            line.bytes, kMaxLogLineBytes, quoted_excerpt(line.text, line.bytes)));
      continue;
    }
    std::size_t field = 0;
    if (const std::string_view f = long_field(line.text, field); !f.empty()) {
      malformed(line.number,
                fmt::format("field {} has {} characters, more than any field of a candump -L "
                            "line ({}): {}",
                            field, f.size(), kMaxLogFieldChars, quoted_excerpt(f)));
      continue;
    }
    switch (can::parse_log_line(line.text, record, &error_)) {
      case can::LogLineKind::kSkipped:
        ++skipped_;
        continue;
      case can::LogLineKind::kMalformed:
        malformed(line.number, error_);
        continue;
      case can::LogLineKind::kRecord:
        break;
    }
    record.line_number = line.number;
    // In time order on each interface, as written (before any renaming merges two).
    auto last = last_.find(record.iface);
    if (last == last_.end()) {
      if (last_.size() == kMaxLogInterfaces) {
        throw LogError(
            fmt::format("{}:{}: more than {} interface names in one log (the last "
                        "{:?}): not a log of CAN buses",
                        path_.string(), line.number, kMaxLogInterfaces, record.iface));
      }
      last = last_.emplace(record.iface, LastFrame{}).first;
    } else if (record.t_ns < last->second.t_ns) {
      throw LogError(fmt::format(
          "{}:{}: timestamp {} is before {}, the previous frame on {} (line {}): a log's frames "
          "are in time order (two logs joined, or a clock that stepped back?)",
          path_.string(), line.number, first_field(line.text), last->second.stamp, record.iface,
          last->second.line));
    }
    last->second.t_ns = record.t_ns;
    last->second.line = line.number;
    last->second.stamp.assign(first_field(line.text));
    if (!options_.interface_map.empty()) {
      record.iface = std::string(options_.interface_map.map(record.iface));
    }
    return true;
  }
  return false;
}

}  // namespace zenith::bench::replay
