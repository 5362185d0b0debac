// A CANopen master in the test process: builds the frames a controller would send, hands them
// to one slave at given bus times and decodes what comes back.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sdo.hpp"
#include "can_frames/frames/sync.hpp"
#include "plant/canopen/frame_sink.hpp"
#include "plant/canopen/slave_node.hpp"

namespace zenith::plant::canopen::testing {

inline constexpr std::int64_t kMs = 1'000'000;

using Sink = ArrayFrameSink<512>;

struct SdoReply {
  enum class Kind { kNone, kUpload, kDownload, kAbort, kOther } kind = Kind::kNone;
  std::uint32_t value = 0;
  std::uint8_t size_bytes = 0;
  std::uint32_t abort_code = 0;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
};

inline can::CanFrame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  can::CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

class ScriptedMaster {
 public:
  explicit ScriptedMaster(SlaveNode& node) : node_(node) {}

  /// Frames the node sent during the last call (cleared by each call).
  Sink out;

  void power_on(std::int64_t t_ns) {
    out.clear();
    node_.power_on(t_ns, out);
  }
  void send(const can::CanFrame& frame, std::int64_t t_ns) {
    out.clear();
    node_.on_frame(can::TimedFrame{frame, t_ns}, out);
  }
  void nmt(can::NmtCommand command, std::uint8_t target, std::int64_t t_ns) {
    send(can::encode(can::NmtFrame{command, target}), t_ns);
  }
  void nmt(can::NmtCommand command, std::int64_t t_ns) { nmt(command, node_.node_id(), t_ns); }
  void start(std::int64_t t_ns) { nmt(can::NmtCommand::kStart, t_ns); }
  void sync(std::int64_t t_ns, std::uint8_t counter = 0) {
    send(can::encode(can::Sync{counter}), t_ns);
  }
  void advance(std::int64_t t_ns) {
    out.clear();
    node_.advance(t_ns, out);
  }
  /// Calls advance at every deadline up to and including until_ns; returns all frames.
  std::vector<EmittedFrame> run_until(std::int64_t until_ns) {
    std::vector<EmittedFrame> all;
    for (std::int64_t next = node_.next_deadline_ns(); next <= until_ns;
         next = node_.next_deadline_ns()) {
      advance(next);
      all.insert(all.end(), out.begin(), out.end());
    }
    return all;
  }

  SdoReply read(std::uint16_t index, std::uint8_t subindex, std::int64_t t_ns) {
    send(can::encode(can::SdoUploadRequest{node_.node_id(), index, subindex}), t_ns);
    return reply();
  }
  SdoReply write(std::uint16_t index, std::uint8_t subindex, std::uint32_t value,
                 std::uint8_t size_bytes, std::int64_t t_ns) {
    send(can::encode(can::SdoDownloadRequest{node_.node_id(), index, subindex, size_bytes, value}),
         t_ns);
    return reply();
  }
  /// Sends 8 raw SDO bytes to 0x600 + node.
  SdoReply raw_sdo(std::initializer_list<std::uint8_t> bytes, std::int64_t t_ns) {
    send(make_frame(can::kIdSdoClientToServerBase + node_.node_id(), bytes), t_ns);
    return reply();
  }
  void rpdo(std::uint16_t controlword, std::int32_t target_pu, std::int64_t t_ns) {
    send(can::encode(can::DriveCommand{node_.node_id(), controlword, target_pu}), t_ns);
  }

  /// The SDO response among the frames of the last call.
  SdoReply reply() const {
    SdoReply r;
    for (const EmittedFrame& e : out) {
      if (e.frame.id != can::kIdSdoServerToClientBase + 0u + node_.node_id()) continue;
      can::SdoUploadResponse up;
      can::SdoDownloadResponse down;
      can::SdoAbort abort;
      if (can::decode(e.frame, up).ok()) {
        r.kind = SdoReply::Kind::kUpload;
        r.value = up.value;
        r.size_bytes = up.size_bytes;
        r.index = up.index;
        r.subindex = up.subindex;
      } else if (can::decode(e.frame, down).ok()) {
        r.kind = SdoReply::Kind::kDownload;
        r.index = down.index;
        r.subindex = down.subindex;
      } else if (can::decode(e.frame, abort).ok()) {
        r.kind = SdoReply::Kind::kAbort;
        r.abort_code = abort.code;
        r.index = abort.index;
        r.subindex = abort.subindex;
      } else {
        r.kind = SdoReply::Kind::kOther;
      }
    }
    return r;
  }

  /// Frames of the last call with this identifier.
  std::vector<EmittedFrame> with_id(std::uint32_t id) const { return filter(out, id); }
  static std::vector<EmittedFrame> filter(const Sink& sink, std::uint32_t id) {
    std::vector<EmittedFrame> v;
    for (const EmittedFrame& e : sink) {
      if (e.frame.id == id) v.push_back(e);
    }
    return v;
  }
  static std::vector<EmittedFrame> filter(const std::vector<EmittedFrame>& frames,
                                          std::uint32_t id) {
    std::vector<EmittedFrame> v;
    for (const EmittedFrame& e : frames) {
      if (e.frame.id == id) v.push_back(e);
    }
    return v;
  }
  /// The EMCYs of the last call.
  std::vector<can::Emergency> emcys() const {
    std::vector<can::Emergency> v;
    for (const EmittedFrame& e : filter(out, can::kIdEmcyBase + node_.node_id())) {
      can::Emergency emcy;
      if (can::decode(e.frame, emcy).ok()) v.push_back(emcy);
    }
    return v;
  }

 private:
  SlaveNode& node_;
};

inline std::uint32_t abort_code(can::SdoAbortCode c) { return static_cast<std::uint32_t>(c); }

/// gtest assertion helpers for SDO replies.
inline ::testing::AssertionResult is_abort(const SdoReply& r, can::SdoAbortCode expected) {
  if (r.kind == SdoReply::Kind::kAbort && r.abort_code == abort_code(expected)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "kind " << static_cast<int>(r.kind) << ", abort code 0x" << std::hex << r.abort_code
         << ", expected abort 0x" << abort_code(expected);
}

inline ::testing::AssertionResult is_upload(const SdoReply& r, std::uint32_t value,
                                            std::uint8_t size_bytes) {
  if (r.kind == SdoReply::Kind::kUpload && r.value == value && r.size_bytes == size_bytes) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "kind " << static_cast<int>(r.kind) << ", value 0x" << std::hex << r.value << ", size "
         << std::dec << int{r.size_bytes} << ", abort 0x" << std::hex << r.abort_code
         << "; expected value 0x" << value << " size " << std::dec << int{size_bytes};
}

inline ::testing::AssertionResult is_download_ok(const SdoReply& r) {
  if (r.kind == SdoReply::Kind::kDownload) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "kind " << static_cast<int>(r.kind) << ", abort 0x" << std::hex << r.abort_code;
}

}  // namespace zenith::plant::canopen::testing
