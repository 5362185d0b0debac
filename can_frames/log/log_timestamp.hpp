// Log timestamps: "(1700000000.123456)", seconds and a fraction, as candump -L writes them
// ("%010ld.%06ld", microseconds) and python-can writes them ("%f", not zero-padded).
//
// Parsing is integer arithmetic on the two digit strings, so that a timestamp comes back exact
// to the nanosecond (a double carries only ~0.2 µs at 1.7e9 s). 1 to 9 fraction digits are
// accepted; a leading '-' too (Zenith writes one for negative times, candump never does).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace zenith::can {

/// "(-" + 10 second digits (int64 ns end in 2262) + "." + 6 + ")".
inline constexpr std::size_t kMaxLogTimestampLength = 20;

struct LogTimestampText {
  std::array<char, kMaxLogTimestampLength> chars{};
  std::size_t size = 0;
  std::string_view view() const noexcept { return {chars.data(), size}; }
};

/// "(SSSSSSSSSS.UUUUUU)": seconds zero-padded to 10 digits and microseconds, like candump.
/// Sub-microsecond digits are truncated (toward zero), as candump's struct timeval does.
LogTimestampText format_log_timestamp(std::int64_t t_ns) noexcept;

/// Parses "(S.F)" exactly (the parentheses included) into ns. On failure returns false, leaves
/// `t_ns` untouched and says what is wrong in `error` (if set).
bool parse_log_timestamp(std::string_view text, std::int64_t& t_ns, std::string* error);

}  // namespace zenith::can
