// The bus's arbitration rules, one table: candidates, fault rules and bus time in; the winner,
// and what becomes of it, out. Both time modes run through BusArbiter, so these are the rules
// of the real-time bus and of virtual time alike.
#include "can_frames/sim/bus_arbiter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "can_frames/sim/frame_timing.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kBitrateBps = 1'000'000;  // a bit a microsecond
constexpr int kNoWinner = -1, kBabbler = -2, kErrorFrameFirst = -3;

CanFrame frame(std::uint32_t id, std::uint8_t byte0 = 0, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = byte0;
  if (extended) f.flags = kFlagExtended;
  return f;
}

BusCandidate sent(std::uint32_t id, std::string_view name, std::uint32_t client,
                  std::int64_t ready_ns = 0) {
  return {frame(id), ready_ns, client, name, false};
}

FaultRule rule(FaultAction action, std::int64_t start_ns = 0, std::int64_t end_ns = INT64_MAX) {
  FaultRule r;
  r.action = action;
  r.start_ns = start_ns;
  r.end_ns = end_ns;
  return r;
}

FaultRule babble(std::uint32_t id, std::int64_t end_ns = INT64_MAX) {
  FaultRule r = rule(FaultAction::kBabble, 0, end_ns);
  r.frame = frame(id, 0xAA);
  return r;
}

FaultRule on_id(FaultAction action, std::uint32_t id, std::int64_t value = 0,
                std::int64_t start_ns = 0) {
  FaultRule r = rule(action, start_ns);
  r.filter_id = id;
  r.filter_mask = 0x7FF;
  r.value = value;
  r.byte_index = 0;
  return r;
}

using Offer = BusArbiter::Offer;
using Outcome = BusDecision::Outcome;

struct Case {
  const char* what;
  std::vector<FaultRule> rules;
  std::vector<BusCandidate> candidates;
  std::int64_t now_ns = 5 * kMs;
  bool participants = true;
  // Expected.
  int winner = kNoWinner;  ///< index into candidates, or kNoWinner, kBabbler, kErrorFrameFirst
  Outcome outcome = Outcome::kIdle;
  std::uint32_t id = 0;  ///< of the frame that goes (or is held)
  std::uint8_t byte0 = 0;
  bool drop = false;
  std::int64_t hold_until_ns = 0;
  std::vector<Offer> offers = {};  ///< empty: not checked
};

const CanFrame kExtended100 = frame(0x100u << 18 | 5, 0, true);

// A case names only what it sets; the rest keeps its default.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
// size: table
const std::vector<Case>& cases() {
  using enum FaultAction;
  static const std::vector<Case> table = {
      {.what = "nothing sent: the wire stays free"},
      {.what = "the lowest identifier wins",
       .candidates = {sent(0x300, "a", 1), sent(0x100, "b", 2), sent(0x200, "c", 3)},
       .winner = 1,
       .outcome = Outcome::kTransmit,
       .id = 0x100,
       .offers = {Offer::kLeads, Offer::kLeads, Offer::kBeaten}},
      {.what = "a standard frame beats an extended one with the same base identifier",
       .candidates = {{kExtended100, 0, 1, "a", false}, sent(0x100, "b", 2)},
       .winner = 1,
       .outcome = Outcome::kTransmit,
       .id = 0x100},
      {.what = "same identifier: the lower client name wins",
       .candidates = {sent(0x180, "b", 1), sent(0x180, "a", 2)},
       .winner = 1,
       .outcome = Outcome::kTransmit,
       .id = 0x180},
      {.what = "same identifier and name: the lower connection number wins",
       .candidates = {sent(0x180, "x", 7), sent(0x180, "x", 3)},
       .winner = 1,
       .outcome = Outcome::kTransmit,
       .id = 0x180},
      {.what = "a full tie: the first offered wins",
       .candidates = {sent(0x180, "x", 3), {frame(0x180, 9), 0, 3, "x", true}},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x180,
       .offers = {Offer::kLeads, Offer::kBeaten}},
      {.what = "a frame sent for later waits",
       .candidates = {sent(0x100, "a", 1, 6 * kMs), sent(0x200, "b", 2, 5 * kMs)},
       .winner = 1,
       .outcome = Outcome::kTransmit,
       .id = 0x200,
       .offers = {Offer::kNotDue, Offer::kLeads}},
      {.what = "bus-off: what is due is lost, what is not waits",
       .rules = {rule(kBusOff, 4 * kMs, 6 * kMs)},
       .candidates = {sent(0x100, "a", 1), sent(0x200, "b", 2, 7 * kMs)},
       .offers = {Offer::kLost, Offer::kNotDue}},
      {.what = "bus-off: its end is outside it",
       .rules = {rule(kBusOff, 4 * kMs, 5 * kMs)},
       .candidates = {sent(0x100, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x100,
       .offers = {Offer::kLeads}},
      {.what = "bus-off: a babbling node is silenced too",
       .rules = {rule(kBusOff, 4 * kMs, 6 * kMs), babble(0x001)}},
      {.what = "a babbling node beats higher identifiers",
       .rules = {babble(0x001)},
       .candidates = {sent(0x500, "a", 1)},
       .winner = kBabbler,
       .outcome = Outcome::kTransmit,
       .id = 0x001,
       .byte0 = 0xAA},
      {.what = "a babbling node loses to a lower identifier",
       .rules = {babble(0x010)},
       .candidates = {sent(0x008, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x008},
      {.what = "a babbling node needs a participant on the bus",
       .rules = {babble(0x001)},
       .participants = false},
      {.what = "a babbling node is quiet from its end on",
       .rules = {babble(0x001, 5 * kMs)},
       .candidates = {sent(0x500, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x500},
      {.what = "a babbling node beats a departed sender's frame of its identifier",
       .rules = {babble(0x001)},
       .candidates = {{frame(0x001), 0, 4, "", true}},
       .winner = kBabbler,
       .outcome = Outcome::kTransmit,
       .id = 0x001,
       .byte0 = 0xAA},
      {.what = "an error frame whose time has come goes first",
       .rules = {rule(kErrorFrame, 5 * kMs)},
       .candidates = {sent(0x000, "a", 1)},
       .winner = kErrorFrameFirst,
       .outcome = Outcome::kTransmit,
       .id = 0x080},
      {.what = "an error frame not yet due waits",
       .rules = {rule(kErrorFrame, 6 * kMs)},
       .candidates = {sent(0x000, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x000},
      {.what = "a dropped frame occupies the bus",
       .rules = {on_id(kDrop, 0x181)},
       .candidates = {sent(0x181, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x181,
       .drop = true},
      {.what = "a corrupted frame goes with its byte changed",
       .rules = {on_id(kCorrupt, 0x183, 0x0F)},
       .candidates = {sent(0x183, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x183,
       .byte0 = 0x0F},
      {.what = "a delayed frame is held back, and frees the wire",
       .rules = {on_id(kDelay, 0x182, 3 * kMs)},
       .candidates = {sent(0x182, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kHold,
       .id = 0x182,
       .hold_until_ns = 8 * kMs},
      {.what = "a frame is delayed once",
       .rules = {on_id(kDelay, 0x182, 3 * kMs)},
       .candidates = {{frame(0x182), 0, 1, "a", true}},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x182},
      {.what = "the rules act in their order: corrupted, then held back as it is",
       .rules = {on_id(kCorrupt, 0x182, 0x01), on_id(kDelay, 0x182, kMs)},
       .candidates = {sent(0x182, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kHold,
       .id = 0x182,
       .byte0 = 0x01,
       .hold_until_ns = 6 * kMs},
      {.what = "a rule outside its window does nothing",
       .rules = {on_id(kDrop, 0x181, 0, 6 * kMs)},
       .candidates = {sent(0x181, "a", 1)},
       .winner = 0,
       .outcome = Outcome::kTransmit,
       .id = 0x181},
  };
  return table;
}
#pragma GCC diagnostic pop

class BusArbiterTable : public ::testing::TestWithParam<std::size_t> {};

TEST_P(BusArbiterTable, DecidesTheNextTransmission) {
  const Case& c = cases()[GetParam()];
  SCOPED_TRACE(c.what);
  std::vector<ActiveFault> faults;
  for (const FaultRule& r : c.rules) faults.emplace_back(r);
  BusArbiter arbiter(faults, c.now_ns, kBitrateBps);
  if (const auto ef = arbiter.take_error_frame()) {
    EXPECT_EQ(c.winner, kErrorFrameFirst);
    EXPECT_EQ(ef->frame.id, c.id);
    EXPECT_TRUE(ef->frame.flags & kFlagError);
    EXPECT_EQ(ef->duration_ns, ef->bits * 1000);
    EXPECT_FALSE(arbiter.take_error_frame()) << "once per rule";
    return;
  }
  ASSERT_NE(c.winner, kErrorFrameFirst) << "no error frame went";
  std::vector<Offer> offers;
  int leader = kNoWinner;
  for (std::size_t i = 0; i < c.candidates.size(); ++i) {
    offers.push_back(arbiter.offer(c.candidates[i]));
    if (offers.back() == Offer::kLeads) leader = static_cast<int>(i);
  }
  if (!c.offers.empty()) {
    EXPECT_EQ(offers, c.offers);
  }
  const BusDecision d = arbiter.decide(c.participants);
  ASSERT_EQ(d.outcome, c.outcome);
  if (c.outcome == Outcome::kIdle) return;
  EXPECT_EQ(d.babble ? kBabbler : leader, c.winner);
  EXPECT_EQ(d.transmission.frame.id, c.id);
  EXPECT_EQ(d.transmission.frame.data[0], c.byte0);
  EXPECT_EQ(d.transmission.drop, c.drop);
  EXPECT_EQ(d.transmission.bits, frame_bits(d.transmission.frame));
  EXPECT_EQ(d.transmission.duration_ns, d.transmission.bits * 1000);
  if (c.outcome == Outcome::kHold) {
    EXPECT_EQ(d.hold_until_ns, c.hold_until_ns);
  }
}

INSTANTIATE_TEST_SUITE_P(Rules, BusArbiterTable, ::testing::Range<std::size_t>(0, cases().size()));

// A rule with a probability draws once per frame that meets it, from its own stream: the same
// frames give the same decisions, whichever time mode asks.
TEST(BusArbiter, ProbabilisticRulesDrawOncePerFrame) {
  FaultRule half = on_id(FaultAction::kDrop, 0x181);
  half.probability_ppm = 500'000;
  half.seed = 42;
  auto decisions = [&] {
    std::vector<ActiveFault> faults{ActiveFault(half)};
    std::vector<bool> drops;
    for (int i = 0; i < 64; ++i) {
      BusArbiter a(faults, 0, kBitrateBps);
      a.offer(sent(0x181, "a", 1));
      drops.push_back(a.decide(true).transmission.drop);
    }
    return drops;
  };
  const std::vector<bool> first = decisions();
  EXPECT_EQ(first, decisions());
  EXPECT_NE(std::count(first.begin(), first.end(), true), 0);
  EXPECT_NE(std::count(first.begin(), first.end(), false), 0);
}

}  // namespace
}  // namespace zenith::can::sim
