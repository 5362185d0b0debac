// Interface-name remapping for log replay: a log recorded on can0 is played on vcan0.
// Exact names win over the wildcard "*", which maps every other name.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace zenith::can {

class InterfaceMap {
 public:
  /// Maps `from` to `to`; `from` == "*" maps every name without an exact entry. A later entry
  /// for the same `from` replaces the earlier one.
  void add(std::string_view from, std::string_view to);

  /// Adds "OLD=NEW" or "*=NEW" (the command-line form). False, with a message, when the spec
  /// has no '=' or an empty side.
  bool add_spec(std::string_view spec, std::string* error);

  /// The name `iface` maps to (itself when nothing matches).
  std::string_view map(std::string_view iface) const noexcept;

  bool empty() const noexcept { return exact_.empty() && !wildcard_; }

 private:
  std::vector<std::pair<std::string, std::string>> exact_;
  std::optional<std::string> wildcard_;
};

}  // namespace zenith::can
