// What the plant core gives out, as seams: the frames its nodes emit, and the ground truth with
// its events. zenith-plant puts them on the bus and on DDS; in-process harnesses take them
// directly. The truth types are the IDL's (tools/dds/contract/plant_truth.idl), so a sample is filled
// once, in the form the bench reads.
#pragma once

#include <cstdint>
#include <string_view>

#include "plant/canopen/frame_sink.hpp"
#include "plant_truth.h"

namespace zenith::plant {

using TruthSample = zenith_plant_PlantTruth;
using FaultCommandSample = zenith_plant_PlantFaultCommand;

/// Receives every frame a node emitted, in order; due_ns is ArrayFrameSink::kNoDueTime for a
/// frame that is due at once.
struct PlantFrameOutput {
  virtual ~PlantFrameOutput() = default;
  virtual void send(const canopen::EmittedFrame& frame) noexcept = 0;
};

/// Receives the truth samples and events; false: refused (counted as dropped by the core).
struct TruthOutput {
  virtual ~TruthOutput() = default;
  virtual bool publish(TruthSample& truth) noexcept = 0;
  virtual bool event(std::int64_t t_ns, std::string_view kind, std::string_view target,
                     std::string_view fault, std::string_view detail, double value) noexcept = 0;
};

}  // namespace zenith::plant
