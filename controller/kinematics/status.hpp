// Status values of the controller kinematics. The per-cycle functions never throw; they return
// one of these and leave their outputs untouched unless the status is kOk.
#pragma once

#include <string_view>

namespace zenith::ctl {

enum class KinStatus {
  kOk,
  kInvalidInput,         ///< NaN or infinite input, or a non-unit direction
  kBelowElevationLimit,  ///< elevation under the workspace limit (pointing is otherwise fine)
  kUnreachable,          ///< a leg cannot close: |D_i| > ρ_i, or the estimate is non-physical
  kIllConditioned,       ///< reachable, but inside the conditioning margin of a singularity
  kDegenerate,           ///< middle joints collinear: no mid-plane (estimator)
};

std::string_view to_string(KinStatus status) noexcept;

}  // namespace zenith::ctl
