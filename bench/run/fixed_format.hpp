// Fixed-point text of a double ("{:.9f}"), exact and byte for byte what fmt writes, in a fifth
// of its time: the record's CSV files carry about 450 000 such numbers a 70 s pass, and fmt's
// fixed precision (an exact big-decimal conversion) took 160 ns each, most of the record's
// writing. Here the value's mantissa times 10^precision is one 128-bit product, shifted by its
// binary exponent and rounded half to even on the exact remainder. What does not fit that
// (|x| of 2^33 and more, NaN, infinities) fmt writes itself.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>

namespace zenith::bench {

/// A double to be written with `precision` digits after the point (0..9), as "{:.Nf}".
struct Fixed {
  double value;
  int precision;
};

/// Whether write_fixed() takes `value` (|x| < 2^33, so neither NaN nor infinite; precision 0..9).
constexpr bool fits_fixed(double value, int precision) noexcept {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(value);
  return static_cast<int>((bits >> 52) & 0x7FF) < 1023 + 33 && precision >= 0 && precision <= 9;
}

namespace detail {
inline constexpr std::uint64_t kPow10[] = {1,      10,      100,      1000,      10000,
                                           100000, 1000000, 10000000, 100000000, 1000000000};
}  // namespace detail

/// Writes `value` as fmt's "{:.Nf}" would into `out` (at least 32 bytes) and returns the end;
/// fits_fixed(value, precision) must hold.
inline char* write_fixed(char* out, double value, int precision) noexcept {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(value);
  const bool negative = (bits >> 63) != 0;
  const int biased = static_cast<int>((bits >> 52) & 0x7FF);
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  // |x| < 2^33: the product mantissa · 10^9 (below 2^83) shifted right by −e ≥ 20.
  int exponent = biased - 1075;  // value = mantissa · 2^exponent
  if (biased == 0) {
    exponent = -1074;  // subnormal (and zero)
  } else {
    mantissa |= std::uint64_t{1} << 52;
  }
  __extension__ using U128 = unsigned __int128;
  const std::uint64_t scale = detail::kPow10[precision];
  const U128 product = static_cast<U128>(mantissa) * scale;
  U128 scaled = 0;  // round(|x| · 10^precision), half to even
  if (-exponent < 128) {
    const int shift = -exponent;
    scaled = product >> shift;
    const U128 rest = product & ((U128{1} << shift) - 1);
    const U128 half = U128{1} << (shift - 1);
    if (rest > half || (rest == half && (scaled & 1) != 0)) ++scaled;
  }  // else below 2^-127 of the last digit: 0
  const auto rounded = static_cast<std::uint64_t>(scaled);  // below 2^33 · 10^9 < 2^63
  const std::uint64_t units = rounded / scale;
  std::uint64_t fraction = rounded % scale;
  if (negative) *out++ = '-';
  char digits[24];
  int n = 0;
  std::uint64_t u = units;
  do {
    digits[n++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0);
  while (n > 0) *out++ = digits[--n];
  if (precision == 0) return out;
  *out++ = '.';
  for (int i = precision - 1; i >= 0; --i) {
    out[i] = static_cast<char>('0' + fraction % 10);
    fraction /= 10;
  }
  return out + precision;
}

}  // namespace zenith::bench

/// "{:.Nf}" of a Fixed: the precision is the Fixed's own, the format's spec is not read.
template <>
struct fmt::formatter<zenith::bench::Fixed> {
  constexpr auto parse(format_parse_context& ctx) { return ctx.begin(); }
  template <typename Context>
  auto format(const zenith::bench::Fixed& f, Context& ctx) const {
    if (!zenith::bench::fits_fixed(f.value, f.precision)) {
      return fmt::format_to(ctx.out(), "{:.{}f}", f.value, f.precision);
    }
    char text[48];
    char* end = zenith::bench::write_fixed(text, f.value, f.precision);
    return std::copy(text, end, ctx.out());
  }
};
