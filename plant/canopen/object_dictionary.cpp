#include "plant/canopen/object_dictionary.hpp"

#include <stdexcept>

namespace zenith::plant::canopen {

std::uint32_t truncate_to(DataType type, std::uint32_t raw) noexcept {
  switch (size_bytes(type)) {
    case 1:
      return raw & 0xFFu;
    case 2:
      return raw & 0xFFFFu;
    default:
      return raw;
  }
}

std::int64_t numeric_value(DataType type, std::uint32_t raw) noexcept {
  const std::uint32_t v = truncate_to(type, raw);
  switch (type) {
    case DataType::kInteger8:
      return static_cast<std::int8_t>(static_cast<std::uint8_t>(v));
    case DataType::kInteger16:
      return static_cast<std::int16_t>(static_cast<std::uint16_t>(v));
    case DataType::kInteger32:
      return static_cast<std::int32_t>(v);
    default:
      return static_cast<std::int64_t>(v);
  }
}

EntryHandle ObjectDictionary::add(std::uint16_t index, std::uint8_t subindex, DataType type,
                                  Access access, std::uint32_t power_on_value, const char* name) {
  ObjectEntry e;
  e.index = index;
  e.subindex = subindex;
  e.type = type;
  e.access = access;
  e.value = e.power_on_value = truncate_to(type, power_on_value);
  e.name = name;
  return add_entry(e);
}

EntryHandle ObjectDictionary::add(std::uint16_t index, std::uint8_t subindex, DataType type,
                                  Access access, std::uint32_t power_on_value, Range range,
                                  const char* name) {
  ObjectEntry e;
  e.index = index;
  e.subindex = subindex;
  e.type = type;
  e.access = access;
  e.value = e.power_on_value = truncate_to(type, power_on_value);
  e.has_range = true;
  e.min = range.min;
  e.max = range.max;
  e.name = name;
  return add_entry(e);
}

EntryHandle ObjectDictionary::add_entry(const ObjectEntry& e) {
  if (size_ >= kCapacity) throw std::logic_error("object dictionary full");
  if (find_entry(e.index, e.subindex) != nullptr) {
    throw std::logic_error("object dictionary: duplicate entry");
  }
  entries_[size_] = e;
  return EntryHandle{static_cast<std::uint8_t>(size_++)};
}

Lookup ObjectDictionary::find(std::uint16_t index, std::uint8_t subindex) noexcept {
  Lookup result;
  for (std::size_t i = 0; i < size_; ++i) {
    ObjectEntry& e = entries_[i];
    if (e.index != index) continue;
    if (e.subindex == subindex) return Lookup{&e, can::SdoAbortCode::kGeneralError};
    result.abort = can::SdoAbortCode::kSubindexDoesNotExist;
  }
  return result;
}

const ObjectEntry* ObjectDictionary::find_entry(std::uint16_t index,
                                                std::uint8_t subindex) const noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    if (entries_[i].index == index && entries_[i].subindex == subindex) return &entries_[i];
  }
  return nullptr;
}

EntryHandle ObjectDictionary::handle_of(std::uint16_t index, std::uint8_t subindex) const noexcept {
  const ObjectEntry* e = find_entry(index, subindex);
  if (e == nullptr) return {};
  return EntryHandle{static_cast<std::uint8_t>(e - entries_.data())};
}

std::int64_t ObjectDictionary::get_numeric(EntryHandle h) const noexcept {
  const ObjectEntry& e = entries_[h.slot];
  return numeric_value(e.type, e.value);
}

void ObjectDictionary::set(EntryHandle h, std::uint32_t raw) noexcept {
  ObjectEntry& e = entries_[h.slot];
  e.value = truncate_to(e.type, raw);
}

void ObjectDictionary::restore_power_on(std::uint16_t first_index,
                                        std::uint16_t last_index) noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    ObjectEntry& e = entries_[i];
    if (e.index >= first_index && e.index <= last_index) e.value = e.power_on_value;
  }
}

}  // namespace zenith::plant::canopen
