#include "bench/run/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

namespace zenith::bench {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  temp_ = path_;
  temp_ += fmt::format(".partial-{}", ::getpid());
  file_ = std::fopen(temp_.c_str(), "w");
  if (file_ == nullptr) {
    throw WriteError(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
}

AtomicFile::~AtomicFile() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void AtomicFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw WriteError(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
}

void AtomicFile::commit() {
  // A write error may show only at the flush (the buffer) or the close (a delayed allocation).
  bool failed = std::ferror(file_) != 0 || std::fflush(file_) != 0;
  int error = failed ? errno : 0;
  if (std::fclose(file_) != 0 && !failed) {
    failed = true;
    error = errno;
  }
  file_ = nullptr;
  std::string why;
  if (failed) {
    why = std::strerror(error != 0 ? error : EIO);
  } else {
    std::error_code ec;
    std::filesystem::rename(temp_, path_, ec);
    if (ec) why = ec.message();
  }
  if (!why.empty()) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
    throw WriteError(fmt::format("cannot write {}: {}", path_.string(), why));
  }
}

void create_out_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw WriteError(fmt::format("{} exists and is not a folder", dir.string()));
  }
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw WriteError(fmt::format("cannot create the folder {}: {}", dir.string(), ec.message()));
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

}  // namespace zenith::bench
