// The timeline fires starts and ends at their times, in a fixed order, and tracks what is active.
#include "plant/faults/fault_timeline.hpp"

#include <gtest/gtest.h>

using namespace zenith::plant;

namespace {
FaultSpec fault(FaultKind kind, std::int64_t start_ns, std::int64_t end_ns,
                std::uint8_t index = 0) {
  FaultSpec f;
  f.kind = kind;
  f.target = {TargetType::kEncoder, index};
  f.start_ns = start_ns;
  f.end_ns = end_ns;
  return f;
}
}  // namespace

TEST(FaultTimeline, TransitionsComeDueAtTheirTimesInOrder) {
  FaultTimeline tl({fault(FaultKind::kDropout, 200, 500), fault(FaultKind::kStuck, 100, kNever),
                    fault(FaultKind::kJump, 500, 700, 2)});
  EXPECT_EQ(tl.next_change_ns(), 100);
  FaultTransition t;
  EXPECT_FALSE(tl.pop_due(99, t));
  ASSERT_TRUE(tl.pop_due(100, t));
  EXPECT_EQ(t.id, 1u);
  EXPECT_TRUE(t.start);
  EXPECT_EQ(tl.active_mask(), 1u << static_cast<int>(FaultKind::kStuck));
  ASSERT_TRUE(tl.pop_due(1000, t));
  EXPECT_EQ(t.t_ns, 200);
  // At 500 the dropout ends before the jump starts.
  ASSERT_TRUE(tl.pop_due(1000, t));
  EXPECT_EQ(t.t_ns, 500);
  EXPECT_FALSE(t.start);
  EXPECT_EQ(t.id, 0u);
  ASSERT_TRUE(tl.pop_due(1000, t));
  EXPECT_EQ(t.t_ns, 500);
  EXPECT_TRUE(t.start);
  EXPECT_EQ(t.id, 2u);
  ASSERT_TRUE(tl.pop_due(1000, t));
  EXPECT_EQ(t.t_ns, 700);
  EXPECT_FALSE(tl.pop_due(1000, t));
  EXPECT_EQ(tl.next_change_ns(), kNever);
  EXPECT_TRUE(tl.active(1));
  EXPECT_FALSE(tl.active(0));
  EXPECT_EQ(tl.active_mask(), 1u << static_cast<int>(FaultKind::kStuck));
}

TEST(FaultTimeline, OverlappingFaultsOfOneKindStayActiveUntilTheLastEnds) {
  FaultTimeline tl(
      {fault(FaultKind::kDropout, 0, 300, 0), fault(FaultKind::kDropout, 100, 200, 1)});
  FaultTransition t;
  while (tl.pop_due(250, t)) {
  }
  EXPECT_NE(tl.active_mask() & (1u << static_cast<int>(FaultKind::kDropout)), 0u);
  while (tl.pop_due(300, t)) {
  }
  EXPECT_EQ(tl.active_mask(), 0u);
}

TEST(FaultTimeline, ARunTimeFaultInThePastStartsNowAndKeepsItsLength) {
  FaultTimeline tl;
  tl.add(fault(FaultKind::kNoiseBurst, 100, 400), 250);
  EXPECT_EQ(tl.next_change_ns(), 250);
  FaultTransition t;
  ASSERT_TRUE(tl.pop_due(250, t));
  ASSERT_TRUE(tl.pop_due(550, t));
  EXPECT_EQ(t.t_ns, 550);
  EXPECT_FALSE(t.start);
}
