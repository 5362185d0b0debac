#include "bench/replay/cycles.hpp"

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sync.hpp"

namespace zenith::bench::replay {
namespace {

/// The leg (1..3) whose drive `id` is the RPDO1 of; 0 otherwise.
int rpdo1_leg(std::uint32_t id, const can::NodeMap& nodes) {
  if (can::function_code_of(id) != can::kIdRpdo1Base) return 0;
  const can::NodeInfo info = can::find_node(nodes, can::node_of(id));
  return info.role == can::NodeRole::kDrive ? info.leg : 0;
}

// One frame at a time into `out`.
void add_frame(const LoggedFrame& lf, const can::NodeMap& nodes, ControllerOutput& out) {
  const can::CanFrame& f = lf.frame;
  if ((f.flags & (can::kFlagExtended | can::kFlagError)) != 0) return;

  if (f.id == can::kIdSync) {
    can::Sync sync;
    const can::DecodeResult r = can::decode(f, sync);
    if (!r.ok()) {
      out.bad_frames.push_back({lf.t_ns, f.id, r, lf.line_number});
      return;
    }
    ControllerCycle cycle;
    cycle.sync_ns = lf.t_ns;
    cycle.sync_counter_or_none = sync.counter;
    out.cycles.push_back(cycle);
    return;
  }

  const int leg = rpdo1_leg(f.id, nodes);
  if (leg == 0) return;
  can::DriveCommand command;
  const can::DecodeResult r = can::decode(f, command);
  if (!r.ok()) {
    out.bad_frames.push_back({lf.t_ns, f.id, r, lf.line_number});
    return;
  }
  if (out.cycles.empty()) {
    ++out.outputs_before_first_sync;
    return;
  }
  std::optional<DriveOutput>& slot = out.cycles.back().drives[static_cast<std::size_t>(leg - 1)];
  if (slot) {
    ++out.repeated_outputs;
    return;
  }
  slot = DriveOutput{command.controlword, command.target_position_pu, lf.t_ns};
}

}  // namespace

ControllerOutput controller_cycles(const std::vector<LoggedFrame>& frames,
                                   const can::NodeMap& nodes) {
  ControllerOutput out;
  for (const LoggedFrame& f : frames) add_frame(f, nodes, out);
  return out;
}

ControllerOutput controller_cycles(const LogFrames& frames, const can::NodeMap& nodes) {
  ControllerOutput out;
  for (const LoggedFrame& f : frames) add_frame(f, nodes, out);
  return out;
}

}  // namespace zenith::bench::replay
