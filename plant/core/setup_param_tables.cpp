// The tables: one line per key, in the file's order. A range here is the only one the reader
// knows; the docs tables are generated from these lines.
#include "plant/core/setup_param_tables.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>

#include "plant/kinematics/geometry_param_tables.hpp"
#include "plant/physics/plant_config_docs.hpp"
#include "plant/rf/rf_param_tables.hpp"
#include "tools/config/param_docs.hpp"

namespace zenith::plant::params {
namespace {

constexpr double kU16 = 0xFFFF;

using C = CanopenSettings;
const std::array<Param<C>, 7> kCanopen{{
    {"heartbeat_ms", Unit::kWholeMs, Range::at_least(0.0, kU16),
     "0x1017 of every node (the master sets its own)", &C::heartbeat_ms},
    {"drive_pu_per_rev", Unit::kCount, Range::at_least(1.0, 1 << 30),
     "drive position units per joint revolution", &C::drive_pu_per_rev},
    {"rpdo_timeout_ms", Unit::kWholeMs, Range::at_least(0.0, kU16),
     "0x1400:05 of the drives (0: off until set)", &C::rpdo_timeout_ms},
    {"following_error_window_pu", Unit::kCount, Range::at_least(0.0, 0xFFFFFFFF), "0x6065",
     &C::following_error_window_pu},
    {"following_error_timeout_ms", Unit::kWholeMs, Range::at_least(0.0, kU16), "0x6066",
     &C::following_error_timeout_ms},
    // CiA 301: 241..251 reserved, 252/253 RTR-only (not sent by the encoders).
    {"encoder_transmission_type", Unit::kCount,
     Range::with_gap(1.0, 255.0, 241.0, 253.0,
                     "1..240 (every n SYNCs) or 254/255 (cyclic on 0x6200)"),
     "0x1800:02 (254: cyclic on 0x6200; 1..240: every n SYNCs)", &C::encoder_transmission_type},
    {"encoder_cyclic_timer_ms", Unit::kWholeMs, Range::at_least(0.0, kU16), "0x6200",
     &C::encoder_cyclic_timer_ms},
}};

using S = PlantSetup;
const std::array<Param<S>, 1> kTruth{{
    {"rate_hz", Unit::kNone, Range::at_least(1.0, 1000.0),
     "ground truth over DDS; its period a whole number of physics steps", &S::truth_rate_hz, "Hz"},
}};

}  // namespace

std::span<const Param<CanopenSettings>> canopen_params() { return kCanopen; }
std::span<const Param<PlantSetup>> truth_params() { return kTruth; }

std::vector<DocRow> setup_rows(std::string_view section, const PlantSetup& s) {
  std::vector<DocRow> rows;
  if (section == "canopen") {
    append_rows(rows, canopen_params(), s.canopen, "");
  } else if (section == "truth") {
    append_rows(rows, truth_params(), s, "");
  } else if (section == "geometry") {
    rows = geometry_rows(s.geometry);
  } else {
    throw std::invalid_argument(fmt::format("no parameter table for plant section {:?}", section));
  }
  return rows;
}

std::string generated_plant_page(std::string_view docs_text) {
  std::string text = rf::params::generated_rf_docs(generated_plant_docs(docs_text));
  const PlantSetup defaults = default_plant_setup();
  for (const std::string_view section : kSetupSections) {
    const std::string name = fmt::format("plant {}", section);
    text = replace_between(text, markdown_begin(name), markdown_end(name),
                           docs_table(setup_rows(section, defaults)));
  }
  return text;
}

}  // namespace zenith::plant::params
