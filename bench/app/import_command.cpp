#include "bench/app/import_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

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
  // Written beside the destination under a private folder and moved into place only once the
  // case loads: a failed import leaves whatever the user had there as it was.
  std::error_code ec;
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path(), ec);
  const std::filesystem::path staging =
      out.parent_path() / fmt::format(".zenith-import-{}", static_cast<long>(getpid()));
  std::filesystem::remove_all(staging, ec);
  std::filesystem::create_directories(staging, ec);
  const auto fail = [&](const std::string& why) {
    std::fprintf(stderr, "zenith-bench import: %s; %s left as it was\n", why.c_str(),
                 out_case.c_str());
    std::filesystem::remove_all(staging, ec);
    return 2;
  };
  const std::filesystem::path staged_yaml = staging / out.filename();
  const std::filesystem::path staged_csv = staging / csv.filename();
  std::ofstream csv_file(staged_csv);
  csv_file << replay::ephemeris_csv(c);
  csv_file.close();
  std::ofstream yaml(staged_yaml);
  yaml << replay::case_yaml(c, std::filesystem::path(log_path).filename().string(),
                            csv.filename().string());
  yaml.close();
  if (!yaml || !csv_file) return fail(fmt::format("cannot write in {}", staging.string()));
  // The case must load like any other.
  try {
    (void)load_case(staged_yaml);
  } catch (const std::exception& e) {
    return fail(fmt::format("the case made of the log does not load: {}", e.what()));
  }
  std::filesystem::rename(staged_csv, csv, ec);
  if (!ec) std::filesystem::rename(staged_yaml, out, ec);
  if (ec) return fail(fmt::format("cannot move the case into place: {}", ec.message()));
  std::filesystem::remove_all(staging, ec);
  std::printf("zenith-bench import: %s: %zu pointings, %zu fault(s)\n", out_case.c_str(),
              c.ephemeris.size(), c.faults.size());
  for (const auto& f : c.faults)
    std::printf("  %.3f s %s %s: %s\n", f.at_s, f.target.c_str(), f.kind.c_str(),
                f.evidence.c_str());
  for (const auto& n : c.notes) std::printf("  note: %s\n", n.c_str());
  return 0;
}

}  // namespace zenith::bench
