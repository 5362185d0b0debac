// Test support: a zenith-plant process and a scripted CANopen master on the built-in bus.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "can_frames/sim/sim_bus.hpp"

extern char** environ;

namespace zenith::plant::test {

inline constexpr std::int64_t kMs = 1'000'000;

/// zenith-plant with the given arguments; SIGTERM (then SIGKILL) when the object goes.
class PlantProcess {
 public:
  explicit PlantProcess(std::vector<std::string> args) {
    args.insert(args.begin(), ZENITH_PLANT_PATH);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error("cannot start zenith-plant");
    }
  }
  ~PlantProcess() { stop(); }
  PlantProcess(const PlantProcess&) = delete;
  PlantProcess& operator=(const PlantProcess&) = delete;

  /// Exit status after SIGTERM (-1 if it had to be killed).
  int stop() {
    if (pid_ <= 0) return status_;
    kill(pid_, SIGTERM);
    status_ = wait_exit(std::chrono::seconds(10));
    if (status_ == -2) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      status_ = -1;
    }
    pid_ = -1;
    return status_;
  }

  /// Exit status, or -2 on timeout.
  int wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int st = 0;
      const pid_t r = waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return status_;
      }
      if (std::chrono::steady_clock::now() >= deadline) return -2;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

/// A scripted master: a virtual-time participant that logs every frame it receives. It always
/// waits through receive/sleep_until, so virtual time runs only while it waits.
class ScriptedMaster {
 public:
  explicit ScriptedMaster(const std::string& socket_path) : bus_(socket_path, options()) {}

  can::sim::SimBus& bus() { return bus_; }
  std::int64_t now() { return bus_.clock().now_ns(); }
  const std::vector<can::TimedFrame>& log() const { return log_; }

  void send(const can::CanFrame& f) { bus_.send(f); }

  /// Receives until `match` accepts a frame or the bus time reaches deadline_ns.
  std::optional<can::TimedFrame> wait_for(const std::function<bool(const can::CanFrame&)>& match,
                                          std::int64_t deadline_ns) {
    can::TimedFrame f;
    while (bus_.receive(f, deadline_ns) == can::BusStatus::kOk) {
      log_.push_back(f);
      if (match(f.frame)) return f;
    }
    return std::nullopt;
  }
  std::optional<can::TimedFrame> wait_for_id(std::uint32_t id, std::int64_t deadline_ns) {
    return wait_for([id](const can::CanFrame& f) { return f.id == id; }, deadline_ns);
  }
  /// Receives (and logs) everything until deadline_ns.
  void run_until(std::int64_t deadline_ns) {
    wait_for([](const can::CanFrame&) { return false; }, deadline_ns);
  }

 private:
  static can::BusOptions options() {
    can::BusOptions o;
    o.client_name = "master";
    return o;
  }
  can::sim::SimBus bus_;
  std::vector<can::TimedFrame> log_;
};

inline can::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  can::CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}

inline std::uint32_t u32_at(const can::CanFrame& f, std::size_t at) {
  return static_cast<std::uint32_t>(f.data[at]) |
         (static_cast<std::uint32_t>(f.data[at + 1]) << 8) |
         (static_cast<std::uint32_t>(f.data[at + 2]) << 16) |
         (static_cast<std::uint32_t>(f.data[at + 3]) << 24);
}
inline std::uint16_t u16_at(const can::CanFrame& f, std::size_t at) {
  return static_cast<std::uint16_t>(f.data[at] | (f.data[at + 1] << 8));
}

}  // namespace zenith::plant::test
