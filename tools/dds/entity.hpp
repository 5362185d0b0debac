// Owning handles for DDS readers and writers, and a typed reader that takes samples in order.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "tools/dds/dds_error.hpp"
#include "tools/dds/participant.hpp"
#include "tools/dds/qos.hpp"

namespace zenith::dds {

/// Deletes the entity (and its children) when it goes.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = other.handle_;
      other.handle_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const noexcept { return handle_; }
  void reset() noexcept {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

/// A writer of `type` on topic `name`. Throws DdsError.
Entity make_writer(Participant& participant, const dds_topic_descriptor_t& type, const char* name,
                   const dds_qos_t* qos);
/// A reader of `type` on topic `name`. Throws DdsError.
Entity make_reader(Participant& participant, const dds_topic_descriptor_t& type, const char* name,
                   const dds_qos_t* qos);

/// Number of matched readers of a writer (or writers of a reader); negative on error.
int matched_count(dds_entity_t reader_or_writer) noexcept;

/// Asked while waiting: true ends the wait (a stop request of the process).
using StopCheck = bool (*)() noexcept;

/// Waits until `reader_or_writer` has at least `count` matches. False on timeout, or as soon as
/// `stop` (if given) returns true: a process stopped while it waits for its readers (its bench
/// killed during start-up) must not wait out the timeout first.
bool wait_for_matches(dds_entity_t reader_or_writer, int count, std::chrono::milliseconds timeout,
                      StopCheck stop = nullptr);

/// Waits until some participant of `participant`'s domain has a writer on `topic` (DDS's
/// built-in publication topic: it matches nobody, unlike a reader of the topic). False on
/// timeout.
bool wait_for_writer_on(Participant& participant, const char* topic,
                        std::chrono::milliseconds timeout);

/// Typed reader for fixed-size IDL types (no unbounded strings or sequences): take() copies the
/// valid samples out of a loan and returns it.
template <class T>
class Reader {
 public:
  Reader(Participant& participant, const dds_topic_descriptor_t& type, const char* name,
         const dds_qos_t* qos)
      : reader_(make_reader(participant, type, name, qos)) {}

  /// Appends up to `max` available samples to `out`; returns how many were appended.
  std::size_t take(std::vector<T>& out, std::size_t max = 256) {
    constexpr std::size_t kBatch = 64;
    void* samples[kBatch];
    dds_sample_info_t infos[kBatch];
    std::size_t total = 0;
    while (total < max) {
      for (auto& s : samples) s = nullptr;
      const std::size_t want = std::min(kBatch, max - total);
      const dds_return_t n =
          dds_take(reader_.get(), samples, infos, want, static_cast<std::uint32_t>(want));
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          out.push_back(*static_cast<const T*>(samples[i]));
          ++total;
        }
      }
      dds_return_loan(reader_.get(), samples, n);
      if (static_cast<std::size_t>(n) < want) break;
    }
    return total;
  }

  /// Waits until data is available or the timeout passes; true when there is data.
  bool wait(std::chrono::milliseconds timeout) {
    if (waitset_.get() == 0) {
      waitset_ = Entity(check(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "DDS waitset"));
      readcond_ = Entity(
          check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), "DDS read condition"));
      check(dds_waitset_attach(waitset_.get(), readcond_.get(), 0), "DDS waitset attach");
    }
    return dds_waitset_wait(waitset_.get(), nullptr, 0, DDS_MSECS(timeout.count())) > 0;
  }

  /// Samples the middleware reported lost (DDS SAMPLE_LOST status), cumulative.
  std::uint32_t samples_lost() const noexcept {
    dds_sample_lost_status_t st{};
    dds_get_sample_lost_status(reader_.get(), &st);
    lost_ += st.total_count_change;
    return lost_;
  }

  dds_entity_t handle() const noexcept { return reader_.get(); }

 private:
  Entity reader_;
  Entity waitset_;
  Entity readcond_;
  mutable std::uint32_t lost_ = 0;
};

}  // namespace zenith::dds
