#include "controller/canopen/config_step.hpp"

#include <cinttypes>
#include <cstdarg>
#include <cstdio>

namespace zenith::ctl::canopen {
namespace {

/// Appends printf output at buf[used], keeping the NUL; returns the new length.
__attribute__((format(printf, 3, 4))) std::size_t append(std::span<char> buf, std::size_t used,
                                                         const char* format, ...) noexcept {
  if (used + 1 >= buf.size()) return used;
  std::va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buf.data() + used, buf.size() - used, format, args);
  va_end(args);
  if (n < 0) return used;
  const std::size_t room = buf.size() - used - 1;
  return used + (static_cast<std::size_t>(n) < room ? static_cast<std::size_t>(n) : room);
}

int width(std::string_view s) noexcept { return static_cast<int>(s.size()); }

}  // namespace

std::int64_t numeric_value(ValueType type, std::uint32_t raw) noexcept {
  switch (type) {
    case ValueType::kU8:
      return raw & 0xFFu;
    case ValueType::kU16:
      return raw & 0xFFFFu;
    case ValueType::kU32:
      return raw;
    case ValueType::kI8:
      return static_cast<std::int8_t>(raw & 0xFFu);
    case ValueType::kI16:
      return static_cast<std::int16_t>(raw & 0xFFFFu);
    case ValueType::kI32:
      return static_cast<std::int32_t>(raw);
  }
  return raw;
}

bool StepList::push(const ConfigStep& step) noexcept {
  if (size_ == kCapacity) return false;
  steps_[size_++] = step;
  return true;
}

std::string_view to_string(StepOutcome outcome) noexcept {
  switch (outcome) {
    case StepOutcome::kOk:
      return "ok";
    case StepOutcome::kSdoFailed:
      return "sdo_failed";
    case StepOutcome::kUnexpectedValue:
      return "unexpected_value";
  }
  return "unknown";
}

std::string_view format_step_report(const StepReport& r, std::span<char> buf) noexcept {
  if (buf.empty()) return {};
  buf[0] = '\0';
  const ConfigStep& s = r.step;
  const bool write = s.action == StepAction::kWrite;
  const std::int64_t written = numeric_value(s.type, s.value);
  std::size_t n =
      append(buf, 0, "%.*s 0x%04X:%02X %.*s: ", width(r.node_label), r.node_label.data(),
             unsigned{s.index}, unsigned{s.subindex}, width(s.name), s.name.data());
  if (write) {
    n = append(buf, n, "write %" PRId64, written);
  } else {
    n = append(buf, n, "read");
  }
  switch (r.outcome) {
    case StepOutcome::kOk:
      if (!write) n = append(buf, n, " %" PRId64, r.value_read);
      n = append(buf, n, " ok");
      break;
    case StepOutcome::kUnexpectedValue:
      if (s.mask != 0xFFFFFFFFu) {
        n = append(buf, n, " 0x%08" PRIX32 " (bits 0x%" PRIX32 " = %" PRId64 ")", r.sdo.value,
                   s.mask, r.value_read);
      } else {
        n = append(buf, n, " %" PRId64, r.value_read);
      }
      if (s.min == s.max) {
        n = append(buf, n, ", expected %" PRId64, s.min);
      } else {
        n = append(buf, n, ", expected %" PRId64 "..%" PRId64, s.min, s.max);
      }
      break;
    case StepOutcome::kSdoFailed:
      switch (r.sdo.outcome) {
        case SdoOutcome::kAborted: {
          const std::string_view name = sdo_abort_name(r.sdo.abort_code);
          const std::string_view text = sdo_abort_text(r.sdo.abort_code);
          n = append(buf, n, " refused: SDO abort 0x%08" PRIX32 " %.*s (%.*s)", r.sdo.abort_code,
                     width(name), name.data(), width(text), text.data());
          break;
        }
        case SdoOutcome::kTimeout:
          n = append(buf, n, ": no SDO answer after %u attempts", unsigned{r.sdo.attempts});
          break;
        case SdoOutcome::kWrongSize:
          n = append(buf, n, ": answer of %u bytes, the object has %u", unsigned{r.sdo.size_bytes},
                     unsigned{size_of(s.type)});
          break;
        case SdoOutcome::kProtocolError:
          n = append(buf, n, ": unexpected SDO answer (protocol error)");
          break;
        case SdoOutcome::kOk:
          break;
      }
      break;
  }
  return {buf.data(), n};
}

}  // namespace zenith::ctl::canopen
