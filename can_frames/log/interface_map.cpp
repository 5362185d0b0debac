#include "can_frames/log/interface_map.hpp"

#include <fmt/format.h>

namespace zenith::can {

void InterfaceMap::add(std::string_view from, std::string_view to) {
  if (from == "*") {
    wildcard_ = std::string(to);
    return;
  }
  for (auto& [old_name, new_name] : exact_) {
    if (old_name == from) {
      new_name = std::string(to);
      return;
    }
  }
  exact_.emplace_back(std::string(from), std::string(to));
}

bool InterfaceMap::add_spec(std::string_view spec, std::string* error) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == spec.size()) {
    if (error != nullptr) {
      *error = fmt::format("interface mapping '{}': expected OLD=NEW or *=NEW", spec);
    }
    return false;
  }
  add(spec.substr(0, eq), spec.substr(eq + 1));
  return true;
}

std::string_view InterfaceMap::map(std::string_view iface) const noexcept {
  for (const auto& [old_name, new_name] : exact_) {
    if (old_name == iface) return new_name;
  }
  if (wildcard_) return *wildcard_;
  return iface;
}

}  // namespace zenith::can
