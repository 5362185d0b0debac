#include "tools/dds/domain_lease.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "tools/dds/dds_error.hpp"

namespace zenith::dds {

DomainLease::DomainLease(dds_domainid_t first, dds_domainid_t last) {
  const std::string dir = "/tmp/zenith-dds-domains";
  ::mkdir(dir.c_str(), 01777);  // shared by every user's runs, like /tmp itself
  for (dds_domainid_t id = first; id <= last; ++id) {
    const std::string path = fmt::format("{}/{}.lock", dir, id);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw DdsError(fmt::format("no free DDS domain in {}..{} (locks in {})", first, last, dir));
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace zenith::dds
