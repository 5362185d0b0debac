#include "tools/dds/entity.hpp"

#include <fmt/format.h>

#include <cstring>
#include <thread>

namespace zenith::dds {

Entity make_writer(Participant& participant, const dds_topic_descriptor_t& type, const char* name,
                   const dds_qos_t* qos) {
  const dds_entity_t topic = participant.topic(type, name);
  return Entity(check(dds_create_writer(participant.handle(), topic, qos, nullptr),
                      fmt::format("DDS writer on {} in domain {}", name, participant.domain_id())));
}

Entity make_reader(Participant& participant, const dds_topic_descriptor_t& type, const char* name,
                   const dds_qos_t* qos) {
  const dds_entity_t topic = participant.topic(type, name);
  return Entity(check(dds_create_reader(participant.handle(), topic, qos, nullptr),
                      fmt::format("DDS reader on {} in domain {}", name, participant.domain_id())));
}

int matched_count(dds_entity_t reader_or_writer) noexcept {
  dds_publication_matched_status_t pub{};
  if (dds_get_publication_matched_status(reader_or_writer, &pub) == DDS_RETCODE_OK) {
    return static_cast<int>(pub.current_count);
  }
  dds_subscription_matched_status_t sub{};
  if (dds_get_subscription_matched_status(reader_or_writer, &sub) == DDS_RETCODE_OK) {
    return static_cast<int>(sub.current_count);
  }
  return -1;
}

bool wait_for_matches(dds_entity_t reader_or_writer, int count, std::chrono::milliseconds timeout,
                      StopCheck stop) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched_count(reader_or_writer) < count) {
    if (std::chrono::steady_clock::now() >= deadline || (stop != nullptr && stop())) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

bool wait_for_writer_on(Participant& participant, const char* topic,
                        std::chrono::milliseconds timeout) {
  const Entity publications(check(
      dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      fmt::format("DDS reader of the publications in domain {}", participant.domain_id())));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    void* samples[8] = {};
    dds_sample_info_t infos[8];
    const int n = dds_take(publications.get(), samples, infos, 8, 8);
    bool seen = false;
    for (int i = 0; i < n; ++i) {
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      seen = seen || (infos[i].valid_data && std::strcmp(ep->topic_name, topic) == 0);
    }
    if (n > 0) dds_return_loan(publications.get(), samples, n);
    if (seen) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace zenith::dds
