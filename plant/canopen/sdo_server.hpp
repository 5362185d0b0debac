// The SDO server of a slave node (CiA 301): expedited upload and download against an object
// dictionary, and the abort codes a real node gives for everything else. One request gives at
// most one response, emitted at the request's timestamp.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "plant/canopen/frame_sink.hpp"
#include "plant/canopen/object_dictionary.hpp"

namespace zenith::plant::canopen {

/// check_write's "accepted".
inline constexpr std::uint32_t kSdoAccept = 0;

/// What a node adds to the plain dictionary: checks that need its state, side effects of writes,
/// and process values computed on read.
class ObjectAccess {
 public:
  virtual ~ObjectAccess() = default;
  /// After the generic checks (existence, access, length, range) passed: kSdoAccept, or the abort
  /// code (e.g. 0x06090030 for a value outside a discrete set).
  virtual std::uint32_t check_write(const ObjectEntry& entry, std::uint32_t value) noexcept = 0;
  /// After the value is stored and the response emitted.
  virtual void after_write(const ObjectEntry& entry, std::int64_t now_ns,
                           FrameSink& out) noexcept = 0;
  /// Before the value is read, to refresh a process value.
  virtual void before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept = 0;
};

/// What the server did with a request; for tests and statistics.
enum class SdoOutcome : std::uint8_t {
  kIgnored,   ///< not 8 bytes, or a client abort: no response
  kUploaded,  ///< expedited upload response
  kDownloaded,
  kAborted,  ///< an abort frame was sent
};

/// Serves one frame received on 0x600 + node. Rules (docs/plant-canopen.md):
/// - frames that are not 8 bytes and client aborts get no response;
/// - download/upload segment, block and unknown command specifiers: abort 0x05040001;
/// - a segmented download initiate: the object checks, then 0x06070010 when the indicated size
///   differs from the object's, else 0x06010000 (segmented transfer unsupported);
/// - object checks in order: 0x06020000, 0x06090011, access 0x06010001 / 0x06010002, size
///   0x06070010, range 0x06090031 / 0x06090032, then the node's check_write.
SdoOutcome serve_sdo_request(const can::TimedFrame& request, std::uint8_t node,
                             ObjectDictionary& od, ObjectAccess& access, FrameSink& out) noexcept;

}  // namespace zenith::plant::canopen
