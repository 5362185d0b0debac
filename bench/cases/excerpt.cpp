#include "bench/cases/excerpt.hpp"

#include <fmt/format.h>

namespace zenith::bench {
namespace {

// The longest prefix of `text` of at most `max` bytes that ends on a UTF-8 character boundary.
std::string_view utf8_prefix(std::string_view text, std::size_t max) {
  if (text.size() <= max) return text;
  std::size_t end = max;
  // Continuation bytes are 10xxxxxx: back up to the start of the character that was cut.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end);
}

}  // namespace

std::string excerpt(std::string_view text, std::size_t max_chars) {
  return excerpt_of(text, text.size(), max_chars);
}

std::string excerpt_of(std::string_view head, std::size_t total_bytes, std::size_t max_chars) {
  if (total_bytes <= max_chars && head.size() == total_bytes) return std::string(head);
  return fmt::format("{}… ({} bytes)", utf8_prefix(head, max_chars), total_bytes);
}

std::string quoted_excerpt(std::string_view head, std::size_t total_bytes, std::size_t max_chars) {
  if (total_bytes <= max_chars && head.size() == total_bytes) return fmt::format("{:?}", head);
  std::string quoted = fmt::format("{:?}", utf8_prefix(head, max_chars));
  quoted.insert(quoted.size() - 1, "…");
  return fmt::format("{} ({} bytes)", quoted, total_bytes);
}

std::string bound_echoes(std::string_view message, const std::vector<std::string>& verbatim,
                         std::size_t max_chars, std::size_t max_message) {
  std::string out;
  std::size_t kept = 0;  // bytes of verbatim strings in out, outside the budget
  std::size_t i = 0;
  while (i < message.size() && out.size() - kept <= max_message) {
    const std::string_view rest = message.substr(i);
    const auto starts_verbatim = [&](std::string_view text) {  // the longest that matches
      auto best = verbatim.end();
      for (auto v = verbatim.begin(); v != verbatim.end(); ++v) {
        if (!v->empty() && text.starts_with(*v) &&
            (best == verbatim.end() || v->size() > best->size()))
          best = v;
      }
      return best;
    };
    // A quoted path: the quote, then the path whole.
    if (rest.size() > 1 && rest[0] == '"' && starts_verbatim(rest.substr(1)) != verbatim.end()) {
      out += '"';
      ++i;
      continue;
    }
    const auto whole = starts_verbatim(rest);
    if (whole != verbatim.end()) {
      out += *whole;
      kept += whole->size();
      i += whole->size();
      continue;
    }
    std::size_t end = i + 1;
    if (message[i] == '"') {
      // To the closing quote, past escaped ones.
      while (end < message.size() && message[end] != '"') end += message[end] == '\\' ? 2 : 1;
      end = std::min(end + 1, message.size());
    } else if (message[i] != ' ') {
      while (end < message.size() && message[end] != ' ' && message[end] != '"') ++end;
    }
    const std::string_view run = message.substr(i, end - i);
    if (run.size() > max_chars + 2 && run.front() == '"' && run.back() == '"') {
      const std::string_view inside = run.substr(1, run.size() - 2);
      out += fmt::format("\"{}…\" ({} bytes)", utf8_prefix(inside, max_chars), inside.size());
    } else {
      out += run.size() > max_chars ? excerpt(run, max_chars) : std::string(run);
    }
    i = end;
  }
  if (i < message.size()) {
    return fmt::format("{}… ({} bytes)", utf8_prefix(out, max_message + kept), message.size());
  }
  return out;
}

}  // namespace zenith::bench
