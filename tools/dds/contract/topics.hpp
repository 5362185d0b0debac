// Zenith's DDS contract in C++: each topic's name, sample type (the C types idlc generates from
// acu.idl and plant_truth.idl) and QoS, for every writer and reader of it: the controller, the
// plant and the bench. A process opens its writers and readers from these, so both ends of a
// topic agree by construction.
//
//   kAcuCommand         "zenith/acu/command"          reliable stream  from the bench
//   kAcuAck             "zenith/acu/ack"              reliable stream  from the ACU
//   kAcuTelemetry       "zenith/acu/telemetry"        reliable stream  from the ACU, every cycle
//   kAcuStatus          "zenith/acu/status"           latest state     from the ACU, on a change
//   kPlantTruth         "zenith/plant/truth"          reliable stream  from the plant
//   kPlantEvent         "zenith/plant/event"          reliable stream  from the plant
//   kPlantFaultCommand  "zenith/plant/fault_command"  reliable stream  from the bench
//
// The codes the samples carry are the IDL's constants (zenith_acu_kState*, kCommand*, kAck*,
// kMode*, kReaction*, kTrajectory*) and the CiA 402 state of cia402_state.hpp.
#pragma once

#include <dds/dds.h>

#include <cstdint>

#include "acu.h"
#include "plant_truth.h"
#include "tools/dds/entity.hpp"
#include "tools/dds/participant.hpp"
#include "tools/dds/qos.hpp"

namespace zenith::dds::contract {

using AcuCommandSample = zenith_acu_AcuCommand;
using AcuAckSample = zenith_acu_AcuCommandAck;
using AcuTelemetrySample = zenith_acu_AcuTelemetry;
using AcuStatusSample = zenith_acu_AcuStatus;
using PlantTruthSample = zenith_plant_PlantTruth;
using PlantEventSample = zenith_plant_PlantEvent;
using PlantFaultCommandSample = zenith_plant_PlantFaultCommand;

/// The two QoS of qos.hpp: a stream keeps every sample, a state its newest for late readers.
enum class TopicQos : std::uint8_t { kReliableStream, kLatestState };

template <class Sample>
struct Topic {
  const char* name;
  const dds_topic_descriptor_t* type;
  TopicQos qos;
};

inline constexpr Topic<AcuCommandSample> kAcuCommand{
    "zenith/acu/command", &zenith_acu_AcuCommand_desc, TopicQos::kReliableStream};
// Acks are a stream (every one matters), not a latest value.
inline constexpr Topic<AcuAckSample> kAcuAck{"zenith/acu/ack", &zenith_acu_AcuCommandAck_desc,
                                             TopicQos::kReliableStream};
inline constexpr Topic<AcuTelemetrySample> kAcuTelemetry{
    "zenith/acu/telemetry", &zenith_acu_AcuTelemetry_desc, TopicQos::kReliableStream};
inline constexpr Topic<AcuStatusSample> kAcuStatus{"zenith/acu/status", &zenith_acu_AcuStatus_desc,
                                                   TopicQos::kLatestState};
inline constexpr Topic<PlantTruthSample> kPlantTruth{
    "zenith/plant/truth", &zenith_plant_PlantTruth_desc, TopicQos::kReliableStream};
inline constexpr Topic<PlantEventSample> kPlantEvent{
    "zenith/plant/event", &zenith_plant_PlantEvent_desc, TopicQos::kReliableStream};
inline constexpr Topic<PlantFaultCommandSample> kPlantFaultCommand{
    "zenith/plant/fault_command", &zenith_plant_PlantFaultCommand_desc, TopicQos::kReliableStream};

/// A new QoS object for `qos` (reliable_stream_qos() or latest_state_qos()).
QosPtr make_qos(TopicQos qos);

/// A writer of `topic`, with its QoS. Throws DdsError.
template <class Sample>
Entity make_writer(Participant& participant, const Topic<Sample>& topic) {
  return dds::make_writer(participant, *topic.type, topic.name, make_qos(topic.qos).get());
}

/// A reader of `topic`, with its QoS. Throws DdsError.
template <class Sample>
Entity make_reader(Participant& participant, const Topic<Sample>& topic) {
  return dds::make_reader(participant, *topic.type, topic.name, make_qos(topic.qos).get());
}

/// A typed reader of `topic` (fixed-size samples only, as dds::Reader), with its QoS.
template <class Sample>
Reader<Sample> make_typed_reader(Participant& participant, const Topic<Sample>& topic) {
  return Reader<Sample>(participant, *topic.type, topic.name, make_qos(topic.qos).get());
}

}  // namespace zenith::dds::contract
