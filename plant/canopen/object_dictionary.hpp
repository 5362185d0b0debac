// A CANopen object dictionary of fixed capacity: entries (index, sub-index) of 1, 2 or 4 bytes
// with an access type, a value, its power-on value and an optional range. All storage is inside
// the object, so nothing allocates once the node is built; lookups are linear (SDO only), the
// nodes' own per-frame accesses go through handles.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "can_frames/frames/sdo_abort_codes.hpp"

namespace zenith::plant::canopen {

enum class DataType : std::uint8_t {
  kUnsigned8,
  kUnsigned16,
  kUnsigned32,
  kInteger8,
  kInteger16,
  kInteger32,
};

/// CiA 301 access types. kConst and kReadOnly both refuse writes; kConst never changes.
enum class Access : std::uint8_t { kReadOnly, kReadWrite, kWriteOnly, kConst };

constexpr std::uint8_t size_bytes(DataType type) noexcept {
  switch (type) {
    case DataType::kUnsigned8:
    case DataType::kInteger8:
      return 1;
    case DataType::kUnsigned16:
    case DataType::kInteger16:
      return 2;
    case DataType::kUnsigned32:
    case DataType::kInteger32:
      return 4;
  }
  return 4;
}

constexpr bool is_signed(DataType type) noexcept {
  return type == DataType::kInteger8 || type == DataType::kInteger16 ||
         type == DataType::kInteger32;
}

constexpr bool is_readable(Access access) noexcept { return access != Access::kWriteOnly; }
constexpr bool is_writable(Access access) noexcept {
  return access == Access::kReadWrite || access == Access::kWriteOnly;
}

/// The numeric value of `raw` (the low size_bytes(type) bytes, little-endian) as the type reads
/// it: sign-extended for the signed types.
std::int64_t numeric_value(DataType type, std::uint32_t raw) noexcept;
/// `raw` cut to the type's size.
std::uint32_t truncate_to(DataType type, std::uint32_t raw) noexcept;

struct ObjectEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  DataType type = DataType::kUnsigned32;
  Access access = Access::kReadOnly;
  std::uint32_t value = 0;           ///< raw little-endian bits, size_bytes(type) of them used
  std::uint32_t power_on_value = 0;  ///< restored by the NMT resets
  bool has_range = false;
  std::int64_t min = 0;  ///< numeric (see numeric_value), checked on SDO download
  std::int64_t max = 0;
  const char* name = "";  ///< for the documentation table and test messages
};

/// A slot in the dictionary; stable for the dictionary's life.
struct EntryHandle {
  std::uint8_t slot = 0xFF;
  constexpr bool valid() const noexcept { return slot != 0xFF; }
};

/// What an SDO lookup found: an entry, or the CiA 301 abort code saying why not.
struct Lookup {
  ObjectEntry* entry = nullptr;
  can::SdoAbortCode abort = can::SdoAbortCode::kObjectDoesNotExist;
};

class ObjectDictionary {
 public:
  static constexpr std::size_t kCapacity = 64;

  struct Range {
    std::int64_t min;
    std::int64_t max;
  };

  /// Adds an entry at construction time. Throws std::logic_error when full or when the
  /// (index, sub-index) exists already: both are programming errors of a node's table.
  EntryHandle add(std::uint16_t index, std::uint8_t subindex, DataType type, Access access,
                  std::uint32_t power_on_value, const char* name);
  EntryHandle add(std::uint16_t index, std::uint8_t subindex, DataType type, Access access,
                  std::uint32_t power_on_value, Range range, const char* name);

  /// The entry, or kObjectDoesNotExist when no entry has the index, kSubindexDoesNotExist when
  /// the index exists without that sub-index.
  Lookup find(std::uint16_t index, std::uint8_t subindex) noexcept;
  const ObjectEntry* find_entry(std::uint16_t index, std::uint8_t subindex) const noexcept;
  /// The handle of an existing entry; invalid when there is none.
  EntryHandle handle_of(std::uint16_t index, std::uint8_t subindex) const noexcept;

  ObjectEntry& entry(EntryHandle h) noexcept { return entries_[h.slot]; }
  const ObjectEntry& entry(EntryHandle h) const noexcept { return entries_[h.slot]; }
  std::uint32_t get(EntryHandle h) const noexcept { return entries_[h.slot].value; }
  std::int64_t get_numeric(EntryHandle h) const noexcept;
  void set(EntryHandle h, std::uint32_t raw) noexcept;

  /// Every entry with index in [first, last] back to its power-on value.
  void restore_power_on(std::uint16_t first_index, std::uint16_t last_index) noexcept;

  std::size_t size() const noexcept { return size_; }
  const ObjectEntry* begin() const noexcept { return entries_.data(); }
  const ObjectEntry* end() const noexcept { return entries_.data() + size_; }

 private:
  EntryHandle add_entry(const ObjectEntry& e);

  std::array<ObjectEntry, kCapacity> entries_{};
  std::size_t size_ = 0;
};

}  // namespace zenith::plant::canopen
