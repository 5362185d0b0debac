#include "can_frames/log/log_reader.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace zenith::can {

LogReader::LogReader(std::istream& in, LogReaderOptions options)
    : in_(in), options_(std::move(options)) {}

bool LogReader::next(LogRecord& record) {
  while (std::getline(in_, line_)) {
    ++lines_;
    switch (parse_log_line(line_, record, &error_)) {
      case LogLineKind::kRecord:
        if (!options_.interface_map.empty()) {
          record.iface = std::string(options_.interface_map.map(record.iface));
        }
        record.line_number = lines_;
        ++records_;
        return true;
      case LogLineKind::kSkipped:
        ++skipped_;
        break;
      case LogLineKind::kMalformed:
        ++malformed_;
        if (errors_.size() < options_.max_stored_errors) errors_.push_back({lines_, error_});
        break;
    }
  }
  return false;
}

LogContents read_log(std::istream& in, LogReaderOptions options) {
  LogReader reader(in, std::move(options));
  LogContents contents;
  LogRecord record;
  while (reader.next(record)) contents.records.push_back(record);
  contents.errors = reader.errors();
  contents.lines = reader.lines_read();
  contents.skipped_lines = reader.skipped_lines();
  contents.malformed_lines = reader.malformed_lines();
  return contents;
}

LogContents read_log_file(const std::filesystem::path& path, LogReaderOptions options) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(
        fmt::format("cannot open log {}: {}", path.string(), std::strerror(errno)));
  }
  LogContents contents = read_log(in, std::move(options));
  if (in.bad()) throw std::runtime_error(fmt::format("error reading log {}", path.string()));
  return contents;
}

}  // namespace zenith::can
