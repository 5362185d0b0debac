#include "plant/canopen/sdo_server.hpp"

#include "can_frames/frames/canopen_values.hpp"
#include "can_frames/frames/sdo.hpp"

namespace zenith::plant::canopen {
namespace {

struct Request {
  std::uint8_t command;
  std::uint16_t index;
  std::uint8_t subindex;
  std::uint32_t data;
};

Request parse(const can::CanFrame& f) noexcept {
  Request r{};
  r.command = f.data[0];
  r.index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  r.subindex = f.data[3];
  r.data = static_cast<std::uint32_t>(f.data[4]) | (static_cast<std::uint32_t>(f.data[5]) << 8) |
           (static_cast<std::uint32_t>(f.data[6]) << 16) |
           (static_cast<std::uint32_t>(f.data[7]) << 24);
  return r;
}

SdoOutcome send_abort(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                      std::uint32_t code, std::int64_t t_ns, FrameSink& out) noexcept {
  can::SdoAbort abort;
  abort.node = node;
  abort.channel = can::SdoChannel::kServerToClient;
  abort.index = index;
  abort.subindex = subindex;
  abort.code = code;
  out.emit_at(can::encode(abort), t_ns);
  return SdoOutcome::kAborted;
}

SdoOutcome send_abort(std::uint8_t node, const Request& r, can::SdoAbortCode code,
                      std::int64_t t_ns, FrameSink& out) noexcept {
  return send_abort(node, r.index, r.subindex, static_cast<std::uint32_t>(code), t_ns, out);
}

SdoOutcome upload(const Request& r, std::uint8_t node, ObjectDictionary& od, ObjectAccess& access,
                  std::int64_t t_ns, FrameSink& out) noexcept {
  const Lookup found = od.find(r.index, r.subindex);
  if (found.entry == nullptr) return send_abort(node, r, found.abort, t_ns, out);
  ObjectEntry& e = *found.entry;
  if (!is_readable(e.access)) {
    return send_abort(node, r, can::SdoAbortCode::kReadOfWriteOnly, t_ns, out);
  }
  access.before_read(e, t_ns);
  can::SdoUploadResponse response;
  response.node = node;
  response.index = r.index;
  response.subindex = r.subindex;
  response.size_bytes = size_bytes(e.type);
  response.value = truncate_to(e.type, e.value);
  out.emit_at(can::encode(response), t_ns);
  return SdoOutcome::kUploaded;
}

SdoOutcome download(const Request& r, std::uint8_t node, ObjectDictionary& od, ObjectAccess& access,
                    std::int64_t t_ns, FrameSink& out) noexcept {
  const Lookup found = od.find(r.index, r.subindex);
  if (found.entry == nullptr) return send_abort(node, r, found.abort, t_ns, out);
  ObjectEntry& e = *found.entry;
  if (!is_writable(e.access)) {
    return send_abort(node, r, can::SdoAbortCode::kWriteOfReadOnly, t_ns, out);
  }
  const bool expedited = (r.command & 0x02) != 0;
  const bool size_indicated = (r.command & 0x01) != 0;
  const std::uint8_t entry_size = size_bytes(e.type);
  if (!expedited) {
    // Segmented initiate: data holds the total size when indicated. All objects here fit in an
    // expedited transfer, so the server never opens a segmented one.
    if (size_indicated && r.data != entry_size) {
      return send_abort(node, r, can::SdoAbortCode::kLengthMismatch, t_ns, out);
    }
    return send_abort(node, r, can::SdoAbortCode::kUnsupportedAccess, t_ns, out);
  }
  if (size_indicated) {
    const std::uint8_t n = static_cast<std::uint8_t>((r.command >> 2) & 0x03);
    if (4 - n != entry_size) {
      return send_abort(node, r, can::SdoAbortCode::kLengthMismatch, t_ns, out);
    }
  }
  const std::uint32_t value = truncate_to(e.type, r.data);
  if (e.has_range) {
    const std::int64_t v = numeric_value(e.type, value);
    if (v > e.max) return send_abort(node, r, can::SdoAbortCode::kValueTooHigh, t_ns, out);
    if (v < e.min) return send_abort(node, r, can::SdoAbortCode::kValueTooLow, t_ns, out);
  }
  const std::uint32_t verdict = access.check_write(e, value);
  if (verdict != kSdoAccept) return send_abort(node, r.index, r.subindex, verdict, t_ns, out);
  e.value = value;
  can::SdoDownloadResponse response;
  response.node = node;
  response.index = r.index;
  response.subindex = r.subindex;
  out.emit_at(can::encode(response), t_ns);
  access.after_write(e, t_ns, out);
  return SdoOutcome::kDownloaded;
}

}  // namespace

SdoOutcome serve_sdo_request(const can::TimedFrame& request, std::uint8_t node,
                             ObjectDictionary& od, ObjectAccess& access, FrameSink& out) noexcept {
  const can::CanFrame& f = request.frame;
  if (f.len != 8) return SdoOutcome::kIgnored;  // CiA 301 SDOs are always 8 bytes
  const Request r = parse(f);
  switch (r.command >> 5) {
    case can::kCcsInitiateDownload:
      return download(r, node, od, access, request.t_ns, out);
    case can::kCcsInitiateUpload:
      return upload(r, node, od, access, request.t_ns, out);
    case can::kCsAbort:
      return SdoOutcome::kIgnored;
    case can::kCcsDownloadSegment:
    case can::kCcsUploadSegment:
      // No segmented transfer is ever open; bytes 1..7 are segment data, not a multiplexer.
      return send_abort(node, 0, 0,
                        static_cast<std::uint32_t>(can::SdoAbortCode::kCommandSpecifierInvalid),
                        request.t_ns, out);
    default:  // block upload/download (not supported) and the undefined specifier 7
      return send_abort(node, r, can::SdoAbortCode::kCommandSpecifierInvalid, request.t_ns, out);
  }
}

}  // namespace zenith::plant::canopen
