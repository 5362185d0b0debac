// parse_tolerance: the command-line form of Tolerances.
#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "bench/replay/compare.hpp"

namespace zenith::bench::replay {
namespace {

constexpr std::string_view kKnownKeys =
    "target_pu, controlword_mask, sync_ns, cycles, driveN.target_pu, driveN.controlword_mask "
    "(N = 1..3)";

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

[[noreturn]] void fail(std::string_view item, std::string_view why) {
  throw std::invalid_argument(fmt::format("tolerance '{}': {}", item, why));
}

/// A non-negative decimal or 0x-hex integer at most `max`.
std::uint64_t parse_value(std::string_view item, std::string_view text, std::uint64_t max) {
  int base = 10;
  std::string_view digits = text;
  if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    base = 16;
    digits.remove_prefix(2);
  }
  std::uint64_t value = 0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value, base);
  if (digits.empty() || digits[0] == '-' || digits[0] == '+' || ptr != end ||
      ec == std::errc::invalid_argument) {
    fail(item, fmt::format("'{}' is not a non-negative integer (decimal, or hex with 0x)", text));
  }
  if (ec == std::errc::result_out_of_range || value > max) {
    fail(item, fmt::format("{} is above the largest allowed, {}", text, max));
  }
  return value;
}

void apply(std::string_view item, Tolerances& t) {
  const auto eq = item.find('=');
  if (eq == std::string_view::npos) fail(item, "expected key=value, e.g. target_pu=5");
  const std::string_view key = trim(item.substr(0, eq));
  const std::string_view text = trim(item.substr(eq + 1));
  if (key.empty()) fail(item, "no key before '='");
  if (text.empty()) fail(item, fmt::format("no value after '{}='", key));

  constexpr auto kI32Max = static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max());
  constexpr auto kI64Max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  constexpr std::uint64_t kU16Max = 0xFFFF;

  if (key == "target_pu") {
    t.target_pu = static_cast<std::int32_t>(parse_value(item, text, kI32Max));
  } else if (key == "controlword_mask") {
    t.controlword_mask = static_cast<std::uint16_t>(parse_value(item, text, kU16Max));
  } else if (key == "sync_ns") {
    t.sync_period_ns = static_cast<std::int64_t>(parse_value(item, text, kI64Max));
  } else if (key == "cycles") {
    t.cycle_count_slack = static_cast<std::size_t>(parse_value(item, text, kI64Max));
  } else if (key.size() > 6 && key.substr(0, 5) == "drive" && key[6] == '.') {
    const int leg = key[5] - '0';
    if (leg < 1 || leg > can::kLegCount) {
      fail(item, fmt::format("'{}': drives are drive1..drive3", key.substr(0, 6)));
    }
    const std::string_view field = key.substr(7);
    const auto i = static_cast<std::size_t>(leg - 1);
    if (field == "target_pu") {
      t.drive_target_pu[i] = static_cast<std::int32_t>(parse_value(item, text, kI32Max));
    } else if (field == "controlword_mask") {
      t.drive_controlword_mask[i] = static_cast<std::uint16_t>(parse_value(item, text, kU16Max));
    } else {
      fail(item, fmt::format("unknown key '{}' (known: {})", key, kKnownKeys));
    }
  } else {
    fail(item, fmt::format("unknown key '{}' (known: {})", key, kKnownKeys));
  }
}

}  // namespace

Tolerances parse_tolerance(std::string_view spec, Tolerances base) {
  if (trim(spec).empty()) {
    throw std::invalid_argument(
        fmt::format("empty tolerance: expected key=value, keys {}", kKnownKeys));
  }
  std::size_t from = 0;
  while (from <= spec.size()) {
    const auto comma = spec.find(',', from);
    const std::size_t to = comma == std::string_view::npos ? spec.size() : comma;
    const std::string_view item = trim(spec.substr(from, to - from));
    if (item.empty()) fail(spec, "an empty item between commas");
    apply(item, base);
    from = to + 1;
  }
  return base;
}

}  // namespace zenith::bench::replay
