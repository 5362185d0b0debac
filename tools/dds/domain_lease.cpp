#include "tools/dds/domain_lease.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "tools/dds/dds_error.hpp"

namespace zenith::dds {
namespace {

// Cyclone's standard port mapping: participant index i of domain d takes unicast discovery on
// 7400 + 250 d + 10 + 2 i (and data on the next port).
int discovery_port(dds_domainid_t id, int index) {
  return 7400 + 250 * static_cast<int>(id) + 10 + 2 * index;
}

bool port_taken(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool taken =
      ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0 && errno == EADDRINUSE;
  ::close(fd);
  return taken;
}

}  // namespace

bool domain_port_taken(dds_domainid_t id) {
  for (int index = 0; index <= kMaxParticipantIndex; ++index) {
    if (port_taken(discovery_port(id, index))) return true;
  }
  return false;
}

std::string lease_directory() {
  return private_directory(fmt::format("/tmp/zenith-dds-domains-{}", ::geteuid()));
}

std::string private_directory(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    throw DdsError(
        fmt::format("cannot create the DDS domain lock folder {}: {}", dir, std::strerror(errno)));
  }
  // Only a folder of ours that nobody else can write is trusted: in /tmp, anyone could have
  // made it first, or put a symbolic link there.
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) {
    throw DdsError(
        fmt::format("cannot read the DDS domain lock folder {}: {}", dir, std::strerror(errno)));
  }
  if (!S_ISDIR(st.st_mode)) {
    throw DdsError(
        fmt::format("the DDS domain lock folder {} is not a folder (a link?): remove it", dir));
  }
  if (st.st_uid != ::geteuid()) {
    throw DdsError(fmt::format("the DDS domain lock folder {} belongs to uid {}, not to us ({})",
                               dir, st.st_uid, ::geteuid()));
  }
  if ((st.st_mode & 077) != 0) {
    throw DdsError(
        fmt::format("the DDS domain lock folder {} has mode {:04o}: others may write "
                    "it (0700 expected)",
                    dir, st.st_mode & 07777));
  }
  return dir;
}

DomainLease::DomainLease(dds_domainid_t first, dds_domainid_t last) {
  const std::string dir = lease_directory();
  int in_use = 0;
  for (dds_domainid_t id = first; id <= last; ++id) {
    const std::string path = fmt::format("{}/{}.lock", dir, id);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      continue;
    }
    if (domain_port_taken(id)) {  // used by someone who holds no lease of ours
      ++in_use;
      ::close(fd);
      continue;
    }
    id_ = id;
    fd_ = fd;
    return;
  }
  throw DdsError(fmt::format("no free DDS domain in {}..{} (locks in {}; {} in use without one)",
                             first, last, dir, in_use));
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace zenith::dds
