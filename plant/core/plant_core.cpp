#include "plant/core/plant_core.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "plant/core/truth_sample.hpp"
#include "plant/physics/assembly_draw.hpp"

namespace zenith::plant {
namespace {

double lsb_rad(const UpperEncoder& encoder) { return encoder.lsb_rad(); }

bool is_bus_fault(FaultKind kind) {
  return kind == FaultKind::kBusDrop || kind == FaultKind::kBusDelay ||
         kind == FaultKind::kBusCorrupt;
}

canopen::EncoderConfig encoder_config(const PlantSetup& setup, const UpperEncoder& sensor,
                                      int leg) {
  const auto i = static_cast<std::size_t>(leg);
  canopen::EncoderConfig ec;
  ec.node_id = setup.nodes.encoder_nodes[i];
  ec.identity.serial_number = 0x1000u + static_cast<std::uint32_t>(leg);
  ec.heartbeat_ms = setup.canopen.heartbeat_ms;
  ec.clock_drift_ppm = sensor.params().clock_drift_ppm;
  ec.physical_counts_per_rev = sensor.counts_per_rev();
  ec.counts_per_rev = sensor.counts_per_rev();
  ec.cyclic_timer_ms = setup.canopen.encoder_cyclic_timer_ms;
  ec.transmission_type = setup.canopen.encoder_transmission_type;
  return ec;
}

canopen::DriveConfig drive_config(const PlantSetup& setup, int leg) {
  const auto i = static_cast<std::size_t>(leg);
  canopen::DriveConfig dc;
  dc.node_id = setup.nodes.drive_nodes[i];
  dc.identity.serial_number = 0x2000u + static_cast<std::uint32_t>(leg);
  dc.heartbeat_ms = setup.canopen.heartbeat_ms;
  dc.following_error_window_pu = setup.canopen.following_error_window_pu;
  dc.following_error_timeout_ms = setup.canopen.following_error_timeout_ms;
  dc.rpdo_timeout_ms = setup.canopen.rpdo_timeout_ms;
  return dc;
}

}  // namespace

// The encoder node asks for its position at the instant it transmits; the sensor model reads the
// physics' beta history, which runs on physics time (0 at the plant's start).
class PlantCore::EncoderAdapter final : public canopen::EncoderSource {
 public:
  EncoderAdapter(UpperEncoder& encoder, const std::int64_t& t0_ns)
      : encoder_(encoder), t0_ns_(t0_ns) {}
  std::uint32_t position_counts(std::int64_t transmit_ns) noexcept override {
    return encoder_.position_counts(transmit_ns - t0_ns_);
  }

 private:
  UpperEncoder& encoder_;
  const std::int64_t& t0_ns_;
};

// The receiver node's source: the RF model, with the node's averaging time and lock threshold
// (0x2110, 0x2111, writable by SDO) handed to it before each reading.
class PlantCore::ReceiverAdapter final : public canopen::ReceiverSource {
 public:
  explicit ReceiverAdapter(rf::ReceiverModel& model) : model_(model) {}
  void attach(const canopen::ReceiverNode& node) noexcept { node_ = &node; }
  canopen::ReceiverReading reading_at(std::int64_t transmit_ns) noexcept override {
    if (node_ != nullptr) {
      model_.set_averaging_time_ms(node_->averaging_time_ms());
      model_.set_lock_threshold_dbhz(node_->lock_threshold_dbhz());
    }
    return model_.reading_at(transmit_ns);
  }

 private:
  rf::ReceiverModel& model_;
  const canopen::ReceiverNode* node_ = nullptr;
};

namespace {

canopen::ReceiverConfig receiver_config(const PlantSetup& setup) {
  canopen::ReceiverConfig c;
  c.node_id = setup.nodes.receiver_node;
  c.heartbeat_ms = setup.canopen.heartbeat_ms;
  c.averaging_time_ms = static_cast<std::uint16_t>(setup.rf->receiver.averaging_time_ms);
  c.lock_threshold_centi_dbhz =
      static_cast<std::uint16_t>(std::lround(setup.rf->receiver.lock_threshold_dbhz * 100.0));
  return c;
}

}  // namespace

PlantCore::PlantCore(const PlantSetup& setup, PlantFrameOutput& frames, TruthOutput* truth)
    : setup_(setup),
      frames_(frames),
      truth_(truth),
      model_(std::make_unique<PlantModel>(setup.params, setup.geometry)),
      scaling_{setup.canopen.drive_pu_per_rev},
      faults_(setup.faults) {
  truth_period_ns_ = std::llround(1e9 / setup.truth_rate_hz);
  for (int leg = 0; leg < 3; ++leg) {
    const auto i = static_cast<std::size_t>(leg);
    UpperEncoder& sensor = model_->encoder(leg);
    sources_[i] = std::make_unique<EncoderAdapter>(sensor, t0_ns_);
    encoders_[i] =
        std::make_unique<canopen::EncoderNode>(encoder_config(setup, sensor, leg), *sources_[i]);
    drives_[i] = std::make_unique<canopen::DriveNode>(drive_config(setup, leg));
  }
  if (setup.rf) {
    rx_model_ = std::make_unique<rf::ReceiverModel>(
        *setup.rf, plant_stream_seed(setup.params, PlantStream::receiver),
        model_->physics().step_ns());
    rx_source_ = std::make_unique<ReceiverAdapter>(*rx_model_);
    receiver_ = std::make_unique<canopen::ReceiverNode>(receiver_config(setup), *rx_source_);
    rx_source_->attach(*receiver_);
  }
}

PlantCore::~PlantCore() = default;

void PlantCore::start(std::int64_t now_ns) {
  t0_ns_ = now_ns;
  // Fault times are relative to the start: rebuild the timeline on the caller's clock.
  std::vector<FaultSpec> absolute = setup_.faults;
  for (FaultSpec& f : absolute) {
    f.start_ns += now_ns;
    if (f.end_ns != kNever) f.end_ns += now_ns;
  }
  faults_ = FaultTimeline(std::move(absolute));
}

void PlantCore::power_on() {
  publish_truth();
  next_truth_ns_ = t0_ns_ + truth_period_ns_;
  for (auto& node : drives_) node->power_on(t0_ns_, sink_);
  for (auto& node : encoders_) node->power_on(t0_ns_, sink_);
  if (receiver_) receiver_->power_on(t0_ns_, sink_);
  flush();
}

std::int64_t PlantCore::next_deadline_ns() const noexcept {
  std::int64_t t = faults_.next_change_ns();
  for (const auto& node : drives_) t = std::min(t, node->next_deadline_ns());
  for (const auto& node : encoders_) t = std::min(t, node->next_deadline_ns());
  if (receiver_) t = std::min(t, receiver_->next_deadline_ns());
  return t;
}

void PlantCore::on_frame(const can::TimedFrame& frame) {
  // Faults and node deadlines before this frame were handled at their own deadlines; the frame
  // itself may come a little after (real time) or exactly at (virtual time) its timestamp.
  advance_model(frame.t_ns);
  apply_due_faults(frame.t_ns);
  feedback_to_nodes();
  for (auto& node : drives_) node->on_frame(frame, sink_);
  for (auto& node : encoders_) node->on_frame(frame, sink_);
  if (receiver_) receiver_->on_frame(frame, sink_);
  demands_to_physics();
  flush();
}

void PlantCore::on_deadline(std::int64_t now_ns) {
  advance_model(now_ns);
  apply_due_faults(now_ns);
  feedback_to_nodes();
  for (auto& node : drives_) node->advance(now_ns, sink_);
  for (auto& node : encoders_) node->advance(now_ns, sink_);
  if (receiver_) receiver_->advance(now_ns, sink_);
  demands_to_physics();
  flush();
}

void PlantCore::advance_to(std::int64_t t_ns) { advance_model(t_ns); }

void PlantCore::inject_drive_fault(int leg, std::uint16_t error_code, std::int64_t now_ns) {
  advance_model(now_ns);
  feedback_to_nodes();
  drive(leg).inject_fault(error_code, now_ns, sink_);
  demands_to_physics();
  flush();
}

void PlantCore::advance_model(std::int64_t t_ns) {
  PlantPhysics& physics = model_->physics();
  const std::int64_t target = t_ns - t0_ns_;
  while (physics.time_ns() < target) {
    physics.step();
    ++stats_.physics_steps;
    if (rx_model_) update_receiver_model();
    if (t0_ns_ + physics.time_ns() >= next_truth_ns_) {
      publish_truth();
      next_truth_ns_ += truth_period_ns_;
    }
  }
  publish_model_events();
}

void PlantCore::update_receiver_model() {
  // The true boresight on the sky, through the true site, as the truth's (truth_sample.cpp).
  const MechanismTruth mt = model_->physics().truth();
  const SitePointing sky = model_->site().pointing(mt.boresight.direction_base);
  rx_model_->update(t0_ns_ + mt.time_ns, sky.direction_site);
}

void PlantCore::feedback_to_nodes() {
  for (int leg = 0; leg < 3; ++leg) {
    const DriveFeedback fb = model_->physics().feedback(leg);
    canopen::DriveFeedback out;
    out.position_actual_pu = can::drive_rad_to_pu(scaling_, fb.position_joint_rad);
    out.velocity_actual_pu_s = can::drive_rad_s_to_pu_s(scaling_, fb.velocity_joint_rad_s);
    out.following_error_pu = can::drive_rad_to_pu(scaling_, fb.following_error_rad);
    out.standstill = fb.standstill;
    out.internal_limit = fb.at_limit;
    drive(leg).set_feedback(out);
  }
}

void PlantCore::demands_to_physics() {
  for (int leg = 0; leg < 3; ++leg) {
    const canopen::DriveDemand& d = drive(leg).demand();
    DriveDemand out;
    out.enabled = d.power_stage_enabled;
    out.quick_stop = d.quick_stop_active || d.halt;
    out.target_joint_rad = can::drive_pu_to_rad(scaling_, d.csp_target_pu);
    out.target_sync_ns = d.target_latched_ns - t0_ns_;
    out.target_count = static_cast<std::uint32_t>(d.latched_target_count);
    model_->physics().set_demand(leg, out);
  }
}

void PlantCore::apply_due_faults(std::int64_t now_ns) {
  FaultTransition transition;
  while (faults_.pop_due(now_ns, transition)) {
    ++stats_.fault_transitions;
    apply_fault(transition);
  }
}

void PlantCore::apply_fault(const FaultTransition& tr) {
  const FaultSpec& f = *tr.fault;
  const bool on = tr.start;
  const int leg = f.target.index;
  PlantPhysics& physics = model_->physics();
  UpperEncoderFaults enc = model_->encoder(leg).faults();
  DriveFaults drv = physics.drive(leg).faults();
  std::string detail;
  switch (f.kind) {
    case FaultKind::kStuck:
      enc.stuck = on;
      break;
    case FaultKind::kDropout:
      encoder(leg).set_pdo_silent(on);
      break;
    case FaultKind::kNoiseBurst:
      enc.extra_noise_sigma_rad = on ? f.value * lsb_rad(model_->encoder(leg)) : 0.0;
      break;
    case FaultKind::kJump:
      enc.jump_rad = on ? f.value * lsb_rad(model_->encoder(leg)) : 0.0;
      break;
    case FaultKind::kAddedLatency:
      enc.added_latency_ns = on ? std::llround(f.value * 1e6) : 0;
      break;
    case FaultKind::kHeartbeatStop:
      if (f.target.type == TargetType::kEncoder) {
        encoder(leg).set_heartbeat_stopped(on);
      } else {
        drive(leg).set_heartbeat_stopped(on);
      }
      break;
    case FaultKind::kDriveFault:
      // A drive fault latches in the drive until the master resets it; its end only ends the
      // cause (a reset before then would succeed anyway: docs/plant.md).
      if (on) drive(leg).inject_fault(static_cast<std::uint16_t>(f.value), tr.t_ns, sink_);
      detail = fmt::format("EMCY 0x{:04X}", static_cast<unsigned>(f.value));
      break;
    case FaultKind::kStall:
      drv.stall = on;
      break;
    case FaultKind::kFollowingError:
      drv.added_following_error_rad = on ? f.value * M_PI / 180.0 : 0.0;
      break;
    case FaultKind::kJam:
      drv.jammed = on;
      break;
    case FaultKind::kWindGust:
      if (on) {
        const std::int64_t length = f.end_ns == kNever ? INT64_MAX / 4 : f.end_ns - f.start_ns;
        physics.set_wind_gust({f.value, tr.t_ns - t0_ns_, length});
      }
      break;
    case FaultKind::kBusDrop:
    case FaultKind::kBusDelay:
    case FaultKind::kBusCorrupt:
      break;  // the bus applies them (the caller installs them); recorded here for the truth
    case FaultKind::kRainFade:
    case FaultKind::kBlockage:
    case FaultKind::kInterference:
    case FaultKind::kReceiverUnlock:
      apply_receiver_fault(f, on, tr.t_ns);
      break;
  }
  model_->encoder(leg).set_faults(enc);
  physics.set_drive_faults(leg, drv);
  event(tr.t_ns, on ? "fault_start" : "fault_end", to_string(f.target),
        std::string(to_string(f.kind)).c_str(), detail, f.value);
}

void PlantCore::apply_receiver_fault(const FaultSpec& f, bool on, std::int64_t t_ns) {
  if (!rx_model_) return;  // refused at load and on command; nothing to act on
  switch (f.kind) {
    case FaultKind::kRainFade:
      // At its end the fade clears over the same ramp, from wherever it has got to.
      rx_model_->set_fade(t_ns, on ? f.value : 0.0, std::llround(f.value2 * 1e9));
      break;
    case FaultKind::kBlockage:
      rx_model_->set_blockage_db(on ? f.value : 0.0);
      break;
    case FaultKind::kInterference:
      if (on) {
        rx_model_->set_interference_db(f.value);
      } else {
        rx_model_->clear_interference();
      }
      break;
    case FaultKind::kReceiverUnlock:
      rx_model_->set_forced_unlock(on);
      break;
    default:
      break;
  }
}

void PlantCore::command_fault(const FaultCommandSample& c, std::int64_t now_ns) {
  const auto kind = fault_kind_from_string(c.kind);
  const auto target = fault_target_from_string(c.target);
  if (!kind || !target || !accepts(info(*kind), *target) || is_bus_fault(*kind)) {
    event(now_ns, "fault_rejected", c.target, c.kind,
          "unknown kind or target, or a bus fault (give those in the config)", c.value);
    return;
  }
  if (target->type == TargetType::kReceiver && !rx_model_) {
    event(now_ns, "fault_rejected", c.target, c.kind, "the plant has no receiver", c.value);
    return;
  }
  FaultSpec f;
  f.kind = *kind;
  f.target = *target;
  f.start_ns = t0_ns_ + c.at_ns;
  f.end_ns = c.duration_ns > 0 ? f.start_ns + c.duration_ns : kNever;
  f.value = *kind == FaultKind::kDriveFault ? static_cast<double>(c.code) : c.value;
  // The command has one magnitude: a commanded rain fade is a step (ramp 0).
  faults_.add(f, now_ns);
}

void PlantCore::publish_truth() {
  if (truth_ == nullptr) return;
  TruthSample t = truth_sample(*this);
  if (truth_->publish(t)) {
    ++stats_.truth_samples;
  } else {
    ++stats_.truth_dropped;
  }
}

void PlantCore::publish_model_events() {
  PlantEvent e;
  if (truth_ == nullptr) {
    while (model_->physics().pop_event(e)) {
    }
    return;
  }
  while (model_->physics().pop_event(e)) {
    const std::string target = e.leg >= 0 ? fmt::format("leg_{}", e.leg + 1) : "mechanism";
    const bool solver =
        e.kind == PlantEventKind::solver_failed || e.kind == PlantEventKind::solver_recovered;
    event(t0_ns_ + e.time_ns, to_string(e.kind), target, "",
          solver ? fmt::format("forward solver: {}", to_string(e.status)) : std::string(), e.value);
  }
}

void PlantCore::event(std::int64_t t_ns, const char* kind, const std::string& target,
                      const char* fault, const std::string& detail, double value) {
  if (truth_ == nullptr) return;
  if (!truth_->event(t_ns, kind, target, fault, detail, value)) ++stats_.truth_dropped;
}

void PlantCore::flush() {
  stats_.sink_overflows += sink_.dropped();
  for (const canopen::EmittedFrame& e : sink_) {
    const std::uint32_t fc = e.frame.id & 0x780;
    const std::uint32_t node = e.frame.id & 0x7F;
    if (fc == 0x180) {
      for (std::size_t i = 0; i < 3; ++i) {
        if (node == setup_.nodes.encoder_nodes[i]) ++encoder_frames_[i];
      }
    }
    frames_.send(e);
  }
  sink_.clear();
}

}  // namespace zenith::plant
