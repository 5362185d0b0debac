#include "bench/app/import_command.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>

#include "bench/cases/case_bounds.hpp"
#include "bench/cases/case_loader.hpp"
#include "bench/cases/input_file.hpp"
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

int refuse(const std::string& why) {
  std::fprintf(stderr, "zenith-bench import: %s\n", why.c_str());
  return 2;
}

// Why `path` may not be written: it exists and `force` is not given, or it is no regular file.
std::optional<std::string> cannot_replace(const std::filesystem::path& path, bool force) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;  // not there: written new
  if (!S_ISREG(st.st_mode)) {
    return fmt::format("{} exists and is {}: not replaced", path.string(), file_kind(st.st_mode));
  }
  if (force) return std::nullopt;
  return fmt::format("{} exists: give --force to replace it", path.string());
}

// Written and flushed to the disk, so that a rename of it never exposes a partial file.
bool write_durably(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const bool ok = done == text.size() && ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

// Renames `from` to `to`; without `replace`, fails (EEXIST) rather than replace what appeared
// there meanwhile. Atomic either way: `to` is the old file or the new one, never a part.
bool move_into_place(const std::filesystem::path& from, const std::filesystem::path& to,
                     bool replace) {
  if (replace) return ::rename(from.c_str(), to.c_str()) == 0;
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) {
    return true;
  }
  if (errno != EINVAL && errno != ENOSYS) return false;
  // A file system without RENAME_NOREPLACE: a hard link does not replace either.
  if (::link(from.c_str(), to.c_str()) != 0) return false;
  ::unlink(from.c_str());
  return true;
}

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

std::string plant_nodes(const can::NodeMap& nodes) {
  return fmt::format("drives 0x{:02X} 0x{:02X} 0x{:02X}, encoders 0x{:02X} 0x{:02X} 0x{:02X}",
                     nodes.drive_nodes[0], nodes.drive_nodes[1], nodes.drive_nodes[2],
                     nodes.encoder_nodes[0], nodes.encoder_nodes[1], nodes.encoder_nodes[2]);
}

}  // namespace

int import_command(const ImportOptions& o) {
  const std::filesystem::path out(o.out_case);
  if (!out.has_filename()) return refuse(fmt::format("--out {}: not a file name", o.out_case));
  const std::filesystem::path csv = out.parent_path() / (out.stem().string() + ".csv");
  // Nothing is read or written when the destination is taken.
  for (const auto& path : {out, csv}) {
    if (const auto why = cannot_replace(path, o.force)) return refuse(*why);
  }
  replay::RecordedLog log;
  try {
    log = replay::load_log(o.log);
    if (!o.interface.empty()) replay::keep_interface(log, o.interface);
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  for (const auto& e : log.errors) {
    std::fprintf(stderr, "zenith-bench import: %s:%zu: %s (skipped)\n", o.log.c_str(),
                 e.line_number, e.message.c_str());
  }
  // A log of another bus makes no case of this antenna (it would be an empty hold).
  if (log.plant_frames == 0) {
    return refuse(fmt::format(
        "{}: none of the plant's nodes ({}, the default node map) sends in it ({} frames, {} of "
        "unknown identifiers, {} of the controller): a log of another bus? Nothing written",
        o.log, plant_nodes(can::kDefaultNodeMap), log.frames.size(), log.unknown_frames,
        log.controller_frames));
  }
  const double span_s = static_cast<double>(log.frames.back().t_ns) * 1e-9;
  if (span_s > kMaxCaseDurationS) {
    return refuse(
        fmt::format("{}: {:.1f} s of log, more than a case may last ({} s; "
                    "docs/test-cases.md, \"Bounds\"). Nothing written",
                    o.log, span_s, kMaxCaseDurationS));
  }
  const replay::ImportedCase c = replay::import_log(log, case_name(out));

  // Written in a private folder beside the destination and moved into place only once the case
  // loads: a failed import leaves whatever the user had there as it was.
  std::error_code ec;
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path(), ec);
  std::string pattern = (out.parent_path() / ".zenith-import-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    return refuse(fmt::format("cannot make a folder beside {}: {}; {} left as it was", o.out_case,
                              std::strerror(errno), o.out_case));
  }
  const std::filesystem::path staging(pattern);
  const auto fail = [&](const std::string& why) {
    std::filesystem::remove_all(staging, ec);
    return refuse(fmt::format("{}; {} left as it was", why, o.out_case));
  };
  const std::filesystem::path staged_yaml = staging / out.filename();
  const std::filesystem::path staged_csv = staging / csv.filename();
  if (!write_durably(staged_csv, replay::ephemeris_csv(c)) ||
      !write_durably(staged_yaml,
                     replay::case_yaml(c, std::filesystem::path(o.log).filename().string(),
                                       csv.filename().string()))) {
    return fail(fmt::format("cannot write in {}: {}", staging.string(), std::strerror(errno)));
  }
  // The case must load like any other.
  try {
    (void)load_case(staged_yaml);
  } catch (const std::exception& e) {
    return fail(fmt::format("the case made of the log does not load: {}", e.what()));
  }
  // The table first, then the case: each rename is atomic, and the case, the commit, comes last.
  const bool csv_was_there = std::filesystem::exists(csv, ec);
  if (!move_into_place(staged_csv, csv, o.force)) {
    return fail(fmt::format("cannot move {} into place: {}", csv.string(), std::strerror(errno)));
  }
  if (!move_into_place(staged_yaml, out, o.force)) {
    const std::string why = std::strerror(errno);
    if (!csv_was_there) std::filesystem::remove(csv, ec);
    return fail(fmt::format("cannot move {} into place: {}", out.string(), why));
  }
  sync_directory(out.parent_path());
  std::filesystem::remove_all(staging, ec);
  std::printf("zenith-bench import: %s: %zu pointings, %zu fault(s)\n", o.out_case.c_str(),
              c.ephemeris.size(), c.faults.size());
  for (const auto& f : c.faults)
    std::printf("  %.3f s %s %s: %s\n", f.at_s, f.target.c_str(), f.kind.c_str(),
                f.evidence.c_str());
  for (const auto& n : c.notes) std::printf("  note: %s\n", n.c_str());
  return 0;
}

}  // namespace zenith::bench
