#include "plant/faults/fault_kind.hpp"

#include <fmt/format.h>

#include <charconv>

namespace zenith::plant {

std::optional<FaultKind> fault_kind_from_string(std::string_view name) noexcept {
  for (const auto& k : kFaultKinds) {
    if (k.name == name) return k.kind;
  }
  return std::nullopt;
}

std::string to_string(const FaultTarget& target) {
  switch (target.type) {
    case TargetType::kEncoder:
      return fmt::format("encoder_{}", target.index + 1);
    case TargetType::kDrive:
      return fmt::format("drive_{}", target.index + 1);
    case TargetType::kLeg:
      return fmt::format("leg_{}", target.index + 1);
    case TargetType::kReceiver:
      return "receiver";
    case TargetType::kMechanism:
      break;
  }
  return "mechanism";
}

std::optional<FaultTarget> fault_target_from_string(std::string_view name) noexcept {
  if (name == "mechanism") return FaultTarget{TargetType::kMechanism, 0};
  if (name == "receiver") return FaultTarget{TargetType::kReceiver, 0};
  struct Prefix {
    std::string_view text;
    TargetType type;
  };
  for (const Prefix p : {Prefix{"encoder_", TargetType::kEncoder},
                         Prefix{"drive_", TargetType::kDrive}, Prefix{"leg_", TargetType::kLeg}}) {
    if (name.size() == p.text.size() + 1 && name.substr(0, p.text.size()) == p.text) {
      const char digit = name.back();
      if (digit >= '1' && digit <= '3') {
        return FaultTarget{p.type, static_cast<std::uint8_t>(digit - '1')};
      }
    }
  }
  return std::nullopt;
}

bool accepts(const FaultKindInfo& kind, const FaultTarget& target) noexcept {
  switch (target.type) {
    case TargetType::kEncoder:
      return kind.encoder;
    case TargetType::kDrive:
      return kind.drive;
    case TargetType::kLeg:
      return kind.leg;
    case TargetType::kMechanism:
      return kind.mechanism;
    case TargetType::kReceiver:
      return kind.receiver;
  }
  return false;
}

}  // namespace zenith::plant
