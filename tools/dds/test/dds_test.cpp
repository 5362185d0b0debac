// The DDS layer on Zenith's loopback configuration: participants, a reliable stream in one
// process and between two, the non-blocking writer's accounting, and clear set-up errors.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds_test_types.h"
#include "tools/dds/async_writer.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/dds/entity.hpp"

extern char** environ;

namespace zd = zenith::dds;
using Ping = zenith_ddstest_Ping;

namespace {

// CTest runs test cases as parallel processes: each leases its own domain for its lifetime.
dds_domainid_t test_domain() {
  static const zd::DomainLease lease;
  return lease.id();
}

Ping make_ping(unsigned long long seq) {
  Ping p{};
  p.seq = seq;
  p.t_ns = static_cast<long long>(seq) * 1000;
  p.value[2] = static_cast<double>(seq);
  return p;
}

}  // namespace

TEST(DdsConfig, DefaultFileKeepsTrafficOnLoopbackWithoutMulticast) {
  std::ifstream in(zd::config_path());
  ASSERT_TRUE(in) << zd::config_path();
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  EXPECT_NE(xml.find("<NetworkInterface address=\"127.0.0.1\""), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>"), std::string::npos);
}

TEST(DdsConfig, EnvironmentOverridesTheFile) {
  setenv("ZENITH_DDS_CONFIG", "/nonexistent/zenith.xml", 1);
  EXPECT_EQ(zd::config_path(), "/nonexistent/zenith.xml");
  try {
    zd::Participant p(test_domain());
    FAIL() << "a missing configuration file must be refused";
  } catch (const zd::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/zenith.xml"), std::string::npos) << e.what();
  }
  unsetenv("ZENITH_DDS_CONFIG");
}

TEST(DdsParticipant, RefusesADomainIdOutsideThePortMapping) {
  try {
    zd::Participant p(300);
    FAIL() << "domain 300 must be refused";
  } catch (const zd::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("0..232"), std::string::npos) << e.what();
  }
}

TEST(DdsStream, EverySampleArrivesInOrderWithinOneProcess) {
  zd::Participant pub(test_domain());
  zd::Participant sub(test_domain());  // a second participant shares the process's domain
  const auto qos = zd::reliable_stream_qos();
  zd::Reader<Ping> reader(sub, zenith_ddstest_Ping_desc, "ping", qos.get());
  zd::Entity writer = zd::make_writer(pub, zenith_ddstest_Ping_desc, "ping", qos.get());
  ASSERT_TRUE(zd::wait_for_matches(writer.get(), 1, std::chrono::seconds(10)));

  constexpr unsigned long long kCount = 2000;
  std::vector<Ping> got;
  {
    zd::AsyncWriter<Ping> async(writer.get(), 4096);
    for (unsigned long long i = 0; i < kCount; ++i) ASSERT_TRUE(async.publish(make_ping(i)));
    ASSERT_TRUE(async.flush(std::chrono::seconds(10)));
    EXPECT_EQ(async.stats().written, kCount);
    EXPECT_EQ(async.stats().dropped_full, 0u);
  }
  while (got.size() < kCount && reader.wait(std::chrono::seconds(5))) reader.take(got);
  ASSERT_EQ(got.size(), kCount);
  for (unsigned long long i = 0; i < kCount; ++i) {
    ASSERT_EQ(got[i].seq, i);
    ASSERT_EQ(got[i].value[2], static_cast<double>(i));
  }
  EXPECT_EQ(reader.samples_lost(), 0u);
}

TEST(DdsAsyncWriter, AFullRingRefusesAndCountsInsteadOfBlocking) {
  zd::Participant pub(test_domain());
  const auto qos = zd::reliable_stream_qos();
  zd::Entity writer = zd::make_writer(pub, zenith_ddstest_Ping_desc, "ring", qos.get());
  zd::AsyncWriter<Ping> async(writer.get(), 6, zd::DrainMode::kManual);
  ASSERT_EQ(async.capacity(), 8u);
  int accepted = 0;
  for (int i = 0; i < 11; ++i) accepted += async.publish(make_ping(static_cast<unsigned>(i)));
  EXPECT_EQ(accepted, 8);
  EXPECT_EQ(async.stats().dropped_full, 3u);
  EXPECT_EQ(async.drain(), 8u);
  EXPECT_EQ(async.stats().written, 8u);
  EXPECT_TRUE(async.publish(make_ping(99)));  // room again after the drain
  EXPECT_EQ(async.stats().published, 9u);
}

// A reader that takes nothing and has room for four samples stands for one that stopped
// acknowledging (its process killed, its lease not yet ended): each write then waits out the
// writer's max_blocking_time. finish() gives up on the rest at its timeout, and counts it.
TEST(DdsAsyncWriter, FinishAbandonsWhatAStalledReaderWillNotTakeAndCountsIt) {
  zd::Participant pub(test_domain());
  zd::Participant sub(test_domain());
  const auto writer_qos = zd::reliable_stream_qos(20);
  const auto reader_qos = zd::reliable_stream_qos();
  dds_qset_resource_limits(reader_qos.get(), 4, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  zd::Reader<Ping> stalled(sub, zenith_ddstest_Ping_desc, "stalled", reader_qos.get());
  zd::Entity writer = zd::make_writer(pub, zenith_ddstest_Ping_desc, "stalled", writer_qos.get());
  ASSERT_TRUE(zd::wait_for_matches(writer.get(), 1, std::chrono::seconds(10)));

  constexpr std::uint64_t kCount = 2000;
  zd::AsyncWriter<Ping> async(writer.get(), 4096);
  for (std::uint64_t i = 0; i < kCount; ++i) ASSERT_TRUE(async.publish(make_ping(i)));
  EXPECT_FALSE(async.finish(std::chrono::milliseconds(200)));
  const zd::AsyncWriterStats s = async.stats();
  EXPECT_GT(s.abandoned, 0u);
  EXPECT_EQ(s.written + s.write_errors + s.abandoned, kCount) << "every sample accounted for";
  EXPECT_TRUE(async.publish(make_ping(kCount)));  // what comes after is abandoned too
}

TEST(DdsAsyncWriter, ABatchIsWrittenInOneRoundAndAShortOneStillGoesOut) {
  zd::Participant pub(test_domain());
  const auto qos = zd::reliable_stream_qos();
  zd::Entity writer = zd::make_writer(pub, zenith_ddstest_Ping_desc, "batch", qos.get());
  zd::AsyncWriter<Ping> async(writer.get(), 256, zd::DrainMode::kThread, 10);
  ASSERT_EQ(async.wake_batch(), 10u);
  const auto written_soon = [&](std::uint64_t n) {
    for (int i = 0; i < 1000 && async.stats().written < n; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return async.stats().written;
  };
  // A hundred samples at once: one round per batch of ten, not one per sample (a round may
  // also end on the 5 ms timer on a slow machine, hence the margin).
  for (unsigned i = 0; i < 100; ++i) ASSERT_TRUE(async.publish(make_ping(i)));
  EXPECT_EQ(written_soon(100), 100u);
  EXPECT_LE(async.stats().drains, 50u) << "the thread woke for single samples";
  // Three samples, short of a batch, go out on the timer: a stalled run keeps nothing back.
  for (unsigned i = 100; i < 103; ++i) ASSERT_TRUE(async.publish(make_ping(i)));
  EXPECT_EQ(written_soon(103), 103u);
  ASSERT_TRUE(async.publish(make_ping(103)));
  EXPECT_TRUE(async.flush(std::chrono::seconds(5)));
  EXPECT_EQ(async.stats().written, 104u);
  EXPECT_EQ(async.stats().dropped_full, 0u);
}

TEST(DdsAsyncWriter, ABatchLargerThanTheRingIsCutToIt) {
  zd::Participant pub(test_domain());
  const auto qos = zd::reliable_stream_qos();
  zd::Entity writer = zd::make_writer(pub, zenith_ddstest_Ping_desc, "cut", qos.get());
  const zd::AsyncWriter<Ping> async(writer.get(), 8, zd::DrainMode::kThread, 100);
  EXPECT_EQ(async.wake_batch(), 4u);  // half the ring: the thread works before it fills
}

// Every sample, in order, from a publisher in another process; with `batched`, one that
// uses Cyclone's WriteBatch (set_write_batching), whose samples wait for the AsyncWriter's
// flush after each batch of ten.
static void samples_cross_processes(const char* mode) {
  const dds_domainid_t domain = test_domain();
  zd::Participant sub(domain);
  const auto qos = zd::reliable_stream_qos();
  zd::Reader<Ping> reader(sub, zenith_ddstest_Ping_desc, "cross", qos.get());

  const std::string domain_arg = std::to_string(domain);
  const char* argv[] = {
      ZENITH_DDS_TEST_PUBLISHER, domain_arg.c_str(), "cross", "500", mode, nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, const_cast<char**>(argv), environ), 0);

  std::vector<Ping> got;
  while (got.size() < 500 && reader.wait(std::chrono::seconds(20))) reader.take(got);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ASSERT_EQ(got.size(), 500u);
  for (unsigned long long i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].seq, i);
    ASSERT_STREQ(got[i].name, "child");
  }
}

TEST(DdsStream, SamplesCrossProcessesOnLoopback) { samples_cross_processes(nullptr); }

TEST(DdsStream, BatchedSamplesCrossProcessesOnLoopback) { samples_cross_processes("batched"); }

TEST(DomainLease, LeasesAreExclusiveUntilReleased) {
  std::optional<zd::DomainLease> a(std::in_place, 201, 203);
  const zd::DomainLease b(201, 203);
  EXPECT_NE(a->id(), b.id());
  const dds_domainid_t freed = a->id();
  a.reset();
  const zd::DomainLease c(freed, freed);
  EXPECT_EQ(c.id(), freed);
  EXPECT_THROW(zd::DomainLease(b.id(), b.id()), zd::DdsError) << "taken";
}

// A domain's lease dies with the process that held it, not with the children it started in
// that domain: a participant at any index still bound makes the domain taken.
TEST(DomainLease, ADomainWithAnyParticipantStillBoundIsSkipped) {
  std::optional<zd::DomainLease> a(std::in_place, 224, 226);
  const dds_domainid_t id = a->id();
  a.reset();
  for (const int index : {1, 7, zd::kMaxParticipantIndex}) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(7400 + 250 * id + 10 + 2 * index));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0) << index;
    EXPECT_TRUE(zd::domain_port_taken(id)) << "participant index " << index;
    {
      const zd::DomainLease b(224, 226);
      EXPECT_NE(b.id(), id) << "participant index " << index;
    }
    ::close(fd);
  }
  EXPECT_FALSE(zd::domain_port_taken(id));
  EXPECT_EQ(zd::DomainLease(id, id).id(), id);
}

TEST(DomainLease, TheParticipantIndexLimitIsTheConfigurations) {
  std::ifstream in(zd::config_path());
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find(fmt::format("<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>",
                                        zd::kMaxParticipantIndex)),
            std::string::npos)
      << zd::config_path();
}
