// SDO abort codes (CiA 301), the ones drives and encoders commonly send. Codes not listed here
// (manufacturer-specific ones included) are still valid in an abort frame.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "can_frames/frames/frame_spec.hpp"

namespace zenith::can {

enum class SdoAbortCode : std::uint32_t {
  kToggleBitNotAlternated = 0x05030000,
  kTimeout = 0x05040000,
  kCommandSpecifierInvalid = 0x05040001,
  kInvalidBlockSize = 0x05040002,
  kInvalidSequenceNumber = 0x05040003,
  kCrcError = 0x05040004,
  kOutOfMemory = 0x05040005,
  kUnsupportedAccess = 0x06010000,
  kReadOfWriteOnly = 0x06010001,
  kWriteOfReadOnly = 0x06010002,
  kObjectDoesNotExist = 0x06020000,
  kCannotMapToPdo = 0x06040041,
  kPdoLengthExceeded = 0x06040042,
  kParameterIncompatibility = 0x06040043,
  kInternalIncompatibility = 0x06040047,
  kHardwareError = 0x06060000,
  kLengthMismatch = 0x06070010,
  kLengthTooHigh = 0x06070012,
  kLengthTooLow = 0x06070013,
  kSubindexDoesNotExist = 0x06090011,
  kInvalidValue = 0x06090030,
  kValueTooHigh = 0x06090031,
  kValueTooLow = 0x06090032,
  kMaxBelowMin = 0x06090036,
  kResourceNotAvailable = 0x060A0023,
  kGeneralError = 0x08000000,
  kCannotTransfer = 0x08000020,
  kCannotTransferLocalControl = 0x08000021,
  kCannotTransferDeviceState = 0x08000022,
  kNoObjectDictionary = 0x08000023,
  kNoDataAvailable = 0x08000024,
};

inline constexpr std::array<ValueName, 31> kSdoAbortCodeNames{{
    {0x05030000, "toggle_bit_not_alternated", "Toggle bit not alternated"},
    {0x05040000, "timeout", "SDO protocol timed out"},
    {0x05040001, "command_specifier_invalid",
     "Client/server command specifier not valid or unknown"},
    {0x05040002, "invalid_block_size", "Invalid block size (block mode only)"},
    {0x05040003, "invalid_sequence_number", "Invalid sequence number (block mode only)"},
    {0x05040004, "crc_error", "CRC error (block mode only)"},
    {0x05040005, "out_of_memory", "Out of memory"},
    {0x06010000, "unsupported_access", "Unsupported access to an object"},
    {0x06010001, "read_of_write_only", "Attempt to read a write-only object"},
    {0x06010002, "write_of_read_only", "Attempt to write a read-only object"},
    {0x06020000, "object_does_not_exist", "Object does not exist in the object dictionary"},
    {0x06040041, "cannot_map_to_pdo", "Object cannot be mapped to the PDO"},
    {0x06040042, "pdo_length_exceeded",
     "Number and length of mapped objects exceed the PDO length"},
    {0x06040043, "parameter_incompatibility", "General parameter incompatibility"},
    {0x06040047, "internal_incompatibility", "General internal incompatibility in the device"},
    {0x06060000, "hardware_error", "Access failed due to a hardware error"},
    {0x06070010, "length_mismatch",
     "Data type does not match: length of service parameter does not match"},
    {0x06070012, "length_too_high",
     "Data type does not match: length of service parameter too high"},
    {0x06070013, "length_too_low", "Data type does not match: length of service parameter too low"},
    {0x06090011, "subindex_does_not_exist", "Sub-index does not exist"},
    {0x06090030, "invalid_value", "Invalid value for parameter (download only)"},
    {0x06090031, "value_too_high", "Value of parameter written too high (download only)"},
    {0x06090032, "value_too_low", "Value of parameter written too low (download only)"},
    {0x06090036, "max_below_min", "Maximum value is less than minimum value"},
    {0x060A0023, "resource_not_available", "Resource not available: SDO connection"},
    {0x08000000, "general_error", "General error"},
    {0x08000020, "cannot_transfer", "Data cannot be transferred or stored to the application"},
    {0x08000021, "cannot_transfer_local_control",
     "Data cannot be transferred or stored because of local control"},
    {0x08000022, "cannot_transfer_device_state",
     "Data cannot be transferred or stored because of the present device state"},
    {0x08000023, "no_object_dictionary",
     "Object dictionary not present or dynamic generation failed"},
    {0x08000024, "no_data_available", "No data available"},
}};

/// The name of an abort code ("object_does_not_exist"), or an empty view when it is not listed.
constexpr std::string_view sdo_abort_code_name(std::uint32_t code) noexcept {
  for (const ValueName& v : kSdoAbortCodeNames) {
    if (v.value == code) return v.name;
  }
  return {};
}

}  // namespace zenith::can
