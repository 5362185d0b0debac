// SDO client for one node (CiA 301 expedited transfers, 1..4 bytes): one transfer open at a time,
// a response timeout with a limited number of retries, and strict checks of what the server
// answers. Frames go out through FrameOutput; time comes in with each call.
//
// On a timeout the client sends an abort (0x05040000, SDO protocol timed out), as CiA 301 asks,
// before it retries or gives up. A response for another object (index, sub-index) than the open
// transfer's is not taken as the answer: it is counted in stray_responses() and the transfer
// keeps waiting (it is typically the late answer to an earlier, timed-out request). A server
// abort for object 0000:00 is taken as the answer (a refusal of the request as a whole).
#pragma once

#include <cstdint>
#include <string_view>

#include "can_frames/bus/can_frame.hpp"
#include "controller/canopen/frame_output.hpp"

namespace zenith::ctl::canopen {

inline constexpr std::int64_t kNsPerMs = 1'000'000;

struct SdoTiming {
  std::int64_t response_timeout_ns = 200 * kNsPerMs;  ///< per attempt
  int retries = 2;                                    ///< attempts = retries + 1
};

enum class SdoAccess : std::uint8_t { kRead, kWrite };

struct SdoRequest {
  SdoAccess access = SdoAccess::kRead;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  /// Write: the size sent (1..4). Read: the size the object must have (1..4), 0 for any.
  std::uint8_t size_bytes = 4;
  std::uint32_t value = 0;  ///< write: the value (little-endian, low size_bytes bytes)
};

enum class SdoOutcome : std::uint8_t {
  kOk,
  kAborted,        ///< the server refused: SdoResult::abort_code
  kTimeout,        ///< no answer after every attempt
  kWrongSize,      ///< upload answer of another size than the object must have
  kProtocolError,  ///< wrong command specifier (e.g. a download answer to a read) or segmented
};

std::string_view to_string(SdoOutcome outcome) noexcept;

/// The abort code's name ("object_does_not_exist") and CiA 301 text; "unknown_abort_code" and
/// "not a CiA 301 abort code" for codes outside the table (manufacturer codes).
std::string_view sdo_abort_name(std::uint32_t code) noexcept;
std::string_view sdo_abort_text(std::uint32_t code) noexcept;

struct SdoResult {
  std::uint8_t node = 0;
  SdoRequest request;
  SdoOutcome outcome = SdoOutcome::kOk;
  std::uint32_t abort_code = 0;  ///< kAborted
  std::uint32_t value = 0;       ///< kOk read: the value, cut to its size
  std::uint8_t size_bytes = 0;   ///< kOk read: the size the server indicated (0: not indicated)
  std::uint8_t attempts = 0;     ///< requests sent
  std::int64_t t_ns = 0;         ///< when the transfer ended (answer's timestamp, or timeout)
  bool ok() const noexcept { return outcome == SdoOutcome::kOk; }
};

class SdoClientChannel {
 public:
  SdoClientChannel(std::uint8_t node, SdoTiming timing) noexcept;

  std::uint8_t node() const noexcept { return node_; }
  bool busy() const noexcept { return open_; }

  /// Sends the request; false (nothing sent) when a transfer is open or the request is malformed
  /// (size outside 1..4 for a write, above 4 for a read).
  bool start(const SdoRequest& request, std::int64_t now_ns, FrameOutput& out) noexcept;
  /// A frame on 0x580 + node. True when it ended the open transfer.
  bool on_response(const can::TimedFrame& frame, FrameOutput& out) noexcept;
  /// Timeouts and retries; call at least every cycle while busy.
  void advance(std::int64_t now_ns, FrameOutput& out) noexcept;
  /// Drops the open transfer without a result (a late answer will count as stray).
  void cancel() noexcept;

  /// The result of the transfer that ended last, handed out once.
  bool take_result(SdoResult& out) noexcept;

  std::uint64_t stray_responses() const noexcept { return stray_; }
  std::uint64_t malformed_responses() const noexcept { return malformed_; }
  std::uint64_t timeouts() const noexcept { return timeouts_; }  ///< attempts that timed out

 private:
  bool send_request(FrameOutput& out) noexcept;
  void send_abort(std::uint32_t code, FrameOutput& out) noexcept;
  void finish(SdoOutcome outcome, std::int64_t t_ns) noexcept;

  std::uint8_t node_;
  SdoTiming timing_;
  bool open_ = false;
  bool has_result_ = false;
  SdoRequest request_;
  SdoResult result_;
  std::uint8_t attempts_ = 0;
  std::int64_t deadline_ns_ = 0;
  std::uint64_t stray_ = 0;
  std::uint64_t malformed_ = 0;
  std::uint64_t timeouts_ = 0;
};

}  // namespace zenith::ctl::canopen
