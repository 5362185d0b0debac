#include "plant/faults/fault_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

namespace zenith::plant {
namespace {

constexpr double kMaxTime_s = 1e6;  // about 11.6 days of bus time

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

FaultSpec parse_one(const config::YamlReader& r, const YAML::Node& node, const config::Loc& loc) {
  if (!node.IsMap()) r.expected(node, loc, "a mapping with at_s, kind and target");
  // The kind decides which parameter key is allowed, so find it first.
  const YAML::Node kind_node = node["kind"];
  if (!kind_node) r.fail(loc, "missing key 'kind'");
  const config::Loc kind_loc = loc.child("kind", config::YamlReader::line_of(kind_node, loc.line));
  const auto kind =
      kind_node.IsScalar() ? fault_kind_from_string(kind_node.Scalar()) : std::nullopt;
  if (!kind) {
    std::string names;
    for (const auto& k : kFaultKinds)
      names += fmt::format("{}{}", names.empty() ? "" : ", ", k.name);
    r.expected(kind_node, kind_loc, fmt::format("a fault kind ({})", names));
  }
  const FaultKindInfo& ki = info(*kind);
  std::vector<std::string_view> allowed = {"at_s", "duration_s", "target", "kind"};
  if (!ki.parameter.empty()) allowed.push_back(ki.parameter);
  const FaultSecondParameter* second = second_parameter(*kind);
  if (second != nullptr) allowed.push_back(second->name);

  FaultSpec f;
  f.kind = *kind;
  f.source_line = loc.line;
  f.value = ki.parameter_default;
  if (second != nullptr) f.value2 = second->default_value;
  bool have_at = false, have_target = false, have_parameter = false;
  std::optional<double> duration_s;
  for (const auto& e : r.mapping(node, loc, allowed)) {
    if (e.key == "at_s") {
      f.start_ns = seconds_to_ns(r.number_in(e.value, e.loc, 0.0, kMaxTime_s));
      have_at = true;
    } else if (e.key == "duration_s") {
      const double d = r.number(e.value, e.loc);
      if (d <= 0.0 || d > kMaxTime_s) {
        r.expected(e.value, e.loc, fmt::format("a duration in (0, {}] s", kMaxTime_s));
      }
      duration_s = d;
    } else if (e.key == "target") {
      const auto target =
          e.value.IsScalar() ? fault_target_from_string(e.value.Scalar()) : std::nullopt;
      if (!target) {
        r.expected(e.value, e.loc, "encoder_1..3, drive_1..3, leg_1..3, mechanism or receiver");
      }
      if (!accepts(ki, *target)) {
        r.fail(e.loc, fmt::format("a {} fault cannot apply to {}", ki.name, to_string(*target)));
      }
      f.target = *target;
      have_target = true;
    } else if (e.key == "kind") {
      // read above
    } else if (second != nullptr && e.key == second->name) {
      f.value2 = r.number_in(e.value, e.loc, second->min, second->max);
    } else {  // the kind's parameter
      f.value = (f.kind == FaultKind::kDriveFault || f.kind == FaultKind::kBusCorrupt)
                    ? static_cast<double>(r.integer(e.value, e.loc,
                                                    static_cast<std::int64_t>(ki.parameter_min),
                                                    static_cast<std::int64_t>(ki.parameter_max)))
                    : r.number_in(e.value, e.loc, ki.parameter_min, ki.parameter_max);
      have_parameter = true;
    }
  }
  if (!have_at) r.fail(loc, "missing key 'at_s'");
  if (!have_target) {
    if (!ki.mechanism) r.fail(loc, fmt::format("missing key 'target' for a {} fault", ki.name));
    f.target = {TargetType::kMechanism, 0};
  }
  if (!have_parameter && ki.parameter_required) {
    r.fail(loc, fmt::format("missing key '{}' for a {} fault", ki.parameter, ki.name));
  }
  if (duration_s) f.end_ns = f.start_ns + seconds_to_ns(*duration_s);
  return f;
}

}  // namespace

std::vector<FaultSpec> parse_faults_node(const config::YamlReader& reader, const YAML::Node& node,
                                         const config::Loc& loc) {
  std::vector<FaultSpec> faults;
  for (const auto& item : reader.list(node, loc))
    faults.push_back(parse_one(reader, item.value, item.loc));
  return faults;
}

}  // namespace zenith::plant
