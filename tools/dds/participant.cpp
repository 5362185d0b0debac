#include "tools/dds/participant.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "tools/dds/dds_error.hpp"
#include "tools/dds/loopback_only.hpp"

namespace zenith::dds {

dds_entity_t check(dds_entity_t entity_or_rc, const std::string& what) {
  if (entity_or_rc < 0) {
    throw DdsError(fmt::format("{}: {}", what, dds_strretcode(entity_or_rc)));
  }
  return entity_or_rc;
}

std::string config_path() {
  if (const char* env = std::getenv("ZENITH_DDS_CONFIG"); env != nullptr && *env != '\0') {
    return env;
  }
  return ZENITH_DDS_DEFAULT_CONFIG;
}

namespace {

std::atomic<bool> g_write_batching{false};

}  // namespace

void set_write_batching(bool on) noexcept { g_write_batching.store(on); }

namespace {

// A domain can be created once per process; participants in the same process share it. The
// registry keeps it alive while any of our participants uses it.
struct DomainRegistry {
  std::mutex mutex;
  std::map<dds_domainid_t, std::pair<dds_entity_t, int>> domains;  // id -> (domain, users)
};

DomainRegistry& registry() {
  static DomainRegistry instance;
  return instance;
}

void acquire_domain(dds_domainid_t id, const std::string& config_file) {
  auto& reg = registry();
  std::lock_guard lock(reg.mutex);
  auto it = reg.domains.find(id);
  if (it != reg.domains.end()) {
    ++it->second.second;
    return;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(config_file, ec)) {
    throw DdsError(
        fmt::format("DDS domain {}: configuration file {} does not exist", id, config_file));
  }
  std::string uri = "file://" + config_file;
  // Cyclone merges the configurations of a comma-separated list, later ones on top.
  if (g_write_batching.load())
    uri += R"(,<CycloneDDS><Domain Id="any"><Internal><WriteBatch>true</WriteBatch></Internal>)"
           R"(</Domain></CycloneDDS>)";
  const dds_entity_t domain = dds_create_domain(id, uri.c_str());
  check(domain, fmt::format("DDS domain {} with configuration {}", id, config_file));
  reg.domains.emplace(id, std::make_pair(domain, 1));
}

void release_domain(dds_domainid_t id) {
  auto& reg = registry();
  std::lock_guard lock(reg.mutex);
  auto it = reg.domains.find(id);
  if (it == reg.domains.end()) return;
  if (--it->second.second == 0) {
    dds_delete(it->second.first);
    reg.domains.erase(it);
  }
}

}  // namespace

Participant::Participant(dds_domainid_t domain_id, const std::string& config_file)
    : domain_id_(domain_id) {
  if (domain_id > kMaxDomainId) {
    throw DdsError(fmt::format("DDS domain {}: the id must be 0..{} (UDP port mapping)", domain_id,
                               kMaxDomainId));
  }
  acquire_domain(domain_id, config_file);
  participant_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    release_domain(domain_id);
    check(participant_, fmt::format("DDS participant in domain {}", domain_id));
  }
  // Cyclone has opened the domain's sockets (on its first participant): loopback only.
  try {
    confine_sockets_to_loopback();
  } catch (const DdsError&) {
    dds_delete(participant_);
    release_domain(domain_id);
    throw;
  }
}

Participant::~Participant() {
  dds_delete(participant_);
  release_domain(domain_id_);
}

dds_entity_t Participant::topic(const dds_topic_descriptor_t& type, const char* name) {
  return check(dds_create_topic(participant_, &type, name, nullptr, nullptr),
               fmt::format("DDS topic {} in domain {}", name, domain_id_));
}

}  // namespace zenith::dds
