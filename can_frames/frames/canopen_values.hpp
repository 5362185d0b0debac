// Enumerated CANopen values (CiA 301) and their names, side by side so they cannot drift. The
// name tables feed the frame table's signals: DBC VAL_ tables, the reference and describe().
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/frames/frame_spec.hpp"

namespace zenith::can {

/// NMT command specifier (NMT frame byte 0).
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

inline constexpr std::array<ValueName, 5> kNmtCommandNames{{
    {0x01, "start", "start remote node: enter operational"},
    {0x02, "stop", "stop remote node: enter stopped"},
    {0x80, "enter_pre_operational", "enter pre-operational"},
    {0x81, "reset_node", "reset the application and communication"},
    {0x82, "reset_communication", "reset communication"},
}};

/// NMT state in heartbeat byte 0; kBootUp is the boot-up message.
enum class NmtState : std::uint8_t {
  kBootUp = 0,
  kStopped = 4,
  kOperational = 5,
  kPreOperational = 127,
};

inline constexpr std::array<ValueName, 4> kNmtStateNames{{
    {0, "boot_up", "boot-up message: the node entered pre-operational after a reset"},
    {4, "stopped", "stopped"},
    {5, "operational", "operational"},
    {127, "pre_operational", "pre-operational"},
}};

/// SDO client command specifier (ccs, bits 7..5 of byte 0 of frames to 0x600 + node).
inline constexpr std::uint8_t kCcsDownloadSegment = 0;
inline constexpr std::uint8_t kCcsInitiateDownload = 1;
inline constexpr std::uint8_t kCcsInitiateUpload = 2;
inline constexpr std::uint8_t kCcsUploadSegment = 3;
inline constexpr std::uint8_t kCsAbort = 4;  ///< the same in both directions
inline constexpr std::uint8_t kCcsBlockUpload = 5;
inline constexpr std::uint8_t kCcsBlockDownload = 6;

/// SDO server command specifier (scs, bits 7..5 of byte 0 of frames from 0x580 + node).
inline constexpr std::uint8_t kScsUploadSegment = 0;
inline constexpr std::uint8_t kScsDownloadSegment = 1;
inline constexpr std::uint8_t kScsInitiateUpload = 2;
inline constexpr std::uint8_t kScsInitiateDownload = 3;
inline constexpr std::uint8_t kScsBlockDownload = 5;
inline constexpr std::uint8_t kScsBlockUpload = 6;

inline constexpr std::array<ValueName, 7> kSdoClientCommandNames{{
    {0, "download_segment", "download segment request (segmented transfer, unsupported)"},
    {1, "initiate_download", "initiate download request"},
    {2, "initiate_upload", "initiate upload request"},
    {3, "upload_segment", "upload segment request (segmented transfer, unsupported)"},
    {4, "abort", "abort transfer"},
    {5, "block_upload", "block upload (unsupported)"},
    {6, "block_download", "block download (unsupported)"},
}};

inline constexpr std::array<ValueName, 7> kSdoServerCommandNames{{
    {0, "upload_segment", "upload segment response (segmented transfer, unsupported)"},
    {1, "download_segment", "download segment response (segmented transfer, unsupported)"},
    {2, "initiate_upload", "initiate upload response"},
    {3, "initiate_download", "initiate download response"},
    {4, "abort", "abort transfer"},
    {5, "block_download", "block download (unsupported)"},
    {6, "block_upload", "block upload (unsupported)"},
}};

}  // namespace zenith::can
