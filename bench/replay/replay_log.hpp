// A recorded CAN log for `zenith-bench replay` and `import`: every frame with its time from the
// log's first frame and its side, plant or controller, read from the file as it is gone through
// (memory does not grow with the log). The replay plays the plant's frames and compares the
// controller's; frames of neither are kept, counted and reported.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bench/replay/log_stream.hpp"
#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/node_map.hpp"
#include "can_frames/log/interface_map.hpp"
#include "can_frames/log/log_reader.hpp"

namespace zenith::bench::replay {

enum class Side : std::uint8_t { kPlant, kController, kUnknown };

/// "plant", "controller", "unknown".
std::string_view to_string(Side side) noexcept;

/// Who is who on the bus: the plant's nodes, and the controller's own node id for its heartbeat
/// (zenith-acu sends none; another controller may).
struct BusRoles {
  can::NodeMap nodes = can::kDefaultNodeMap;
  std::uint8_t controller_node = 0;  ///< 0x700 + this is the controller's heartbeat; 0: none
};

/// The side that sends `frame`, by identifier and the node map:
///   plant: encoder TPDO1 0x180+enc, drive TPDO1/TPDO2 0x180/0x280+drive, EMCY 0x080+node,
///          SDO responses 0x580+node, heartbeat and boot-up 0x700+node (nodes in the map);
///   controller: NMT 0x000, SYNC 0x080, drive RPDO1 0x200+drive, SDO requests 0x600+node,
///          its heartbeat 0x700+controller_node;
///   unknown: everything else, including extended, error and remote-request frames (Zenith's
///          bus has none, and an RTR is sent by the requester, not the id's owner).
Side classify(const can::CanFrame& frame, const BusRoles& roles = {}) noexcept;

/// The key of a frame in RecordedLog::unknown_ids: its SocketCAN can_id, so that an extended id,
/// an error frame or a remote request never shares a key with a standard frame of the same
/// number (extended | 0x80000000, remote | 0x40000000, error | 0x20000000).
std::uint32_t unknown_id_key(const can::CanFrame& frame) noexcept;

/// 56 bytes: a replay keeps one per frame of the bus it replays.
struct LoggedFrame {
  std::int64_t t_ns = 0;  ///< from the log's first frame (negative: another interface's earlier)
  can::CanFrame frame;
  /// After interface remapping; a name the log holds, valid while its RecordedLog (or a copy of
  /// its `frames`) lives.
  std::string_view iface;
  Side side = Side::kUnknown;
  std::size_t line_number = 0;  ///< 1-based line in the log; 0 for frames not from a file
};

/// Distinct unknown identifiers counted one by one; the frames of further ones are counted
/// together (a log of another bus may have thousands).
inline constexpr std::size_t kMaxUnknownIds = 1024;

/// The frames of a log, read again from its file each time they are gone through: the log is
/// never in memory whole (a 1 GB log holds some 20 million frames). Going through them checks
/// that the file is the one first read (device, inode, size, modification time) and throws
/// LogError when it changed. Iterators are single-pass (std::input_iterator).
class LogFrames {
 public:
  class iterator;
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  /// The last frame, kept from the first reading. Not for an empty log.
  const LoggedFrame& back() const noexcept { return last_; }
  iterator begin() const;
  iterator end() const;

  /// Where the frames come from: the file, its reading, which interface's frames.
  struct Source;

 private:
  friend class FramePass;
  std::shared_ptr<const Source> source_;
  std::size_t size_ = 0;
  LoggedFrame last_;
};

class LogFrames::iterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = LoggedFrame;
  using difference_type = std::ptrdiff_t;
  using pointer = const LoggedFrame*;
  using reference = const LoggedFrame&;

  iterator() = default;
  reference operator*() const noexcept;
  pointer operator->() const noexcept { return &**this; }
  iterator& operator++();
  void operator++(int) { ++*this; }
  bool operator==(const iterator& other) const noexcept { return cursor_ == other.cursor_; }

  struct Cursor;

 private:
  friend class LogFrames;
  explicit iterator(std::shared_ptr<Cursor> cursor) : cursor_(std::move(cursor)) {}
  std::shared_ptr<Cursor> cursor_;  ///< null at the end
};

struct RecordedLog {
  LogFrames frames;           ///< in file order, read from the file as they are gone through
  std::int64_t start_ns = 0;  ///< the first frame's timestamp in the log's own clock
  std::size_t plant_frames = 0;
  std::size_t controller_frames = 0;
  std::size_t unknown_frames = 0;
  std::size_t malformed_lines = 0;        ///< all of them, even past those kept in `errors`
  std::vector<can::LogLineError> errors;  ///< the first 1000, with their line numbers
  std::map<std::uint32_t, std::size_t> unknown_ids;  ///< unknown_id_key → frames (kMaxUnknownIds)
  std::size_t unknown_frames_of_further_ids = 0;     ///< beyond kMaxUnknownIds distinct ids
};

/// Reads a candump -L log (can-utils, Zenith's LogWriter, python-can's CanutilsLogWriter) once,
/// streaming: counts, sides, errors. Malformed lines are skipped and reported (each message
/// echoes at most kMaxEchoChars of its line). Throws std::runtime_error naming the file when it
/// is missing, not a regular file (a FIFO, a device, a directory: refused without reading),
/// holds no frame at all, or has a frame older than the one before it on its interface
/// (LogError, with both lines and timestamps).
RecordedLog load_log(const std::filesystem::path& path, const can::InterfaceMap& interfaces = {},
                     const BusRoles& roles = {});

/// Keeps only the frames of interface `iface` (after remapping), recounting the sides (a
/// reading of the file). Throws std::runtime_error naming the interfaces the log has when none
/// is `iface`.
void keep_interface(RecordedLog& log, const std::string& iface);

}  // namespace zenith::bench::replay
