// A DomainParticipant on Zenith's loopback-only Cyclone configuration (DESIGN.md §6).
//
// Every process and test creates its participants through this class, never with
// dds_create_participant directly: the domain is created from tools/dds/cyclonedds-loopback.xml
// (or the file named by ZENITH_DDS_CONFIG), so no Zenith traffic can leave the host whatever
// CYCLONEDDS_URI says. Each bench case runs in its own domain id.
#pragma once

#include <dds/dds.h>

#include <string>

namespace zenith::dds {

/// Highest domain id Cyclone accepts with the standard port mapping (7400 + 250 * id < 65536).
inline constexpr dds_domainid_t kMaxDomainId = 232;

/// The configuration file: $ZENITH_DDS_CONFIG when set, else the repository's
/// tools/dds/cyclonedds-loopback.xml (its absolute path is compiled in).
std::string config_path();

/// Process-wide, before the process's first participant on a domain: Cyclone's WriteBatch
/// (one RTPS message, one system call on each side, for what a writer wrote between two
/// flushes). dds_write then keeps samples until dds_write_flush: AsyncWriter flushes after
/// each drain, so its batches (its wake_batch) cross in one message instead of one per
/// sample. For processes whose writers all flush (the plant's and the ACU's in virtual time).
void set_write_batching(bool on) noexcept;

class Participant {
 public:
  /// Throws DdsError naming the domain and the cause (bad id, missing config file, Cyclone
  /// refusing the configuration).
  explicit Participant(dds_domainid_t domain_id, const std::string& config_file = config_path());
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const noexcept { return participant_; }
  dds_domainid_t domain_id() const noexcept { return domain_id_; }

  /// Creates (or finds) a topic of the given IDL type. Throws DdsError.
  dds_entity_t topic(const dds_topic_descriptor_t& type, const char* name);

 private:
  dds_domainid_t domain_id_;
  dds_entity_t participant_ = 0;
};

}  // namespace zenith::dds
