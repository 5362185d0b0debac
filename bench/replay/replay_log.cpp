#include "bench/replay/replay_log.hpp"

#include <fmt/format.h>

#include <optional>
#include <set>
#include <stdexcept>

#include "bench/replay/log_stream.hpp"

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
    case can::kIdTpdo1Base:  // encoder position, drive status or receiver level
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

struct LogFrames::Source {
  std::filesystem::path path;
  can::InterfaceMap interfaces;
  BusRoles roles;
  std::optional<std::string> iface;  ///< only this interface's frames
  std::int64_t start_ns = 0;
  FileIdentity identity;
  std::size_t frames = 0;  ///< as many as the first reading found
  /// The interfaces' names (after remapping), which the frames' `iface` views (at most
  /// kMaxLogInterfaces: the stream refuses more).
  std::set<std::string, std::less<>> names;
};

struct LogFrames::iterator::Cursor {
  explicit Cursor(std::shared_ptr<const Source> s)
      : source(std::move(s)), stream(source->path, {source->interfaces, 0}) {
    if (stream.identity() != source->identity) changed();
  }
  [[noreturn]] void changed() const {
    throw LogError(fmt::format("log {} changed since it was first read", source->path.string()));
  }
  // The next frame into `frame`; false at the end.
  bool advance() {
    can::LogRecord r;
    while (stream.next(r)) {
      if (source->iface && r.iface != *source->iface) continue;
      const auto name = source->names.find(r.iface);
      if (name == source->names.end()) changed();
      frame = {r.t_ns - source->start_ns, r.frame, *name, classify(r.frame, source->roles),
               r.line_number};
      if (++count > source->frames) changed();
      return true;
    }
    if (count != source->frames) changed();
    return false;
  }
  std::shared_ptr<const Source> source;
  LogStream stream;
  LoggedFrame frame;
  std::size_t count = 0;
};

LogFrames::iterator LogFrames::begin() const {
  if (!source_ || size_ == 0) return {};
  auto cursor = std::make_shared<iterator::Cursor>(source_);
  return cursor->advance() ? iterator(std::move(cursor)) : iterator();
}

LogFrames::iterator LogFrames::end() const { return {}; }

const LoggedFrame& LogFrames::iterator::operator*() const noexcept { return cursor_->frame; }

LogFrames::iterator& LogFrames::iterator::operator++() {
  if (!cursor_->advance()) cursor_.reset();
  return *this;
}

// One reading of the file, counting what RecordedLog says of it.
class FramePass {
 public:
  static RecordedLog read(const std::shared_ptr<LogFrames::Source>& source,
                          std::set<std::string>* interfaces_seen) {
    RecordedLog log;
    LogStream stream(source->path, {source->interfaces, 1000});
    source->identity = stream.identity();
    can::LogRecord r;
    bool first = true;
    std::size_t frames = 0;
    while (stream.next(r)) {
      if (interfaces_seen != nullptr) interfaces_seen->insert(r.iface);
      const std::string_view name = *source->names.insert(r.iface).first;
      if (first && !source->iface) source->start_ns = r.t_ns;
      first = false;
      if (source->iface && r.iface != *source->iface) continue;
      const Side side = classify(r.frame, source->roles);
      ++frames;
      log.frames.last_ = {r.t_ns - source->start_ns, r.frame, name, side, r.line_number};
      switch (side) {
        case Side::kPlant:
          ++log.plant_frames;
          break;
        case Side::kController:
          ++log.controller_frames;
          break;
        case Side::kUnknown: {
          ++log.unknown_frames;
          const std::uint32_t key = unknown_id_key(r.frame);
          if (auto it = log.unknown_ids.find(key); it != log.unknown_ids.end()) {
            ++it->second;
          } else if (log.unknown_ids.size() < kMaxUnknownIds) {
            log.unknown_ids.emplace(key, 1);
          } else {
            ++log.unknown_frames_of_further_ids;
          }
          break;
        }
      }
    }
    source->frames = frames;
    log.start_ns = source->start_ns;
    log.malformed_lines = stream.malformed_lines();
    log.errors = stream.errors();
    log.frames.size_ = frames;
    log.frames.source_ = source;
    if (frames == 0 && !source->iface) {
      std::string why =
          fmt::format("{} lines, {} malformed", stream.lines(), stream.malformed_lines());
      if (!stream.errors().empty()) {
        why += fmt::format("; line {}: {}", stream.errors().front().line_number,
                           stream.errors().front().message);
      }
      throw std::runtime_error(
          fmt::format("log {} holds no CAN frame ({})", source->path.string(), why));
    }
    return log;
  }

  static const LogFrames::Source& source_of(const RecordedLog& log) { return *log.frames.source_; }
};

RecordedLog load_log(const std::filesystem::path& path, const can::InterfaceMap& interfaces,
                     const BusRoles& roles) {
  auto source = std::make_shared<LogFrames::Source>();
  source->path = path;
  source->interfaces = interfaces;
  source->roles = roles;
  return FramePass::read(source, nullptr);
}

void keep_interface(RecordedLog& log, const std::string& iface) {
  if (log.frames.empty()) throw std::runtime_error("the log has no frame on interface " + iface);
  const LogFrames::Source& kept_before = FramePass::source_of(log);
  if (kept_before.iface && *kept_before.iface != iface) {  // kept to one interface already
    throw std::runtime_error("the log has no frame on interface " + iface + " (it has " +
                             *kept_before.iface + ")");
  }
  auto source = std::make_shared<LogFrames::Source>(kept_before);
  source->iface = iface;
  std::set<std::string> seen;
  RecordedLog kept = FramePass::read(source, &seen);
  if (kept.frames.empty()) {
    std::string names;
    for (const auto& n : seen) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error("the log has no frame on interface " + iface + " (it has " + names +
                             ")");
  }
  log = std::move(kept);
}

}  // namespace zenith::bench::replay
