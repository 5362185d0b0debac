// zenith-acu's published DDS interface: the topic names and the sample types of acu.idl (the
// generated C types of "acu.h"). This library depends on no other controller library, so that a
// reader of the ACU (the bench, tools) can link it alone.
//
// Topics (QoS from tools/dds/qos.hpp):
//   kAcuCommandTopic    AcuCommandSample    to the ACU       reliable_stream_qos (keep all)
//   kAcuAckTopic        AcuAckSample        from the ACU     reliable_stream_qos
//   kAcuTelemetryTopic  AcuTelemetrySample  every cycle      reliable_stream_qos; seq has no gaps
//   kAcuStatusTopic     AcuStatusSample     on a change      latest_state_qos (transient local)
//
// Codes the samples carry (the IDL's constants, zenith_acu_k*, where it has them):
//   AcuCommand.kind                 zenith_acu_kCommand*  (hold 0 ... fault reset 7)
//   AcuCommandAck.result            zenith_acu_kAck*      (accepted 0, rejected 1, applied 2,
//                                                          refused 3)
//   AcuTelemetry/AcuStatus.state    zenith_acu_kState*    (init 0, standby 1, tracking 2,
//                                                          holding 3, fault 4, stopped 5)
//   mode                            0 joint, 1 workspace (ctl::ControlMode)
//   AcuTelemetry.trajectory         ctl::TrajectoryKind: 0 hold, 1 point-to, 2 stow,
//                                   3 program track
//   reaction                        ctl::Reaction (controller/supervision/supervisor.hpp):
//                                   0 none, 1 hold, 2 quick stop, 3 disable
//   faults                          bits 0..7 ctl::FaultCode (supervisor.hpp), bit 8 start-up
//                                   failed, bit 9 drive not enabled, bit 10 foreign RPDO (another
//                                   node on a drive's RPDO COB-ID) (controller/acu/acu_phase.hpp)
//   AcuTelemetry.drive_state[3]     ctl::canopen::DriveState (controller/canopen/cia402.hpp),
//                                   the CiA 402 state decoded from the statusword:
//                                   0 unknown (no statusword yet), 1 not ready to switch on,
//                                   2 switch on disabled, 3 ready to switch on, 4 switched on,
//                                   5 operation enabled, 6 quick stop active,
//                                   7 fault reaction active, 8 fault,
//                                   9 invalid (no CiA 402 state)
// The ACU checks these numbers against its enums at compile time (telemetry_fill.cpp).
#pragma once

#include "acu.h"

namespace zenith::ctl {

inline constexpr const char* kAcuCommandTopic = "zenith/acu/command";
inline constexpr const char* kAcuAckTopic = "zenith/acu/ack";
inline constexpr const char* kAcuTelemetryTopic = "zenith/acu/telemetry";
inline constexpr const char* kAcuStatusTopic = "zenith/acu/status";

using AcuCommandSample = zenith_acu_AcuCommand;
using AcuAckSample = zenith_acu_AcuCommandAck;
using AcuTelemetrySample = zenith_acu_AcuTelemetry;
using AcuStatusSample = zenith_acu_AcuStatus;

}  // namespace zenith::ctl
