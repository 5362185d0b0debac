// IDL bounded strings (string<N>) are fixed char arrays in Cyclone's C types: filling one from
// a real-time path must neither allocate nor overflow.
#pragma once

#include <cstddef>
#include <string_view>

namespace zenith::dds {

/// Copies `text` into a fixed char array, truncating, always terminated.
template <std::size_t N>
void copy_bounded(char (&dst)[N], std::string_view text) noexcept {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  for (std::size_t i = 0; i < n; ++i) dst[i] = text[i];
  dst[n] = '\0';
}

}  // namespace zenith::dds
