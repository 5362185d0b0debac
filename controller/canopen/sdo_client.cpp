#include "controller/canopen/sdo_client.hpp"

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/sdo.hpp"
#include "can_frames/frames/sdo_abort_codes.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::uint32_t kAbortTimeout = static_cast<std::uint32_t>(can::SdoAbortCode::kTimeout);
constexpr std::uint32_t kAbortCommandSpecifier =
    static_cast<std::uint32_t>(can::SdoAbortCode::kCommandSpecifierInvalid);

std::uint32_t cut_to(std::uint8_t size_bytes, std::uint32_t value) noexcept {
  if (size_bytes == 0 || size_bytes >= 4) return value;
  return value & ((1u << (8u * size_bytes)) - 1u);
}

}  // namespace

std::string_view to_string(SdoOutcome outcome) noexcept {
  switch (outcome) {
    case SdoOutcome::kOk:
      return "ok";
    case SdoOutcome::kAborted:
      return "aborted";
    case SdoOutcome::kTimeout:
      return "timeout";
    case SdoOutcome::kWrongSize:
      return "wrong_size";
    case SdoOutcome::kProtocolError:
      return "protocol_error";
  }
  return "unknown";
}

std::string_view sdo_abort_name(std::uint32_t code) noexcept {
  const std::string_view name = can::sdo_abort_code_name(code);
  return name.empty() ? std::string_view("unknown_abort_code") : name;
}

std::string_view sdo_abort_text(std::uint32_t code) noexcept {
  for (const can::ValueName& v : can::kSdoAbortCodeNames) {
    if (v.value == code) return v.description;
  }
  return "not a CiA 301 abort code";
}

SdoClientChannel::SdoClientChannel(std::uint8_t node, SdoTiming timing) noexcept
    : node_(node), timing_(timing) {
  if (timing_.retries < 0) timing_.retries = 0;
}

bool SdoClientChannel::start(const SdoRequest& request, std::int64_t now_ns,
                             FrameOutput& out) noexcept {
  if (open_) return false;
  if (request.access == SdoAccess::kWrite && (request.size_bytes < 1 || request.size_bytes > 4)) {
    return false;
  }
  if (request.access == SdoAccess::kRead && request.size_bytes > 4) return false;
  request_ = request;
  open_ = true;
  has_result_ = false;
  attempts_ = 0;
  result_ = SdoResult{};
  result_.node = node_;
  result_.request = request;
  send_request(out);
  deadline_ns_ = now_ns + timing_.response_timeout_ns;
  return true;
}

bool SdoClientChannel::send_request(FrameOutput& out) noexcept {
  ++attempts_;
  can::CanFrame frame;
  if (request_.access == SdoAccess::kWrite) {
    frame = can::encode(can::SdoDownloadRequest{node_, request_.index, request_.subindex,
                                                request_.size_bytes,
                                                cut_to(request_.size_bytes, request_.value)});
  } else {
    frame = can::encode(can::SdoUploadRequest{node_, request_.index, request_.subindex});
  }
  // A refused send is not retried here: the response timeout covers it.
  return out.send(frame);
}

void SdoClientChannel::send_abort(std::uint32_t code, FrameOutput& out) noexcept {
  can::SdoAbort abort;
  abort.node = node_;
  abort.channel = can::SdoChannel::kClientToServer;
  abort.index = request_.index;
  abort.subindex = request_.subindex;
  abort.code = code;
  (void)out.send(can::encode(abort));
}

void SdoClientChannel::finish(SdoOutcome outcome, std::int64_t t_ns) noexcept {
  open_ = false;
  has_result_ = true;
  result_.outcome = outcome;
  result_.attempts = attempts_;
  result_.t_ns = t_ns;
}

bool SdoClientChannel::on_response(const can::TimedFrame& timed, FrameOutput& out) noexcept {
  const can::CanFrame& f = timed.frame;
  if (f.id != can::kIdSdoServerToClientBase + 0u + node_) return false;
  if (f.len != 8 || (f.flags & (can::kFlagRtr | can::kFlagExtended | can::kFlagError)) != 0) {
    ++malformed_;  // CiA 301 SDOs are 8 bytes; the open transfer keeps waiting
    return false;
  }
  if (!open_) {
    ++stray_;
    return false;
  }
  const std::uint8_t scs = static_cast<std::uint8_t>(f.data[0] >> 5);
  const auto index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  const std::uint8_t subindex = f.data[3];
  const bool same_object = index == request_.index && subindex == request_.subindex;

  can::SdoAbort abort;
  if (can::decode(f, abort).ok()) {
    if (!same_object && !(index == 0 && subindex == 0)) {
      ++stray_;
      return false;
    }
    result_.abort_code = abort.code;
    finish(SdoOutcome::kAborted, timed.t_ns);
    return true;
  }
  if (!same_object) {
    ++stray_;
    return false;
  }
  if (request_.access == SdoAccess::kWrite) {
    can::SdoDownloadResponse down;
    if (!can::decode(f, down).ok()) {
      send_abort(kAbortCommandSpecifier, out);
      finish(SdoOutcome::kProtocolError, timed.t_ns);
      return true;
    }
    finish(SdoOutcome::kOk, timed.t_ns);
    return true;
  }
  can::SdoUploadResponse up;
  if (scs != 2 || !can::decode(f, up).ok()) {
    // Another specifier, or a segmented upload (e = 0) that no object here needs.
    send_abort(kAbortCommandSpecifier, out);
    finish(SdoOutcome::kProtocolError, timed.t_ns);
    return true;
  }
  result_.size_bytes = up.size_bytes;
  if (request_.size_bytes != 0 && up.size_bytes != 0 && up.size_bytes != request_.size_bytes) {
    result_.value = up.value;
    finish(SdoOutcome::kWrongSize, timed.t_ns);
    return true;
  }
  result_.value = cut_to(request_.size_bytes != 0 ? request_.size_bytes : up.size_bytes, up.value);
  finish(SdoOutcome::kOk, timed.t_ns);
  return true;
}

void SdoClientChannel::advance(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (!open_ || now_ns <= deadline_ns_) return;  // late only past the timeout
  ++timeouts_;
  send_abort(kAbortTimeout, out);
  if (attempts_ <= timing_.retries) {
    send_request(out);
    deadline_ns_ = now_ns + timing_.response_timeout_ns;
    return;
  }
  finish(SdoOutcome::kTimeout, now_ns);
}

void SdoClientChannel::cancel() noexcept {
  open_ = false;
  has_result_ = false;
}

bool SdoClientChannel::take_result(SdoResult& out) noexcept {
  if (!has_result_) return false;
  out = result_;
  has_result_ = false;
  return true;
}

}  // namespace zenith::ctl::canopen
