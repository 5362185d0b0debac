#include "can_frames/log/log_timestamp.hpp"

#include <fmt/format.h>

#include <limits>

namespace zenith::can {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
constexpr std::int64_t kNsPerMicrosecond = 1'000;

bool fail(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

}  // namespace

LogTimestampText format_log_timestamp(std::int64_t t_ns) noexcept {
  LogTimestampText text;
  // Work on the magnitude in unsigned arithmetic: -INT64_MIN does not fit an int64.
  const bool negative = t_ns < 0;
  const std::uint64_t magnitude_ns = negative ? std::uint64_t{0} - static_cast<std::uint64_t>(t_ns)
                                              : static_cast<std::uint64_t>(t_ns);
  std::uint64_t seconds = magnitude_ns / kNsPerSecond;
  std::uint64_t microseconds = (magnitude_ns % kNsPerSecond) / kNsPerMicrosecond;
  // The digits by hand, as "({}{:010}.{:06})" would give them: every bus.log line has one, and
  // parsing that format at run time cost more than the digits.
  char* p = text.chars.data();
  *p++ = '(';
  if (negative) *p++ = '-';
  char reversed[20];
  int n = 0;
  do {
    reversed[n++] = static_cast<char>('0' + seconds % 10);
    seconds /= 10;
  } while (seconds != 0);
  for (int pad = n; pad < 10; ++pad) *p++ = '0';
  while (n > 0) *p++ = reversed[--n];
  *p++ = '.';
  for (int i = 5; i >= 0; --i) {
    p[i] = static_cast<char>('0' + microseconds % 10);
    microseconds /= 10;
  }
  p += 6;
  *p++ = ')';
  text.size = static_cast<std::size_t>(p - text.chars.data());
  return text;
}

bool parse_log_timestamp(std::string_view text, std::int64_t& t_ns, std::string* error) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') {
    return fail(error, fmt::format("timestamp '{}' is not of the form (seconds.fraction)", text));
  }
  std::string_view body = text.substr(1, text.size() - 2);
  bool negative = false;
  if (!body.empty() && body.front() == '-') {
    negative = true;
    body.remove_prefix(1);
  }
  const std::size_t dot = body.find('.');
  if (dot == std::string_view::npos) {
    return fail(error, fmt::format("timestamp '{}' has no '.' and fraction", text));
  }
  const std::string_view seconds_digits = body.substr(0, dot);
  const std::string_view fraction_digits = body.substr(dot + 1);
  if (seconds_digits.empty()) {
    return fail(error, fmt::format("timestamp '{}' has no digits before the '.'", text));
  }
  if (fraction_digits.empty() || fraction_digits.size() > 9) {
    return fail(error, fmt::format("timestamp '{}' has {} fraction digits; expected 1 to 9", text,
                                   fraction_digits.size()));
  }
  // Column of a character of `body` within `text` (1-based), for the messages.
  const std::size_t body_offset = 1 + (negative ? 1 : 0);
  std::uint64_t seconds = 0;
  for (std::size_t i = 0; i < seconds_digits.size(); ++i) {
    const char c = seconds_digits[i];
    if (!is_digit(c)) {
      return fail(error, fmt::format("timestamp: '{}' (column {}) is not a decimal digit", c,
                                     body_offset + i + 1));
    }
    seconds = seconds * 10 + static_cast<std::uint64_t>(c - '0');
    if (seconds >
        static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / kNsPerSecond)) {
      return fail(error, fmt::format("timestamp '{}' is out of range (beyond year 2262)", text));
    }
  }
  std::uint64_t fraction_ns = 0;
  for (std::size_t i = 0; i < 9; ++i) {
    std::uint64_t digit = 0;
    if (i < fraction_digits.size()) {
      const char c = fraction_digits[i];
      if (!is_digit(c)) {
        return fail(error, fmt::format("timestamp: '{}' (column {}) is not a decimal digit", c,
                                       body_offset + dot + 1 + i + 1));
      }
      digit = static_cast<std::uint64_t>(c - '0');
    }
    fraction_ns = fraction_ns * 10 + digit;
  }
  const std::uint64_t magnitude_ns = seconds * kNsPerSecond + fraction_ns;
  if (magnitude_ns > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    return fail(error, fmt::format("timestamp '{}' is out of range (beyond year 2262)", text));
  }
  const auto value = static_cast<std::int64_t>(magnitude_ns);
  t_ns = negative ? -value : value;
  return true;
}

}  // namespace zenith::can
