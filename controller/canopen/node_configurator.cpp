#include "controller/canopen/node_configurator.hpp"

namespace zenith::ctl::canopen {

NodeConfigurator::NodeConfigurator(const NodeSlot& slot, SdoTiming timing) noexcept
    : slot_(slot), sdo_(slot.node_id, timing) {}

void NodeConfigurator::load(const StepList& steps) noexcept {
  cancel();
  steps_ = steps;
  state_ = ConfiguratorState::kIdle;
  done_ = 0;
}

void NodeConfigurator::run(int first, int end, std::int64_t now_ns, FrameOutput& out) noexcept {
  cancel();
  const int size = static_cast<int>(steps_.size());
  next_ = first < 0 ? 0 : first;
  end_ = (end < 0 || end > size) ? size : end;
  done_ = 0;
  report_ = StepReport{};
  report_.node = slot_.node_id;
  report_.node_label = slot_.label;
  if (next_ >= end_) {
    state_ = ConfiguratorState::kDone;
    return;
  }
  state_ = ConfiguratorState::kRunning;
  reads_ = 0;
  start_step(now_ns, out);
}

void NodeConfigurator::start_step(std::int64_t now_ns, FrameOutput& out) noexcept {
  const ConfigStep& step = steps_[static_cast<std::size_t>(next_)];
  SdoRequest request;
  request.index = step.index;
  request.subindex = step.subindex;
  request.size_bytes = size_of(step.type);
  if (step.action == StepAction::kWrite) {
    request.access = SdoAccess::kWrite;
    request.value = step.value;
  } else {
    request.access = SdoAccess::kRead;
    ++reads_;
  }
  waiting_reread_ = false;
  (void)sdo_.start(request, now_ns, out);  // idle here: the previous transfer has ended
}

void NodeConfigurator::conclude(const SdoResult& result, FrameOutput& out) noexcept {
  const ConfigStep& step = steps_[static_cast<std::size_t>(next_)];
  report_.step = step;
  report_.sdo = result;
  report_.value_read = 0;
  if (!result.ok()) {
    report_.outcome = StepOutcome::kSdoFailed;
    state_ = ConfiguratorState::kFailed;
    return;
  }
  if (step.action == StepAction::kExpect) {
    report_.value_read = numeric_value(step.type, result.value & step.mask);
    if (report_.value_read < step.min || report_.value_read > step.max) {
      if (reads_ < step.read_attempts) {
        waiting_reread_ = true;  // the value may still be settling: read again later
        reread_at_ns_ = result.t_ns + step.reread_interval_ns;
        return;
      }
      report_.outcome = StepOutcome::kUnexpectedValue;
      state_ = ConfiguratorState::kFailed;
      return;
    }
  }
  report_.outcome = StepOutcome::kOk;
  ++done_;
  ++next_;
  reads_ = 0;
  if (next_ >= end_) {
    state_ = ConfiguratorState::kDone;
    return;
  }
  start_step(result.t_ns, out);
}

void NodeConfigurator::on_sdo_frame(const can::TimedFrame& frame, FrameOutput& out) noexcept {
  if (!sdo_.on_response(frame, out) || state_ != ConfiguratorState::kRunning) return;
  SdoResult result;
  if (sdo_.take_result(result)) conclude(result, out);
}

void NodeConfigurator::advance(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (state_ != ConfiguratorState::kRunning) return;
  if (waiting_reread_) {
    if (now_ns >= reread_at_ns_) start_step(now_ns, out);
    return;
  }
  sdo_.advance(now_ns, out);
  SdoResult result;
  if (sdo_.take_result(result)) conclude(result, out);
}

void NodeConfigurator::cancel() noexcept {
  sdo_.cancel();
  waiting_reread_ = false;
  if (state_ == ConfiguratorState::kRunning) state_ = ConfiguratorState::kIdle;
}

}  // namespace zenith::ctl::canopen
