#include "bench/app/import_command.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bench/cases/case_loader.hpp"
#include "bench/replay/log_import.hpp"

namespace zenith::bench {
namespace {

// A case name from the output file's stem: [a-z0-9-]+.
std::string case_name(const std::filesystem::path& out) {
  std::string n;
  for (const char ch : out.stem().string()) {
    const auto c = static_cast<unsigned char>(ch);
    n += std::isalnum(c) ? static_cast<char>(std::tolower(c)) : '-';
  }
  return n.empty() ? "imported" : n;
}

}  // namespace

int import_command(const std::string& log_path, const std::string& out_case,
                   const std::string& interface) {
  replay::RecordedLog log;
  try {
    log = replay::load_log(log_path);
    if (!interface.empty()) replay::keep_interface(log, interface);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-bench import: %s\n", e.what());
    return 2;
  }
  for (const auto& e : log.errors) {
    std::fprintf(stderr, "zenith-bench import: %s:%zu: %s (skipped)\n", log_path.c_str(),
                 e.line_number, e.message.c_str());
  }
  const std::filesystem::path out(out_case);
  const replay::ImportedCase c = replay::import_log(log, case_name(out));
  const std::filesystem::path csv = out.parent_path() / (out.stem().string() + ".csv");
  std::error_code ec;
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path(), ec);
  std::ofstream(csv) << replay::ephemeris_csv(c);
  std::ofstream yaml(out);
  yaml << replay::case_yaml(c, std::filesystem::path(log_path).filename().string(),
                            csv.filename().string());
  yaml.close();
  if (!yaml) {
    std::fprintf(stderr, "zenith-bench import: cannot write %s\n", out_case.c_str());
    return 2;
  }
  std::printf("zenith-bench import: %s: %zu pointings, %zu fault(s)\n", out_case.c_str(),
              c.ephemeris.size(), c.faults.size());
  for (const auto& f : c.faults)
    std::printf("  %.3f s %s %s: %s\n", f.at_s, f.target.c_str(), f.kind.c_str(),
                f.evidence.c_str());
  for (const auto& n : c.notes) std::printf("  note: %s\n", n.c_str());
  // The case must load like any other.
  try {
    (void)load_case(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-bench import: the case written does not load: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace zenith::bench
