#include "can_frames/frames/sdo.hpp"

#include "can_frames/frames/frame_check.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {

// The SDO signals are shared by every SDO frame type (frame_table.hpp), so one set serves all.
constexpr const FrameSpec& kDownloadRequest = frame_spec(FrameType::kSdoDownloadRequest);
constexpr const FrameSpec& kUploadRequest = frame_spec(FrameType::kSdoUploadRequest);
constexpr const FrameSpec& kClientAbort = frame_spec(FrameType::kSdoClientAbort);
constexpr const FrameSpec& kUploadResponse = frame_spec(FrameType::kSdoUploadResponse);
constexpr const FrameSpec& kDownloadResponse = frame_spec(FrameType::kSdoDownloadResponse);
constexpr const FrameSpec& kServerAbort = frame_spec(FrameType::kSdoServerAbort);
constexpr const SignalSpec& kSpecifier = kSdoCcs;  // ccs and scs share bits 7..5
static_assert(kSdoCcs.start_bit == kSdoScs.start_bit && kSdoCcs.length_bits == kSdoScs.length_bits);

constexpr std::uint32_t low_bytes_mask(std::uint8_t size_bytes) noexcept {
  return size_bytes == 0 || size_bytes >= 4 ? 0xFFFFFFFFu : (1u << (8 * size_bytes)) - 1;
}

CanFrame start_frame(const FrameSpec& spec, std::uint8_t node, std::uint16_t index,
                     std::uint8_t subindex) noexcept {
  CanFrame f = detail::frame_for(spec, node);
  put_raw(f, spec.signals[0], static_cast<std::uint64_t>(spec.mux_value));
  put_raw(f, kSdoIndex, index);
  put_raw(f, kSdoSubindex, subindex);
  return f;
}

void put_expedited(CanFrame& f, std::uint8_t size_bytes, std::uint32_t value) noexcept {
  const bool size_indicated = size_bytes != 0;
  put_raw(f, kSdoE, 1);
  put_raw(f, kSdoS, size_indicated ? 1 : 0);
  put_raw(f, kSdoN, size_indicated ? (kSdoMaxExpeditedBytes - size_bytes) : 0);
  put_raw(f, kSdoData, value & low_bytes_mask(size_bytes));
}

/// Envelope, ranges, and the specifier that selects `spec` among the frames on its id.
DecodeResult check_sdo(const CanFrame& f, const FrameSpec& spec, std::uint8_t& node) noexcept {
  const DecodeResult r = detail::check_frame(f, spec, node);
  if (!r.ok()) return r;
  if (get_raw(f, kSpecifier) != static_cast<std::uint64_t>(spec.mux_value)) {
    return {DecodeStatus::kBadValue, 0};
  }
  return r;
}

struct Expedited {
  std::uint8_t size_bytes = 0;
  std::uint32_t value = 0;
};

DecodeResult get_expedited(const CanFrame& f, Expedited& out) noexcept {
  if (get_raw(f, kSdoE) == 0) return {DecodeStatus::kUnsupported};  // segmented transfer
  const bool size_indicated = get_raw(f, kSdoS) == 1;
  out.size_bytes =
      size_indicated ? static_cast<std::uint8_t>(kSdoMaxExpeditedBytes - get_raw(f, kSdoN)) : 0;
  out.value = static_cast<std::uint32_t>(get_raw(f, kSdoData)) & low_bytes_mask(out.size_bytes);
  return {};
}

template <typename Expedited_t>
DecodeResult decode_expedited(const CanFrame& frame, const FrameSpec& spec,
                              Expedited_t& out) noexcept {
  std::uint8_t node = 0;
  DecodeResult r = check_sdo(frame, spec, node);
  if (!r.ok()) return r;
  Expedited data;
  r = get_expedited(frame, data);
  if (!r.ok()) return r;
  out.node = node;
  out.index = static_cast<std::uint16_t>(get_raw(frame, kSdoIndex));
  out.subindex = static_cast<std::uint8_t>(get_raw(frame, kSdoSubindex));
  out.size_bytes = data.size_bytes;
  out.value = data.value;
  return r;
}

template <typename Address_t>
DecodeResult decode_address(const CanFrame& frame, const FrameSpec& spec, Address_t& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = check_sdo(frame, spec, node);
  if (!r.ok()) return r;
  out.node = node;
  out.index = static_cast<std::uint16_t>(get_raw(frame, kSdoIndex));
  out.subindex = static_cast<std::uint8_t>(get_raw(frame, kSdoSubindex));
  return r;
}

}  // namespace

CanFrame encode(const SdoDownloadRequest& request) noexcept {
  CanFrame f = start_frame(kDownloadRequest, request.node, request.index, request.subindex);
  put_expedited(f, request.size_bytes, request.value);
  return f;
}

DecodeResult decode(const CanFrame& frame, SdoDownloadRequest& out) noexcept {
  return decode_expedited(frame, kDownloadRequest, out);
}

CanFrame encode(const SdoUploadRequest& request) noexcept {
  return start_frame(kUploadRequest, request.node, request.index, request.subindex);
}

DecodeResult decode(const CanFrame& frame, SdoUploadRequest& out) noexcept {
  return decode_address(frame, kUploadRequest, out);
}

CanFrame encode(const SdoUploadResponse& response) noexcept {
  CanFrame f = start_frame(kUploadResponse, response.node, response.index, response.subindex);
  put_expedited(f, response.size_bytes, response.value);
  return f;
}

DecodeResult decode(const CanFrame& frame, SdoUploadResponse& out) noexcept {
  return decode_expedited(frame, kUploadResponse, out);
}

CanFrame encode(const SdoDownloadResponse& response) noexcept {
  return start_frame(kDownloadResponse, response.node, response.index, response.subindex);
}

DecodeResult decode(const CanFrame& frame, SdoDownloadResponse& out) noexcept {
  return decode_address(frame, kDownloadResponse, out);
}

CanFrame encode(const SdoAbort& abort) noexcept {
  const FrameSpec& spec =
      abort.channel == SdoChannel::kClientToServer ? kClientAbort : kServerAbort;
  CanFrame f = start_frame(spec, abort.node, abort.index, abort.subindex);
  put_raw(f, kSdoAbortCode, abort.code);
  return f;
}

DecodeResult decode(const CanFrame& frame, SdoAbort& out) noexcept {
  const bool from_client = function_code_of(frame.id) == kClientAbort.id_base;
  const FrameSpec& spec = from_client ? kClientAbort : kServerAbort;
  std::uint8_t node = 0;
  const DecodeResult r = check_sdo(frame, spec, node);
  if (!r.ok()) return r;
  out.node = node;
  out.channel = from_client ? SdoChannel::kClientToServer : SdoChannel::kServerToClient;
  out.index = static_cast<std::uint16_t>(get_raw(frame, kSdoIndex));
  out.subindex = static_cast<std::uint8_t>(get_raw(frame, kSdoSubindex));
  out.code = static_cast<std::uint32_t>(get_raw(frame, kSdoAbortCode));
  return r;
}

}  // namespace zenith::can
