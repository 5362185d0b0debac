// libFuzzer target: arbitrary frames into every decoder, decode_any and describe, and the
// scaling conversions. Beyond the sanitizers it checks the codecs' promises: a frame that
// decodes re-encodes to the same identifier, length and data (SDO: to the same value, as
// reserved bits are dropped), and decode_any agrees with the type's own decoder.
//
// Input: id (u16 LE; bits above 11 test the id check), flags (low 3 bits), len (any byte, so
// len > 8 too), 8 data bytes, then optionally a configuration (node ids and scaling, then the
// receiver's node id).
// Build and run with can_frames/fuzz/run_frames_fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "can_frames/frames/can_config.hpp"
#include "can_frames/frames/decode_any.hpp"
#include "can_frames/frames/describe.hpp"
#include "can_frames/frames/frame_table.hpp"
#include "can_frames/frames/scaling.hpp"

namespace {

using namespace zenith::can;

void require(bool condition) {
  if (!condition) std::abort();
}

bool same_on_bus(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len || a.flags != b.flags) return false;
  return std::memcmp(a.data.data(), b.data.data(), a.len < 8 ? a.len : 8) == 0;
}

/// Decodes with T's own decoder; when that succeeds, checks the re-encoding.
template <typename T>
void check_decoder(const CanFrame& frame, const AnyFrame& any, bool exact) {
  T value;
  const DecodeResult r = decode(frame, value);
  require(r.byte >= -1 && r.byte < 8);
  require((r.status == DecodeStatus::kBadValue) == (r.byte >= 0));
  if (!r.ok()) return;
  require(frame.len <= 8 && (frame.flags & (kFlagRtr | kFlagExtended | kFlagError)) == 0);
  const CanFrame again = encode(value);
  if (exact) require(same_on_bus(again, frame));
  T twice;
  require(decode(again, twice).ok() && twice == value);
  // decode_any may have picked another type for this id (roles, SDO specifier), but when it
  // picked a T-holding type it must hold the same value.
  if (any.result.ok() && std::holds_alternative<T>(any.value)) {
    require(std::get<T>(any.value) == value);
  }
}

CanConfig config_from(const std::uint8_t* data, std::size_t size) {
  CanConfig config;
  if (size < 6 + 4 + 4 + 1 + 4) return config;
  for (int i = 0; i < 3; ++i) config.nodes.drive_nodes[i] = data[i];
  for (int i = 0; i < 3; ++i) config.nodes.encoder_nodes[i] = data[3 + i];
  if (size > 19) config.nodes.receiver_node = data[19];
  std::uint32_t cpr, zero, pu;
  std::memcpy(&cpr, data + 6, 4);
  std::memcpy(&zero, data + 10, 4);
  std::memcpy(&pu, data + 15, 4);
  for (EncoderScaling& e : config.encoders) {
    e = {cpr, zero, static_cast<AngleRange>(data[14] & 1)};
  }
  config.drive.pu_per_rev = pu;
  return config;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  CanFrame frame;
  frame.id = static_cast<std::uint32_t>(data[0] | (data[1] << 8));
  frame.flags = data[2] & 0x7;
  frame.len = data[3];
  const std::size_t payload = size - 4 < 8 ? size - 4 : 8;
  std::memcpy(frame.data.data(), data + 4, payload);

  CanConfig config = config_from(data + 12, size > 12 ? size - 12 : 0);
  const bool valid_config = validate(config).empty();
  if (!valid_config) config = kDefaultCanConfig;

  for (const NodeMap& nodes : {kDefaultNodeMap, config.nodes}) {
    const AnyFrame any = decode_any(frame, nodes);
    require(any.known == classify(frame, nodes).has_value());
    require(any.known || std::holds_alternative<std::monostate>(any.value));
    require(any.result.ok() || std::holds_alternative<std::monostate>(any.value));
    if (any.known && any.result.ok())
      require(same_on_bus(encode_any(any.value), frame) || frame_spec(any.type).mux_value >= 0);

    check_decoder<NmtFrame>(frame, any, true);
    check_decoder<Sync>(frame, any, true);
    check_decoder<Emergency>(frame, any, true);
    check_decoder<Heartbeat>(frame, any, true);
    check_decoder<SdoDownloadRequest>(frame, any, false);
    check_decoder<SdoUploadRequest>(frame, any, false);
    check_decoder<SdoUploadResponse>(frame, any, false);
    check_decoder<SdoDownloadResponse>(frame, any, false);
    check_decoder<SdoAbort>(frame, any, false);
    check_decoder<EncoderPosition>(frame, any, true);
    check_decoder<DriveCommand>(frame, any, true);
    check_decoder<DriveStatus>(frame, any, true);
    check_decoder<DriveVelocity>(frame, any, true);
    check_decoder<ReceiverLevel>(frame, any, true);
  }

  require(!describe(frame, kDefaultNodeMap).empty());
  require(!describe(frame, config).empty());

  // The conversions, with the data bytes as an angle and as integers.
  double angle_rad;
  std::memcpy(&angle_rad, frame.data.data(), sizeof angle_rad);
  std::uint32_t counts;
  std::int32_t pu;
  std::memcpy(&counts, frame.data.data(), 4);
  std::memcpy(&pu, frame.data.data() + 4, 4);
  for (const EncoderScaling& e : config.encoders) {
    const std::uint32_t c = encoder_rad_to_counts(e, angle_rad);
    require(c < e.counts_per_rev);
    if (valid_config) require(encoder_rad_to_counts(e, encoder_counts_to_rad(e, c)) == c);
    (void)encoder_counts_to_rad(e, counts);
  }
  (void)drive_rad_to_pu(config.drive, angle_rad);
  (void)drive_rad_s_to_pu_s(config.drive, angle_rad);
  const double alpha_rad = drive_pu_to_rad(config.drive, pu);
  if (valid_config) require(drive_rad_to_pu(config.drive, alpha_rad) == pu);
  return 0;
}
