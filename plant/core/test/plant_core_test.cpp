// The plant core at its seams: frames and deadlines in, frames, truth and events out.
#include "plant/core/plant_core.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace zenith::plant {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStartNs = 2'000 * kMs;

struct Frames final : PlantFrameOutput {
  void send(const canopen::EmittedFrame& e) noexcept override { ids.push_back(e.frame.id); }
  int count(std::uint32_t id) const {
    int n = 0;
    for (std::uint32_t i : ids) n += i == id ? 1 : 0;
    return n;
  }
  std::vector<std::uint32_t> ids;
};

struct Truth final : TruthOutput {
  bool publish(TruthSample& t) noexcept override {
    times_ns.push_back(t.t_ns);
    return true;
  }
  bool event(std::int64_t, std::string_view kind, std::string_view, std::string_view,
             std::string_view, double) noexcept override {
    events.emplace_back(kind);
    return true;
  }
  std::vector<std::int64_t> times_ns;
  std::vector<std::string> events;
};

/// Runs the core's own deadlines up to t_ns.
void run_until(PlantCore& core, std::int64_t t_ns) {
  for (std::int64_t d = core.next_deadline_ns(); d <= t_ns; d = core.next_deadline_ns()) {
    core.on_deadline(d);
  }
  core.advance_to(t_ns);
}

TEST(PlantCore, PowerOnBootsEveryNodeAndGivesTheFirstTruth) {
  Frames frames;
  Truth truth;
  PlantCore core(default_plant_setup(), frames, &truth);
  core.start(kStartNs);
  core.power_on();
  for (std::uint32_t id : {1u, 2u, 3u, 0x11u, 0x12u, 0x13u}) {
    EXPECT_EQ(frames.count(0x700 + id), 1) << "node " << id;
  }
  ASSERT_EQ(truth.times_ns.size(), 1u);
  EXPECT_EQ(truth.times_ns[0], kStartNs);
  run_until(core, kStartNs + 50 * kMs);
  EXPECT_EQ(truth.times_ns.size(), 6u) << "one sample per 10 ms";
  EXPECT_EQ(core.stats().physics_steps, 50u);
}

TEST(PlantCore, TimelineDropoutSilencesOneEncoder) {
  PlantSetup setup = default_plant_setup();
  FaultSpec dropout;
  dropout.kind = FaultKind::kDropout;
  dropout.target = {TargetType::kEncoder, 0};
  dropout.start_ns = 10 * kMs;  // relative to the start
  setup.faults.push_back(dropout);
  Frames frames;
  Truth truth;
  PlantCore core(setup, frames, &truth);
  core.start(kStartNs);
  core.power_on();
  can::CanFrame start_all{};
  start_all.id = 0x000;
  start_all.len = 2;
  start_all.data[0] = 0x01;  // NMT start, every node
  core.on_frame({start_all, kStartNs + kMs});
  run_until(core, kStartNs + 200 * kMs);
  EXPECT_LE(frames.count(0x191), 1) << "at most the PDO before the dropout";
  EXPECT_GE(frames.count(0x192), 15);
  EXPECT_EQ(core.encoder_frames()[0], static_cast<std::uint32_t>(frames.count(0x191)));
  ASSERT_EQ(truth.events.size(), 1u);
  EXPECT_EQ(truth.events[0], "fault_start");
  EXPECT_EQ(core.stats().fault_transitions, 1u);
}

TEST(PlantCore, WithoutTruthOutputNothingIsCounted) {
  Frames frames;
  PlantCore core(default_plant_setup(), frames, nullptr);
  core.start(kStartNs);
  core.power_on();
  run_until(core, kStartNs + 30 * kMs);
  EXPECT_EQ(core.stats().truth_samples, 0u);
  EXPECT_EQ(frames.ids.size(), 6u) << "boot-ups only: the nodes stay pre-operational";
}

}  // namespace
}  // namespace zenith::plant
