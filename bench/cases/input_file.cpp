#include "bench/cases/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

FileIdentity identity_of(const struct stat& st) {
  return {st.st_dev, st.st_ino, static_cast<std::uint64_t>(st.st_size),
          static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec};
}

}  // namespace

std::string_view file_kind(unsigned mode) noexcept {
  switch (mode & S_IFMT) {
    case S_IFREG:
      return "a regular file";
    case S_IFDIR:
      return "a directory";
    case S_IFIFO:
      return "a FIFO";
    case S_IFCHR:
      return "a character device";
    case S_IFBLK:
      return "a block device";
    case S_IFSOCK:
      return "a socket";
    default:
      return "not a file";
  }
}

InputFile::InputFile(const std::filesystem::path& path, std::string_view what)
    : path_(path), what_(what) {
  const auto fail = [&](std::string_view why) {
    throw config::ConfigError(fmt::format("{}: cannot read the {}: {}", path.string(), what, why));
  };
  const auto not_regular = [&](unsigned mode) {
    fail(fmt::format("it is {}, not a regular file", file_kind(mode)));
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) not_regular(st.st_mode);
  // O_NONBLOCK: should the path have become a FIFO since, open() returns instead of waiting.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd_ < 0) fail(std::strerror(errno));
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    const unsigned mode = st.st_mode;
    ::close(fd_);
    fd_ = -1;
    not_regular(mode);
  }
  // A regular file never blocks; blocking reads then behave as everywhere else.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  identity_ = identity_of(st);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

InputFile::InputFile(InputFile&& other) noexcept
    : path_(std::move(other.path_)),
      what_(std::move(other.what_)),
      fd_(other.fd_),
      identity_(other.identity_) {
  other.fd_ = -1;
}

std::size_t InputFile::read(char* buffer, std::size_t n) {
  for (;;) {
    const ssize_t got = ::read(fd_, buffer, n);
    if (got >= 0) return static_cast<std::size_t>(got);
    if (errno == EINTR) continue;
    throw config::ConfigError(
        fmt::format("{}: cannot read the {}: {}", path_.string(), what_, std::strerror(errno)));
  }
}

std::string read_input_file(const std::filesystem::path& path, std::string_view what,
                            std::size_t max_bytes) {
  InputFile file(path, what);
  if (file.identity().size_bytes > max_bytes) {
    throw config::ConfigError(fmt::format("{}: cannot read the {}: {} bytes, more than {}",
                                          path.string(), what, file.identity().size_bytes,
                                          max_bytes));
  }
  std::string text(static_cast<std::size_t>(file.identity().size_bytes), '\0');
  std::size_t have = 0;
  for (;;) {
    if (have == text.size()) {
      // The file may have grown since fstat: read on, within the bound.
      if (text.size() >= max_bytes + 1) break;
      text.resize(std::min(max_bytes + 1, text.size() + 65536));
    }
    const std::size_t got = file.read(text.data() + have, text.size() - have);
    if (got == 0) break;
    have += got;
  }
  if (have > max_bytes) {
    throw config::ConfigError(
        fmt::format("{}: cannot read the {}: more than {} bytes", path.string(), what, max_bytes));
  }
  text.resize(have);
  return text;
}

}  // namespace zenith::bench
