#include "can_frames/frames/decode_status.hpp"

namespace zenith::can {

std::string_view to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kWrongId:
      return "wrong_id";
    case DecodeStatus::kWrongLength:
      return "wrong_length";
    case DecodeStatus::kBadValue:
      return "bad_value";
    case DecodeStatus::kUnsupported:
      return "unsupported";
  }
  return "invalid_status";
}

}  // namespace zenith::can
