// Bounded echoes of input in error messages: a 20 MB line in a log or a case must not come back
// whole on stderr. Messages quote at most kMaxEchoChars characters of a value, then say how long
// it was: `'(1700000000.000000) can0 …' … (20971520 bytes)`.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "bench/cases/case_bounds.hpp"

namespace zenith::bench {

/// `text` itself when it has at most `max_chars` bytes; otherwise its first `max_chars` bytes
/// (not cutting a UTF-8 sequence) and "… (N bytes)".
std::string excerpt(std::string_view text, std::size_t max_chars = kMaxEchoChars);

/// The same of the first bytes of a text of `total_bytes` (a line the reader kept the head of).
std::string excerpt_of(std::string_view head, std::size_t total_bytes,
                       std::size_t max_chars = kMaxEchoChars);

/// Quoted as fmt's {:?} quotes: `"abc"`, or `"abcd…" (1000 bytes)` for a text too long.
std::string quoted_excerpt(std::string_view head, std::size_t total_bytes,
                           std::size_t max_chars = kMaxEchoChars);
inline std::string quoted_excerpt(std::string_view text) {
  return quoted_excerpt(text, text.size());
}

/// A message with every quoted string ("..." as fmt's {:?} writes them) and every other run
/// without blanks longer than `max_chars` cut to an excerpt, and the rest at most
/// `max_message` bytes: for messages built elsewhere that echo what they read. Occurrences of
/// the `verbatim` strings (the files' paths) are kept whole.
std::string bound_echoes(std::string_view message, const std::vector<std::string>& verbatim = {},
                         std::size_t max_chars = kMaxEchoChars, std::size_t max_message = 4096);

}  // namespace zenith::bench
