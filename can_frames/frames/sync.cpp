#include "can_frames/frames/sync.hpp"

#include "can_frames/frames/frame_check.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {
constexpr const FrameSpec& kSync = frame_spec(FrameType::kSync);
constexpr const SignalSpec& kCounter = signal_of(FrameType::kSync, "counter");
static_assert(kCounter.max == kMaxSyncCounter);
}  // namespace

CanFrame encode(const Sync& sync) noexcept {
  CanFrame f = detail::frame_for(kSync, 0);
  if (sync.counter == 0) {
    f.len = 0;
  } else {
    put_raw(f, kCounter, sync.counter);
  }
  return f;
}

DecodeResult decode(const CanFrame& frame, Sync& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kSync, node);
  if (!r.ok()) return r;
  out.counter =
      signal_present(frame, kCounter) ? static_cast<std::uint8_t>(get_raw(frame, kCounter)) : 0;
  return r;
}

}  // namespace zenith::can
