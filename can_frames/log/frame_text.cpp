#include "can_frames/log/frame_text.hpp"

#include <fmt/format.h>

namespace zenith::can {
namespace {

constexpr char kHexUpper[] = "0123456789ABCDEF";

/// 0..15, or -1 for a character that is not a hex digit.
int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// A character for an error message: printable as itself, anything else as a hex escape.
std::string shown(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7F) return fmt::format("'{}'", c);
  return fmt::format("'\\x{:02X}'", u);
}

class TextBuilder {
 public:
  explicit TextBuilder(FrameText& out) noexcept : out_(out) {}
  void put(char c) noexcept { out_.chars[out_.size++] = c; }
  void put_hex(std::uint32_t value, int digits) noexcept {
    for (int shift = 4 * (digits - 1); shift >= 0; shift -= 4)
      put(kHexUpper[(value >> shift) & 0xF]);
  }

 private:
  FrameText& out_;
};

bool fail(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

std::size_t column(std::size_t pos) noexcept { return pos + 1; }

/// The 3 (standard) or 8 (extended, or error frame) hex digits before the '#', into f.
bool parse_identifier(std::string_view digits, CanFrame& f, std::string* error) {
  std::uint32_t raw_id = 0;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    const int v = hex_value(digits[i]);
    if (v < 0) {
      return fail(error, fmt::format("identifier: {} (column {}) is not a hex digit",
                                     shown(digits[i]), column(i)));
    }
    raw_id = (raw_id << 4) | static_cast<std::uint32_t>(v);
  }
  if (digits.size() == 3) {
    if (raw_id > kStandardIdMask) {
      return fail(error, fmt::format("standard identifier 0x{:03X} exceeds 0x7FF (an extended id "
                                     "takes 8 hex digits)",
                                     raw_id));
    }
    f.id = raw_id;
  } else if ((raw_id & kTextErrorFlag) != 0) {
    if ((raw_id & ~(kTextErrorFlag | kExtendedIdMask)) != 0) {
      return fail(error, fmt::format("error frame identifier 0x{:08X} has bits above the error "
                                     "flag 0x20000000 set",
                                     raw_id));
    }
    f.id = raw_id & kExtendedIdMask;  // the error class
    f.flags = kFlagError;
  } else {
    if (raw_id > kExtendedIdMask) {
      return fail(error, fmt::format("extended identifier 0x{:08X} exceeds 0x1FFFFFFF", raw_id));
    }
    f.id = raw_id;
    f.flags = kFlagExtended;
  }
  return true;
}

/// The optional raw DLC "_X" after 8 bytes (or "R8") at pos: checked, then dropped (CanFrame has
/// no field for it; it only matters on the wire).
bool parse_raw_dlc_suffix(std::string_view text, std::size_t pos, std::string* error) {
  if (pos + 2 != text.size()) {
    return fail(error, fmt::format("raw DLC suffix at column {}: expected '_' and one hex digit "
                                   "9..F at the end",
                                   column(pos)));
  }
  const int dlc = hex_value(text[pos + 1]);
  if (dlc < 9) {
    return fail(error, fmt::format("raw DLC {} (column {}) must be a hex digit 9..F",
                                   shown(text[pos + 1]), column(pos + 1)));
  }
  return true;
}

/// A remote request, "R" at pos, with its optional length digit, into f.
bool parse_remote(std::string_view text, std::size_t pos, CanFrame& f, std::string* error) {
  if ((f.flags & kFlagError) != 0) {
    return fail(error, "an error frame cannot be a remote request");
  }
  f.flags |= kFlagRtr;
  ++pos;
  if (pos < text.size()) {
    const int len = hex_value(text[pos]);
    if (len < 0 || len > 8) {
      return fail(error, fmt::format("remote request length {} (column {}): expected one digit "
                                     "0..8",
                                     shown(text[pos]), column(pos)));
    }
    f.len = static_cast<std::uint8_t>(len);
    ++pos;
  }
  if (pos < text.size()) {
    if (text[pos] == '_' && f.len == 8) return parse_raw_dlc_suffix(text, pos, error);
    return fail(error, fmt::format("unexpected {} (column {}) after the remote request",
                                   shown(text[pos]), column(pos)));
  }
  return true;
}

/// Data from pos: up to 8 byte pairs, each optionally preceded by one '.' (lib.c's
/// DATA_SEPERATOR), into f.
bool parse_data(std::string_view text, std::size_t pos, CanFrame& f, std::string* error) {
  std::uint8_t len = 0;
  while (pos < text.size()) {
    if (text[pos] == '.') {
      ++pos;
      if (pos == text.size()) break;  // a trailing '.' is tolerated, as lib.c does
    }
    if (text[pos] == '_' && len == 8) {
      if (!parse_raw_dlc_suffix(text, pos, error)) return false;
      break;
    }
    if (len == 8) {
      return fail(error, fmt::format("more than 8 data bytes (column {}): classic CAN carries at "
                                     "most 8",
                                     column(pos)));
    }
    const int byte_number = len + 1;
    const int hi = hex_value(text[pos]);
    if (hi < 0) {
      return fail(error, fmt::format("data byte {}: {} (column {}) is not a hex digit", byte_number,
                                     shown(text[pos]), column(pos)));
    }
    if (pos + 1 >= text.size()) {
      return fail(error, fmt::format("data byte {} (column {}) has only one hex digit: data needs "
                                     "an even number of digits",
                                     byte_number, column(pos)));
    }
    const int lo = hex_value(text[pos + 1]);
    if (lo < 0) {
      return fail(error, fmt::format("data byte {}: {} (column {}) is not a hex digit", byte_number,
                                     shown(text[pos + 1]), column(pos + 1)));
    }
    f.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
    pos += 2;
  }
  f.len = len;
  return true;
}

}  // namespace

FrameText format_frame_text(const CanFrame& frame) noexcept {
  FrameText text;
  TextBuilder b(text);
  const bool is_error = (frame.flags & kFlagError) != 0;
  if (is_error) {
    b.put_hex((frame.id & kExtendedIdMask) | kTextErrorFlag, 8);
  } else if ((frame.flags & kFlagExtended) != 0) {
    b.put_hex(frame.id & kExtendedIdMask, 8);
  } else {
    b.put_hex(frame.id & kStandardIdMask, 3);
  }
  b.put('#');
  const std::uint8_t len = frame.len > 8 ? 8 : frame.len;
  if (!is_error && (frame.flags & kFlagRtr) != 0) {
    b.put('R');
    if (len != 0) b.put(kHexUpper[len]);
    return text;
  }
  for (std::uint8_t i = 0; i < len; ++i) b.put_hex(frame.data[i], 2);
  return text;
}

std::string format_frame(const CanFrame& frame) {
  return std::string(format_frame_text(frame).view());
}

bool parse_frame(std::string_view text, CanFrame& frame, std::string* error) {
  if (text.empty()) return fail(error, "empty frame");
  const std::size_t hash = text.find('#');
  if (hash == std::string_view::npos) {
    return fail(error, fmt::format("no '#' in '{}': expected <id>#<data>", text));
  }
  if (hash != 3 && hash != 8) {
    return fail(error, fmt::format("identifier '{}' has {} characters; expected 3 hex digits "
                                   "(standard) or 8 (extended)",
                                   text.substr(0, hash), hash));
  }

  CanFrame f;
  if (!parse_identifier(text.substr(0, hash), f, error)) return false;
  const std::size_t pos = hash + 1;
  if (pos < text.size() && text[pos] == '#') {
    return fail(error, "CAN FD frame ('##') not supported: Zenith's bus is classic CAN only");
  }
  const bool remote = pos < text.size() && (text[pos] == 'R' || text[pos] == 'r');
  if (!(remote ? parse_remote(text, pos, f, error) : parse_data(text, pos, f, error))) {
    return false;
  }
  frame = f;
  return true;
}

}  // namespace zenith::can
