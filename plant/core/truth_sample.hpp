// One ground-truth sample of the plant core at the model's time: the mechanism, the boresight
// in the mount and on the sky, each drive's and encoder's state, the active faults.
#pragma once

#include "plant/core/plant_outputs.hpp"

namespace zenith::plant {

class PlantCore;

/// seq and events_published are left for the publisher.
TruthSample truth_sample(const PlantCore& core);

}  // namespace zenith::plant
