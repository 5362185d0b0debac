// The ACU's transmit queue and transmitter against a FIFO bus (test/fifo_test_bus.hpp): CAN
// priority order, newer cyclic frames replacing unsent ones, one frame unconfirmed at a time,
// a SYNC past a starved RPDO by withdrawing it (or behind it, on a bus that cannot withdraw),
// lost echoes, and no allocation.
#include "controller/acu/bus_transmitter.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sdo.hpp"
#include "can_frames/frames/sync.hpp"
#include "controller/acu/test/fifo_test_bus.hpp"
#include "controller/acu/tx_queue.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

using testing::FifoTestBus;

constexpr std::int64_t kUs = 1'000;

can::CanFrame rpdo(std::uint8_t node, std::int32_t target) {
  return can::encode(can::DriveCommand{node, 0x0F, target});
}
can::CanFrame sync(std::uint8_t counter) { return can::encode(can::Sync{counter}); }
can::CanFrame sdo(std::uint8_t node, std::uint8_t byte) {
  can::CanFrame f;
  f.id = 0x600u + node;
  f.len = 8;
  f.data[0] = byte;
  return f;
}
can::CanFrame other(std::uint32_t id) {
  can::CanFrame f;
  f.id = id;
  f.len = 8;
  return f;
}

std::vector<std::uint32_t> ids(const std::vector<can::CanFrame>& frames) {
  std::vector<std::uint32_t> out;
  for (const auto& f : frames) out.push_back(f.id);
  return out;
}

/// What the loop does with what the bus gives back.
void read_echoes(FifoTestBus& bus, BusTransmitter& tx) {
  can::TimedFrame e;
  while (bus.next_echo(e)) tx.on_own_frame(e);
}

TEST(TxQueue, LowestIdentifierFirstOldestFirstAmongEquals) {
  TxQueue q;
  EXPECT_EQ(q.push(sdo(3, 1)), TxQueue::Push::kQueued);
  EXPECT_EQ(q.push(rpdo(2, 0)), TxQueue::Push::kQueued);
  EXPECT_EQ(q.push(sdo(1, 1)), TxQueue::Push::kQueued);
  EXPECT_EQ(q.push(sdo(1, 2)), TxQueue::Push::kQueued);  // an event: queued behind the first
  EXPECT_EQ(q.push(sync(1)), TxQueue::Push::kQueued);
  std::vector<can::CanFrame> out;
  while (!q.empty()) {
    out.push_back(q.front());
    q.pop_front();
  }
  EXPECT_EQ(ids(out), (std::vector<std::uint32_t>{0x080, 0x202, 0x601, 0x601, 0x603}));
  EXPECT_EQ(out[2].data[0], 1);
  EXPECT_EQ(out[3].data[0], 2);
}

TEST(TxQueue, AStandardIdentifierBeatsAnExtendedOneWithTheSameBase) {
  can::CanFrame ext;
  ext.id = 0x201u << 18;
  ext.flags = can::kFlagExtended;
  EXPECT_LT(arbitration_key(rpdo(1, 0)), arbitration_key(ext));
  EXPECT_LT(arbitration_key(ext), arbitration_key(rpdo(2, 0)));
}

TEST(TxQueue, ANewerSyncOrPdoReplacesTheUnsentOne) {
  TxQueue q;
  ASSERT_EQ(q.push(rpdo(1, 100)), TxQueue::Push::kQueued);
  ASSERT_EQ(q.push(sync(1)), TxQueue::Push::kQueued);
  EXPECT_EQ(q.push(rpdo(1, 200)), TxQueue::Push::kSuperseded);
  EXPECT_EQ(q.push(sync(2)), TxQueue::Push::kSuperseded);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q.front(), sync(2));
  q.pop_front();
  EXPECT_EQ(q.front(), rpdo(1, 200));
  // A frame sent again after an abort yields to a newer value, and goes before equal events.
  EXPECT_EQ(q.push_again(rpdo(1, 150)), TxQueue::Push::kSuperseded);
  EXPECT_EQ(q.front(), rpdo(1, 200));
  TxQueue events;
  ASSERT_EQ(events.push(sdo(1, 2)), TxQueue::Push::kQueued);
  ASSERT_EQ(events.push_again(sdo(1, 1)), TxQueue::Push::kQueued);
  EXPECT_EQ(events.front().data[0], 1);
}

TEST(TxQueue, RefusesBeyondItsCapacity) {
  TxQueue q;
  for (std::size_t i = 0; i < TxQueue::kCapacity; ++i) {
    ASSERT_EQ(q.push(sdo(1, static_cast<std::uint8_t>(i))), TxQueue::Push::kQueued);
  }
  EXPECT_EQ(q.push(sdo(1, 0)), TxQueue::Push::kFull);
  EXPECT_EQ(q.push(sync(1)), TxQueue::Push::kFull);
  EXPECT_EQ(q.size(), TxQueue::kCapacity);
}

TEST(BusTransmitter, OneUnconfirmedFrameAtATimeInPriorityOrder) {
  FifoTestBus bus;
  bus.set_abort_supported(false);
  BusTransmitter tx(bus, 1);
  tx.send(rpdo(3, 0));
  tx.send(rpdo(1, 0));
  tx.send(rpdo(2, 0));
  ASSERT_EQ(bus.waiting(), 1u) << "one frame handed over";
  EXPECT_EQ(bus.waiting_at(0).id, 0x203u);  // the first sent: nothing else was waiting then
  EXPECT_TRUE(tx.blocked());
  for (int i = 0; i < 3; ++i) {
    bus.transmit_head(100 * kUs * (i + 1));
    read_echoes(bus, tx);
  }
  EXPECT_EQ(ids(bus.on_bus()), (std::vector<std::uint32_t>{0x203, 0x201, 0x202}));
  EXPECT_FALSE(tx.blocked());
  EXPECT_EQ(tx.unconfirmed(), 0u);
  EXPECT_EQ(tx.counters().sent, 3u);
  EXPECT_EQ(tx.counters().echo_lost, 0u);
}

TEST(BusTransmitter, WhereTheBusCanWithdrawAFrameTheBestWaitingOneOvertakesIt) {
  FifoTestBus bus;
  BusTransmitter tx(bus, 1);
  tx.send(rpdo(3, 0));
  tx.send(rpdo(1, 0));  // beats the one in the controller: that one is withdrawn
  tx.send(rpdo(2, 0));
  EXPECT_EQ(bus.aborts(), 1);
  read_echoes(bus, tx);
  for (int i = 0; i < 3; ++i) {
    bus.transmit_head(100 * kUs * (i + 1));
    read_echoes(bus, tx);
  }
  EXPECT_EQ(ids(bus.on_bus()), (std::vector<std::uint32_t>{0x201, 0x202, 0x203}));
  EXPECT_EQ(tx.counters().aborted, 1u);
  EXPECT_EQ(tx.counters().sent, 4u) << "the withdrawn one counts each time it is handed over";
  EXPECT_EQ(tx.unconfirmed(), 0u);
}

// The defect: a SYNC behind RPDOs that another node's flood keeps from winning.
TEST(BusTransmitter, ASyncBehindStarvedRpdosHasThemWithdrawnAndGoesFirst) {
  FifoTestBus bus;
  BusTransmitter tx(bus, 1);
  tx.send(rpdo(1, 10));
  tx.send(rpdo(2, 20));
  ASSERT_EQ(bus.waiting(), 2u) << "in priority order they go together";
  bus.set_time(7000 * kUs);  // they still lose arbitration at the next deadline
  tx.send(sync(1));
  EXPECT_EQ(bus.aborts(), 1) << "the RPDOs in the controller are withdrawn";
  EXPECT_EQ(bus.waiting(), 0u);
  read_echoes(bus, tx);  // they come back aborted; the SYNC goes first, they follow
  ASSERT_EQ(bus.waiting(), 3u);
  EXPECT_EQ(bus.waiting_at(0), sync(1));
  EXPECT_EQ(tx.counters().aborted, 2u);
  for (int i = 0; i < 3; ++i) {
    bus.transmit_head(7050 * kUs + i * 100 * kUs);
    read_echoes(bus, tx);
  }
  EXPECT_EQ(ids(bus.on_bus()), (std::vector<std::uint32_t>{0x080, 0x201, 0x202}));
  EXPECT_EQ(bus.on_bus()[1], rpdo(1, 10));
  EXPECT_EQ(tx.unconfirmed(), 0u);
}

TEST(BusTransmitter, WithoutAbortTheSyncWaitsForTheOneFrameInTheController) {
  FifoTestBus bus;
  bus.set_abort_supported(false);  // SocketCAN
  BusTransmitter tx(bus, 1);
  tx.send(rpdo(1, 10));
  tx.send(rpdo(2, 20));
  tx.send(rpdo(3, 30));
  tx.send(sync(1));
  EXPECT_FALSE(tx.can_abort());
  ASSERT_EQ(bus.waiting(), 1u);
  EXPECT_EQ(bus.waiting_at(0).id, 0x201u);
  bus.transmit_head(1000 * kUs);
  read_echoes(bus, tx);
  EXPECT_EQ(bus.waiting_at(0), sync(1)) << "next: the SYNC, ahead of the other RPDOs";
}

TEST(BusTransmitter, ANewerTargetReplacesTheOneStillWaiting) {
  FifoTestBus bus;
  bus.set_abort_supported(false);
  BusTransmitter tx(bus, 1);
  tx.send(rpdo(1, 10));  // handed over
  tx.send(rpdo(2, 20));  // waits
  tx.send(rpdo(2, 21));  // the next cycle's target for drive 2
  EXPECT_EQ(tx.counters().superseded, 1u);
  EXPECT_EQ(tx.waiting(), 1u);
  bus.transmit_head(100 * kUs);
  read_echoes(bus, tx);
  EXPECT_EQ(bus.waiting_at(0), rpdo(2, 21));
}

TEST(BusTransmitter, ALostEchoIsInferredFromALowerPriorityFrameOfAnotherNode) {
  FifoTestBus bus;
  bus.set_abort_supported(false);
  BusTransmitter tx(bus, 1);
  tx.send(rpdo(1, 10));
  tx.send(rpdo(2, 20));
  bus.transmit_head(100 * kUs, /*lost=*/true);  // dropped by a bus fault: no echo
  read_echoes(bus, tx);
  ASSERT_EQ(tx.unconfirmed(), 1u);
  // A frame that ours would have beaten, but that started too soon after ours was handed over
  // to prove anything; then one that proves it.
  tx.on_other_frame({other(0x281), 300 * kUs, false});
  EXPECT_EQ(tx.unconfirmed(), 1u);
  tx.on_other_frame({other(0x181), 900 * kUs, false});  // beats ours: proves nothing
  EXPECT_EQ(tx.unconfirmed(), 1u);
  tx.on_other_frame({other(0x281), 900 * kUs, false});
  EXPECT_EQ(tx.counters().echo_lost, 1u);
  ASSERT_EQ(bus.waiting(), 1u);
  EXPECT_EQ(bus.waiting_at(0), rpdo(2, 20));
}

TEST(BusTransmitter, ALostEchoIsGivenUpAfterTheTimeout) {
  FifoTestBus bus;
  bus.set_abort_supported(false);
  BusTransmitter tx(bus, 1);
  tx.send(sync(1));
  tx.send(rpdo(1, 10));
  bus.transmit_head(50 * kUs, /*lost=*/true);
  EXPECT_EQ(tx.next_timeout_ns(), BusTransmitter::kEchoTimeoutNs);
  bus.set_time(BusTransmitter::kEchoTimeoutNs - 1);
  tx.poll();
  EXPECT_EQ(bus.waiting(), 0u);
  bus.set_time(BusTransmitter::kEchoTimeoutNs);
  tx.poll();
  EXPECT_EQ(tx.counters().echo_lost, 1u);
  ASSERT_EQ(bus.waiting(), 1u);
  EXPECT_EQ(bus.waiting_at(0), rpdo(1, 10));
  EXPECT_EQ(tx.next_timeout_ns(), BusTransmitter::kNever) << "nothing waits any more";
}

// Where the bus can withdraw frames, a timeout asks it: starved frames come back, the others
// were lost.
TEST(BusTransmitter, AtTheTimeoutAStarvedFrameComesBackALostOneDoesNot) {
  FifoTestBus bus;
  BusTransmitter tx(bus, 1);
  tx.send(rpdo(1, 10));
  ASSERT_EQ(bus.waiting(), 1u);
  bus.set_time(BusTransmitter::kEchoTimeoutNs);
  tx.poll();  // starved: withdrawn, and handed over again
  EXPECT_EQ(bus.aborts(), 1);
  read_echoes(bus, tx);
  ASSERT_EQ(bus.waiting(), 1u);
  EXPECT_EQ(bus.waiting_at(0), rpdo(1, 10));
  EXPECT_EQ(tx.counters().aborted, 1u);
  EXPECT_EQ(tx.counters().echo_lost, 0u);

  bus.transmit_head(BusTransmitter::kEchoTimeoutNs + 100 * kUs, /*lost=*/true);
  tx.send(sdo(1, 0));  // waits behind nothing it beats: handed over too
  ASSERT_EQ(bus.waiting(), 1u);
  const std::int64_t t = 2 * BusTransmitter::kEchoTimeoutNs;
  bus.set_time(t);
  tx.poll();  // the lost one is not there to withdraw; the SDO request is, and goes again
  EXPECT_EQ(bus.aborts(), 2);
  read_echoes(bus, tx);
  EXPECT_EQ(tx.counters().aborted, 2u);
  ASSERT_EQ(bus.waiting(), 1u);
  EXPECT_EQ(bus.waiting_at(0), sdo(1, 0));
  EXPECT_EQ(tx.next_timeout_ns(), t + BusTransmitter::kArbitrationProofNs + 1);
  bus.set_time(tx.next_timeout_ns());
  tx.poll();
  EXPECT_EQ(tx.counters().echo_lost, 1u) << "the lost one; not the SDO request handed after";
  EXPECT_EQ(tx.unconfirmed(), 1u);
}

TEST(BusTransmitter, AFullBusQueueKeepsTheFrameForTheNextTry) {
  FifoTestBus bus;
  bus.set_capacity(0);
  BusTransmitter tx(bus, 0);
  EXPECT_TRUE(tx.send(sync(1)));
  EXPECT_EQ(tx.waiting(), 1u);
  bus.set_capacity(8);
  tx.poll();
  EXPECT_EQ(bus.waiting(), 1u);
  EXPECT_EQ(tx.counters().failed, 0u);
}

TEST(BusTransmitter, WindowZeroHandsEveryFrameOverAtOnceInTheOrderSent) {
  FifoTestBus bus;
  BusTransmitter tx(bus, 0);
  tx.send(rpdo(3, 0));
  tx.send(rpdo(1, 0));
  tx.send(sync(1));
  ASSERT_EQ(bus.waiting(), 3u);
  EXPECT_EQ(bus.waiting_at(2), sync(1)) << "a FIFO: the SYNC behind the RPDOs";
  EXPECT_FALSE(tx.blocked());
}

TEST(BusTransmitter, FlushHandsEverythingOverBeforeTheEnd) {
  FifoTestBus bus;
  bus.set_abort_supported(false);
  BusTransmitter tx(bus, 1);
  for (std::uint8_t n = 1; n <= 3; ++n) tx.send(sdo(n, 0));
  ASSERT_EQ(bus.waiting(), 1u);
  tx.flush();
  EXPECT_EQ(bus.waiting(), 3u);
  EXPECT_EQ(tx.waiting(), 0u);
}

/// What the loop's receive does until t_ns: wakes for the transmitter's timeouts.
void run_until(FifoTestBus& bus, BusTransmitter& tx, std::int64_t t_ns) {
  while (tx.next_timeout_ns() <= t_ns) {
    bus.set_time(tx.next_timeout_ns());
    tx.poll();
    read_echoes(bus, tx);
  }
  bus.set_time(t_ns);
}

TEST(BusTransmitter, AllocatesNothing) {
  FifoTestBus bus;
  BusTransmitter tx(bus, 1);
  const long before = zenith::testing::allocation_count();
  for (int cycle = 0; cycle < 200; ++cycle) {
    const std::int64_t t = cycle * 10'000 * kUs;
    run_until(bus, tx, t);
    tx.send(sync(static_cast<std::uint8_t>(cycle % 240 + 1)));
    read_echoes(bus, tx);  // RPDOs starved in the controller come back withdrawn
    ASSERT_GT(bus.waiting(), 0u) << "cycle " << cycle;
    ASSERT_EQ(bus.waiting_at(0).id, 0x080u) << "cycle " << cycle;
    const bool sync_lost = cycle % 7 == 0;
    bus.transmit_head(t + 50 * kUs, sync_lost);
    read_echoes(bus, tx);
    if (sync_lost) tx.on_other_frame({other(0x191), t + 1000 * kUs, false});  // proves it gone
    run_until(bus, tx, t + 3000 * kUs);
    for (std::uint8_t n = 1; n <= 3; ++n) tx.send(rpdo(n, cycle));
    read_echoes(bus, tx);  // the last cycle's, still starved, withdrawn for these
    // Every third cycle the RPDOs starve (a flood): the next SYNC finds them in the controller.
    for (int k = 0; bus.waiting() > 0 && cycle % 3 != 2; ++k) {
      bus.transmit_head(t + 3100 * kUs + k * 100 * kUs);
      read_echoes(bus, tx);
    }
  }
  EXPECT_EQ(zenith::testing::allocation_count() - before, 0);
  EXPECT_GT(tx.counters().sent, 800u);
  EXPECT_GE(tx.counters().aborted, 66u * 3);
  EXPECT_EQ(tx.counters().echo_lost, 29u) << "the lost SYNCs, nothing else";
}

}  // namespace
}  // namespace zenith::ctl
