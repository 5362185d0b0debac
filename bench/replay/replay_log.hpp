// A recorded CAN log in memory for `zenith-bench replay` (issue 8): every frame with its time
// from the log's first frame and its side, plant or controller. The replay plays the plant's
// frames and compares the controller's; frames of neither are kept, counted and reported.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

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

struct LoggedFrame {
  std::int64_t t_ns = 0;  ///< from the log's first frame (negative if the log steps back)
  can::CanFrame frame;
  std::string iface;  ///< after interface remapping
  Side side = Side::kUnknown;
  std::size_t line_number = 0;  ///< 1-based line in the log; 0 for frames not from a file
};

struct RecordedLog {
  std::vector<LoggedFrame> frames;  ///< in file order
  std::int64_t start_ns = 0;        ///< the first frame's timestamp in the log's own clock
  std::size_t plant_frames = 0;
  std::size_t controller_frames = 0;
  std::size_t unknown_frames = 0;
  std::size_t malformed_lines = 0;        ///< all of them, even past those kept in `errors`
  std::vector<can::LogLineError> errors;  ///< the first 1000, with their line numbers
  std::map<std::uint32_t, std::size_t> unknown_ids;  ///< unknown_id_key → frames
};

/// Reads a candump -L log (can-utils, Zenith's LogWriter, python-can's CanutilsLogWriter).
/// Malformed lines are skipped and reported. Throws std::runtime_error naming the file when it
/// is missing, unreadable or a directory, or holds no frame at all.
RecordedLog load_log(const std::filesystem::path& path, const can::InterfaceMap& interfaces = {},
                     const BusRoles& roles = {});

/// The same from log records already read (timestamps in the log's clock); no error when empty.
/// Keeps only the frames of interface `iface` (after remapping), recounting the sides. Throws
/// std::runtime_error naming the interfaces the log has when none is `iface`.
void keep_interface(RecordedLog& log, const std::string& iface);

RecordedLog make_recorded_log(const can::LogContents& contents, const BusRoles& roles = {});

}  // namespace zenith::bench::replay
