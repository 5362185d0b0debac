// Test helper: publishes COUNT Ping samples on TOPIC in DOMAIN once a reader has matched, then
// waits for their acknowledgement. Exit 0 on success, 3 on any failure (with the reason).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "dds_test_types.h"
#include "tools/dds/async_writer.hpp"
#include "tools/dds/entity.hpp"

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: zenith-dds-test-publisher DOMAIN TOPIC COUNT [batched]\n");
    return 2;
  }
  try {
    namespace zd = zenith::dds;
    // "batched": Cyclone's WriteBatch, and the writer's thread woken per 10 samples.
    const bool batched = argc == 5 && std::string(argv[4]) == "batched";
    zd::set_write_batching(batched);
    zd::Participant participant(static_cast<dds_domainid_t>(std::atoi(argv[1])));
    const auto qos = zd::reliable_stream_qos();
    zd::Entity writer = zd::make_writer(participant, zenith_ddstest_Ping_desc, argv[2], qos.get());
    if (!zd::wait_for_matches(writer.get(), 1, std::chrono::seconds(20))) {
      std::fprintf(stderr, "publisher: no reader matched within 20 s\n");
      return 3;
    }
    const long count = std::atol(argv[3]);
    {
      zd::AsyncWriter<zenith_ddstest_Ping> async(writer.get(), 1024, zd::DrainMode::kThread,
                                                 batched ? 10 : 1);
      for (long i = 0; i < count; ++i) {
        zenith_ddstest_Ping ping{};
        ping.seq = static_cast<unsigned long long>(i);
        ping.t_ns = i * 10'000'000LL;
        ping.value[0] = static_cast<double>(i) * 0.5;
        std::snprintf(ping.name, sizeof ping.name, "child");
        while (!async.publish(ping)) std::this_thread::yield();  // test only: never drop
      }
      if (!async.flush(std::chrono::seconds(20))) {
        std::fprintf(stderr, "publisher: samples not acknowledged within 20 s\n");
        return 3;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "publisher: %s\n", e.what());
    return 3;
  }
}
