// A session's end with real processes: once the controller has left the bus, the plant ends on
// its own, whatever the controller's DDS goodbyes take.
#include "bench/run/case_session.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "bench/app/process_configs.hpp"
#include "bench/cases/case_loader.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/testing/test_dir.hpp"

namespace zenith::bench {
namespace {

TEST(CaseSessionEnd, ThePlantEndsWhileTheControllerIsStillSayingGoodbye) {
  const std::filesystem::path dir = zenith::testing::fresh_test_dir("zenith_bench_session");
  std::ofstream(dir / "case.yaml") << "name: session-end\n"
                                      "description: the plant ends on its own\n"
                                      "duration_s: 2\n"
                                      "trajectory: {kind: hold, az_deg: 90, el_deg: 60}\n";
  const TestCase c = load_case(dir / "case.yaml");
  std::ofstream(dir / "plant.yaml") << plant_config_yaml(c);
  const dds::DomainLease lease;
  SessionOptions so;
  so.time = TimeMode::kVirtual;
  so.bus = "sim";
  so.controller_path = ZENITH_ACU_PATH;
  so.plant_path = ZENITH_PLANT_PATH;
  so.canbus_path = ZENITH_CANBUS_PATH;
  so.dir = dir;
  so.dds_domain = lease.id();

  CaseSession s(c, so);
  s.run_until(2'000'000'000);
  s.finish();
  s.begin_shutdown();
  // Held where it is, off the bus: it cannot exit. The plant, blocked in virtual time, must still
  // see its stop: nobody on the bus may hold the clock any more.
  const pid_t controller = s.controller_pid();
  ASSERT_GT(controller, 0);
  ASSERT_EQ(::kill(controller, SIGSTOP), 0);
  std::string ended;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (ended.find("zenith-plant ended") == std::string::npos &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ended = s.ended_children("after its stop");
  }
  ::kill(controller, SIGCONT);
  EXPECT_NE(ended.find("zenith-plant ended"), std::string::npos)
      << "the plant had not ended 20 s after it was told to stop: " << ended;
  EXPECT_NE(ended.find("exit status 0"), std::string::npos) << ended;
}

}  // namespace
}  // namespace zenith::bench
