// A DDS domain id of one's own on this machine. Bench runs and tests that start processes each
// need a domain no other run uses at the same time, or their samples would cross (DESIGN.md §6);
// picking one from the pid alone collides now and then under `ctest -j`. A lease is an exclusive
// flock on /tmp/zenith-dds-domains/<id>.lock, held while the object lives and released by the
// kernel if the process dies.
#pragma once

#include <dds/dds.h>

namespace zenith::dds {

class DomainLease {
 public:
  /// The first free id in [first, last]. Throws DdsError when all are taken.
  explicit DomainLease(dds_domainid_t first = 1, dds_domainid_t last = 200);
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

  dds_domainid_t id() const noexcept { return id_; }

 private:
  dds_domainid_t id_ = 0;
  int fd_ = -1;
};

}  // namespace zenith::dds
