#include "can_frames/socketcan/test/vcan_test_support.hpp"

#include <sys/time.h>

#include <csignal>
#include <cstdlib>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/socketcan/socketcan_support.hpp"

namespace zenith::can::vcan_test {

std::string interface_name() {
  const char* name = std::getenv("ZENITH_VCAN");
  return name != nullptr && *name != '\0' ? name : "vcan0";
}

std::string unavailable_reason() {
  const SocketCanSupport support = probe_socketcan();
  if (!support.available) return "kernel has no CAN support: " + support.reason;
  const std::string name = interface_name();
  if (!interface_exists(name)) {
    return "no interface " + name + " (sudo ip link add dev " + name +
           " type vcan && sudo ip link set up " + name + ", or set ZENITH_VCAN)";
  }
  try {
    SocketCanBus probe(name, {});  // catches "down" and "not a CAN interface" too
  } catch (const BusError& e) {
    return e.what();
  }
  return "";
}

bool required() {
  const char* value = std::getenv("ZENITH_REQUIRE_VCAN");
  return value != nullptr && *value != '\0' && std::string(value) != "0";
}

std::unique_ptr<SocketCanBus> open_filtered(std::uint32_t base, std::uint32_t mask,
                                            BusOptions options) {
  // Filters from the start: set later, other tests' frames could be queued in between.
  const CanFilter filter{base, mask};
  return std::make_unique<SocketCanBus>(interface_name(), options, std::span(&filter, 1));
}

BusStatus receive_within(Bus& bus, TimedFrame& out, std::int64_t timeout_ns) {
  return bus.receive(out, monotonic_now_ns() + timeout_ns);
}

CanFrame frame(std::uint32_t id, std::uint8_t flags, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  for (const std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

void VcanTest::SetUp() {
  const std::string reason = unavailable_reason();
  if (reason.empty()) return;
  if (required()) FAIL() << reason << " (and ZENITH_REQUIRE_VCAN is set)";
  GTEST_SKIP() << reason;
}

namespace {

volatile std::sig_atomic_t signals_delivered = 0;

void count_signal(int) { signals_delivered = signals_delivered + 1; }

}  // namespace

PeriodicSignal::PeriodicSignal(std::int64_t period_ns) {
  signals_delivered = 0;
  struct sigaction action {};
  action.sa_handler = count_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: interrupted calls return EINTR
  sigaction(SIGALRM, &action, &previous_);
  itimerval timer{};
  timer.it_interval.tv_sec = period_ns / 1'000'000'000;
  timer.it_interval.tv_usec = (period_ns % 1'000'000'000) / 1'000;
  timer.it_value = timer.it_interval;
  setitimer(ITIMER_REAL, &timer, nullptr);
}

PeriodicSignal::~PeriodicSignal() {
  const itimerval off{};
  setitimer(ITIMER_REAL, &off, nullptr);
  sigaction(SIGALRM, &previous_, nullptr);
}

int PeriodicSignal::delivered() { return signals_delivered; }

}  // namespace zenith::can::vcan_test
