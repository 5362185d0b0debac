// Test helper for python_can_interop_test.py: writes a log with LogWriter from a plain
// numeric spec, or reads a log with LogReader and prints every record and error in a plain
// numeric form. The spec side deliberately avoids the candump grammar under test.
//
//   log_interop_tool write SPEC LOG   SPEC lines: t_ns iface id_hex flags len data_hex|-
//   log_interop_tool read LOG         prints: record LINE t_ns iface id_hex flags len data|- DIR
//                                             error LINE message...
//                                             summary RECORDS MALFORMED SKIPPED
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "can_frames/log/log_reader.hpp"
#include "can_frames/log/log_writer.hpp"

namespace {

using namespace zenith::can;

int write_log(const char* spec_path, const char* log_path) {
  std::ifstream spec(spec_path);
  if (!spec) {
    fmt::print(stderr, "cannot open {}\n", spec_path);
    return 2;
  }
  LogWriter writer{std::filesystem::path(log_path)};
  std::string line;
  while (std::getline(spec, line)) {
    std::istringstream in(line);
    long long t_ns = 0;
    std::string iface, data;
    unsigned id = 0, flags = 0, len = 0;
    if (!(in >> t_ns >> iface >> std::hex >> id >> std::dec >> flags >> len >> data)) {
      fmt::print(stderr, "bad spec line: {}\n", line);
      return 2;
    }
    CanFrame f;
    f.id = id;
    f.flags = static_cast<std::uint8_t>(flags);
    f.len = static_cast<std::uint8_t>(len);
    if (data != "-") {
      for (std::size_t i = 0; i + 1 < data.size() && i / 2 < f.data.size(); i += 2) {
        f.data[i / 2] = static_cast<std::uint8_t>(std::stoul(data.substr(i, 2), nullptr, 16));
      }
    }
    if (!writer.write(t_ns, iface, f)) return 2;
  }
  return 0;
}

int read_log_and_print(const char* log_path) {
  const LogContents log = read_log_file(log_path);
  for (const LogRecord& r : log.records) {
    std::string data;
    for (std::uint8_t i = 0; i < r.frame.len; ++i) data += fmt::format("{:02X}", r.frame.data[i]);
    const char dir = r.direction == LogDirection::kRx   ? 'R'
                     : r.direction == LogDirection::kTx ? 'T'
                                                        : 'U';
    fmt::print("record {} {} {} {:X} {} {} {} {}\n", r.line_number, r.t_ns, r.iface, r.frame.id,
               r.frame.flags, r.frame.len, data.empty() ? "-" : data, dir);
  }
  for (const LogLineError& e : log.errors) fmt::print("error {} {}\n", e.line_number, e.message);
  fmt::print("summary {} {} {}\n", log.records.size(), log.malformed_lines, log.skipped_lines);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "write" && argc == 4) return write_log(argv[2], argv[3]);
  if (command == "read" && argc == 3) return read_log_and_print(argv[2]);
  fmt::print(stderr, "usage: {0} write SPEC LOG | {0} read LOG\n", argv[0]);
  return 2;
}
