// A tiny CAN bus inside the test process, between the master and the REAL plant slave nodes.
// Frames queue with the instant they were sent, go on the wire one at a time in that order at
// 1 Mbit/s (47 + 8 * len bits, no stuffing), and reach every participant except the sender with
// the end of their transmission as receive timestamp. The nodes' timers (heartbeats, encoder
// cycles, RPDO timeouts) run in time order between deliveries. Deterministic.
//
// The bus counts the heap allocations made inside the master's calls (on_frame here, cycle and
// the rest through the Rig), so a test can prove the master allocates nothing.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "can_frames/bus/can_frame.hpp"
#include "controller/canopen/canopen_master.hpp"
#include "plant/canopen/frame_sink.hpp"
#include "plant/canopen/slave_node.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl::canopen::testing {

inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kUs = 1'000;

class InProcessBus {
 public:
  static constexpr int kMasterSender = -1;

  explicit InProcessBus(std::int64_t bit_ns = 1000) : bit_ns_(bit_ns), master_out_(*this) {}

  /// A plant node on the bus (not owned).
  void attach(plant::canopen::SlaveNode& node) {
    nodes_.push_back(Participant{&node, *this, static_cast<int>(nodes_.size())});
  }
  /// The master (not owned); nullptr detaches it (a dead controller).
  void set_master(CanopenMaster* master) { master_ = master; }

  /// What the master sends through; frames are due at now().
  FrameOutput& master_output() { return master_out_; }
  plant::canopen::FrameSink& node_sink(std::size_t i) { return nodes_[i].sink; }

  std::int64_t now() const { return now_; }

  /// Node deadlines and deliveries up to and including t_end, in time order.
  void run_until(std::int64_t t_end) {
    for (;;) {
      const std::int64_t delivery = next_delivery_ns();
      std::int64_t node_next = kNever;
      for (const Participant& p : nodes_)
        node_next = std::min(node_next, p.node->next_deadline_ns());
      const std::int64_t next = std::min(delivery, node_next);
      if (next > t_end) break;
      now_ = next;
      if (node_next < delivery) {
        for (Participant& p : nodes_) {
          if (p.node->next_deadline_ns() == next) p.node->advance(next, p.sink);
        }
        continue;
      }
      const Pending f = front();
      pop_front();
      free_ns_ = delivery;
      deliver(f, delivery);
    }
    if (t_end > now_) now_ = t_end;
  }

  /// Called before each delivery (a test sets the drives' feedback before a SYNC).
  std::function<void(const can::TimedFrame&)> before_delivery;
  /// Frames that do not reach anyone (a test cuts a node off, e.g. its SDO answers).
  std::function<bool(const can::TimedFrame&, int sender)> drop;

  /// Every frame delivered, with its delivery instant and sender (kMasterSender or node index).
  struct Logged {
    can::TimedFrame frame;
    int sender = 0;
  };
  std::vector<Logged> log;

  long master_allocations = 0;  ///< heap allocations inside master.on_frame
  long overflow = 0;            ///< frames lost to a full queue (a test bug)
  long master_calls = 0;

  /// Runs a call into the master and adds its allocations to master_allocations.
  template <typename F>
  void measured(F&& f) {
    const long before = zenith::testing::allocation_count();
    f();
    master_allocations += zenith::testing::allocation_count() - before;
    ++master_calls;
  }

 private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

  struct Pending {
    can::CanFrame frame;
    std::int64_t due_ns = 0;
    int sender = 0;
  };

  struct NodeSink final : plant::canopen::FrameSink {
    NodeSink(InProcessBus& b, int s) : bus(b), sender(s) {}
    void emit(const can::CanFrame& frame) noexcept override { emit_at(frame, bus.now_); }
    void emit_at(const can::CanFrame& frame, std::int64_t due_ns) noexcept override {
      bus.enqueue(frame, due_ns < bus.now_ ? bus.now_ : due_ns, sender);
    }
    InProcessBus& bus;
    int sender;
  };

  struct MasterOut final : FrameOutput {
    explicit MasterOut(InProcessBus& b) : bus(b) {}
    bool send(const can::CanFrame& frame) noexcept override {
      bus.enqueue(frame, bus.now_, kMasterSender);
      return true;
    }
    InProcessBus& bus;
  };

  struct Participant {
    Participant(plant::canopen::SlaveNode* n, InProcessBus& b, int s) : node(n), sink(b, s) {}
    plant::canopen::SlaveNode* node;
    NodeSink sink;
  };

  // A fixed ring, so that a frame the master sends does not allocate inside its call.
  void enqueue(const can::CanFrame& frame, std::int64_t due_ns, int sender) noexcept {
    if (queued_ == kQueueCapacity) {
      ++overflow;
      return;
    }
    queue_[(head_ + queued_) % kQueueCapacity] = Pending{frame, due_ns, sender};
    ++queued_;
  }
  const Pending& front() const { return queue_[head_]; }
  void pop_front() {
    head_ = (head_ + 1) % kQueueCapacity;
    --queued_;
  }

  std::int64_t frame_ns(const can::CanFrame& f) const { return (47 + 8 * f.len) * bit_ns_; }

  std::int64_t next_delivery_ns() const {
    if (queued_ == 0) return kNever;
    const Pending& f = front();
    return std::max(f.due_ns, free_ns_) + frame_ns(f.frame);
  }

  void deliver(const Pending& f, std::int64_t t_ns) {
    const can::TimedFrame timed{f.frame, t_ns};
    if (drop && drop(timed, f.sender)) return;
    log.push_back(Logged{timed, f.sender});
    if (before_delivery) before_delivery(timed);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (static_cast<int>(i) == f.sender) continue;
      nodes_[i].node->on_frame(timed, nodes_[i].sink);
    }
    if (master_ != nullptr && f.sender != kMasterSender) {
      measured([&] { master_->on_frame(timed, master_out_); });
    }
  }

  std::int64_t bit_ns_;
  std::int64_t now_ = 0;
  std::int64_t free_ns_ = 0;
  static constexpr std::size_t kQueueCapacity = 4096;
  std::vector<Pending> queue_ = std::vector<Pending>(kQueueCapacity);
  std::size_t head_ = 0;
  std::size_t queued_ = 0;
  std::vector<Participant> nodes_;
  CanopenMaster* master_ = nullptr;
  MasterOut master_out_;
};

}  // namespace zenith::ctl::canopen::testing
