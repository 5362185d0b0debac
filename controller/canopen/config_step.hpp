// One configuration step over SDO: write a value, or read an object and check it against an
// expected value or range. Steps carry a human name so that a failure reads like
// "ENC2 0x6001:00 encoder resolution: read 4096, expected 65536".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "controller/canopen/sdo_client.hpp"

namespace zenith::ctl::canopen {

/// CiA 301 basic data types of the objects the master touches.
enum class ValueType : std::uint8_t { kU8, kU16, kU32, kI8, kI16, kI32 };

constexpr std::uint8_t size_of(ValueType type) noexcept {
  switch (type) {
    case ValueType::kU8:
    case ValueType::kI8:
      return 1;
    case ValueType::kU16:
    case ValueType::kI16:
      return 2;
    case ValueType::kU32:
    case ValueType::kI32:
      return 4;
  }
  return 4;
}

/// The number `raw` (its low size_of(type) bytes) stands for: sign-extended for the signed types.
std::int64_t numeric_value(ValueType type, std::uint32_t raw) noexcept;

enum class StepAction : std::uint8_t { kWrite, kExpect };

struct ConfigStep {
  std::string_view name;  ///< "encoder resolution"; static storage
  StepAction action = StepAction::kWrite;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  ValueType type = ValueType::kU32;
  std::uint32_t value = 0;          ///< kWrite: the raw value
  std::uint32_t mask = 0xFFFFFFFF;  ///< kExpect: the bits compared (e.g. the profile of 0x1000)
  std::int64_t min = 0;             ///< kExpect: accepted range of numeric_value(value & mask)
  std::int64_t max = 0;
  std::uint8_t read_attempts = 1;  ///< kExpect: reads before a mismatch fails (values that
                                   ///< settle, such as 0x6061 after 0x6060)
  std::int64_t reread_interval_ns = 0;

  static constexpr ConfigStep write(std::string_view name, std::uint16_t index,
                                    std::uint8_t subindex, ValueType type,
                                    std::uint32_t value) noexcept {
    ConfigStep s;
    s.name = name;
    s.action = StepAction::kWrite;
    s.index = index;
    s.subindex = subindex;
    s.type = type;
    s.value = value;
    return s;
  }
  static constexpr ConfigStep expect(std::string_view name, std::uint16_t index,
                                     std::uint8_t subindex, ValueType type, std::int64_t min,
                                     std::int64_t max, std::uint32_t mask = 0xFFFFFFFF) noexcept {
    ConfigStep s;
    s.name = name;
    s.action = StepAction::kExpect;
    s.index = index;
    s.subindex = subindex;
    s.type = type;
    s.min = min;
    s.max = max;
    s.mask = mask;
    return s;
  }
};

/// A node's steps, in order; fixed capacity.
class StepList {
 public:
  static constexpr std::size_t kCapacity = 24;
  /// False (and nothing added) when full.
  bool push(const ConfigStep& step) noexcept;
  std::size_t size() const noexcept { return size_; }
  const ConfigStep& operator[](std::size_t i) const noexcept { return steps_[i]; }
  void clear() noexcept { size_ = 0; }

 private:
  std::array<ConfigStep, kCapacity> steps_{};
  std::size_t size_ = 0;
};

enum class StepOutcome : std::uint8_t {
  kOk,
  kSdoFailed,        ///< see StepReport::sdo (abort, timeout, wrong size, protocol error)
  kUnexpectedValue,  ///< kExpect: the value read is outside [min, max]
};

std::string_view to_string(StepOutcome outcome) noexcept;

struct StepReport {
  std::uint8_t node = 0;
  std::string_view node_label;
  ConfigStep step;
  StepOutcome outcome = StepOutcome::kOk;
  SdoResult sdo;                ///< the last transfer of the step
  std::int64_t value_read = 0;  ///< kExpect: numeric_value(read & mask)
  bool ok() const noexcept { return outcome == StepOutcome::kOk; }
};

/// The report as one line into buf (NUL-terminated, cut to fit); returns the text.
std::string_view format_step_report(const StepReport& report, std::span<char> buf) noexcept;

}  // namespace zenith::ctl::canopen
