#include "bench/replay/replay_log.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>
#include <system_error>

#include "can_frames/frames/canopen_ids.hpp"

namespace zenith::bench::replay {
namespace {

// SocketCAN's can_id flags (linux/can.h), for unknown_id_key.
constexpr std::uint32_t kSocketCanExtended = 0x80000000;
constexpr std::uint32_t kSocketCanRemote = 0x40000000;
constexpr std::uint32_t kSocketCanError = 0x20000000;

}  // namespace

std::string_view to_string(Side side) noexcept {
  switch (side) {
    case Side::kPlant:
      return "plant";
    case Side::kController:
      return "controller";
    case Side::kUnknown:
      break;
  }
  return "unknown";
}

Side classify(const can::CanFrame& frame, const BusRoles& roles) noexcept {
  if ((frame.flags & (can::kFlagExtended | can::kFlagError | can::kFlagRtr)) != 0 ||
      frame.id > can::kStandardIdMask) {
    return Side::kUnknown;
  }
  if (frame.id == can::kIdNmt || frame.id == can::kIdSync) return Side::kController;

  const std::uint8_t node = can::node_of(frame.id);
  const can::NodeRole role = can::find_node(roles.nodes, node).role;
  const bool drive = role == can::NodeRole::kDrive;
  const bool plant_node = role != can::NodeRole::kUnknown;
  switch (can::function_code_of(frame.id)) {
    case can::kIdEmcyBase:
    case can::kIdTpdo1Base:  // encoder position or drive status
    case can::kIdSdoServerToClientBase:
      return plant_node ? Side::kPlant : Side::kUnknown;
    case can::kIdTpdo2Base:
      return drive ? Side::kPlant : Side::kUnknown;
    case can::kIdRpdo1Base:
      return drive ? Side::kController : Side::kUnknown;
    case can::kIdSdoClientToServerBase:
      return plant_node ? Side::kController : Side::kUnknown;
    case can::kIdHeartbeatBase:
      if (plant_node) return Side::kPlant;
      return roles.controller_node != 0 && node == roles.controller_node ? Side::kController
                                                                         : Side::kUnknown;
    default:
      return Side::kUnknown;
  }
}

std::uint32_t unknown_id_key(const can::CanFrame& frame) noexcept {
  std::uint32_t key = frame.id;
  if ((frame.flags & can::kFlagExtended) != 0) key |= kSocketCanExtended;
  if ((frame.flags & can::kFlagRtr) != 0) key |= kSocketCanRemote;
  if ((frame.flags & can::kFlagError) != 0) key |= kSocketCanError;
  return key;
}

RecordedLog make_recorded_log(const can::LogContents& contents, const BusRoles& roles) {
  RecordedLog log;
  log.malformed_lines = contents.malformed_lines;
  log.errors = contents.errors;
  if (!contents.records.empty()) log.start_ns = contents.records.front().t_ns;
  log.frames.reserve(contents.records.size());
  for (const can::LogRecord& r : contents.records) {
    const Side side = classify(r.frame, roles);
    log.frames.push_back({r.t_ns - log.start_ns, r.frame, r.iface, side, r.line_number});
    switch (side) {
      case Side::kPlant:
        ++log.plant_frames;
        break;
      case Side::kController:
        ++log.controller_frames;
        break;
      case Side::kUnknown:
        ++log.unknown_frames;
        ++log.unknown_ids[unknown_id_key(r.frame)];
        break;
    }
  }
  return log;
}

RecordedLog load_log(const std::filesystem::path& path, const can::InterfaceMap& interfaces,
                     const BusRoles& roles) {
  // An ifstream opens a directory and then reads nothing: say what it is instead of "no frame".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error(fmt::format("cannot read log {}: it is a directory", path.string()));
  }
  can::LogReaderOptions options;
  options.interface_map = interfaces;
  const can::LogContents contents = can::read_log_file(path, std::move(options));
  if (contents.records.empty()) {
    std::string why =
        fmt::format("{} lines, {} malformed", contents.lines, contents.malformed_lines);
    if (!contents.errors.empty()) {
      why += fmt::format("; line {}: {}", contents.errors.front().line_number,
                         contents.errors.front().message);
    }
    throw std::runtime_error(fmt::format("log {} holds no CAN frame ({})", path.string(), why));
  }
  return make_recorded_log(contents, roles);
}

void keep_interface(RecordedLog& log, const std::string& iface) {
  std::vector<LoggedFrame> kept;
  std::set<std::string> seen;
  for (auto& f : log.frames) {
    seen.insert(f.iface);
    if (f.iface == iface) kept.push_back(std::move(f));
  }
  if (kept.empty()) {
    std::string names;
    for (const auto& n : seen) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error("the log has no frame on interface " + iface + " (it has " + names +
                             ")");
  }
  log.frames = std::move(kept);
  log.plant_frames = log.controller_frames = log.unknown_frames = 0;
  for (const auto& f : log.frames) {
    (f.side == Side::kPlant        ? log.plant_frames
     : f.side == Side::kController ? log.controller_frames
                                   : log.unknown_frames)++;
  }
}

}  // namespace zenith::bench::replay
