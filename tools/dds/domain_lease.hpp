// A DDS domain id of one's own on this machine. Bench runs and tests that start processes each
// need a domain no other run uses at the same time, or their samples would cross (DESIGN.md §6);
// picking one from the pid alone collides now and then under `ctest -j`. A lease is an exclusive
// flock on /tmp/zenith-dds-domains-UID/<id>.lock (a folder per user, mode 0700, its owner
// checked, lock files opened without following links), held while the object lives and
// released by the kernel if the process dies. A domain with any participant's discovery port
// already bound is skipped: another user's run, a process without a lease, or the children of a
// run that died and took its lease along (they outlive it by the seconds their shutdown takes,
// and a new run in their domain would match their writers).
#pragma once

#include <dds/dds.h>

#include <string>

namespace zenith::dds {

/// The highest participant index the configuration admits (MaxAutoParticipantIndex in
/// cyclonedds-loopback.xml; a test holds the two equal).
inline constexpr int kMaxParticipantIndex = 60;

/// Whether a socket on loopback holds the unicast discovery port of any participant index
/// (0..kMaxParticipantIndex) of domain `id`: some process is in that domain.
bool domain_port_taken(dds_domainid_t id);

/// This user's lock folder (/tmp/zenith-dds-domains-UID) through private_directory.
std::string lease_directory();

/// `dir`, created 0700 if missing. Throws DdsError when it is not a folder (a link, a file) of
/// ours that only we can write.
std::string private_directory(const std::string& dir);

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
