// The tables: one line per key, in the file's order. A range here is the only one the reader
// knows; the docs tables are generated from these lines. Values are stored as written (the unit
// in the key), so every unit is only a label.
#include "plant/rf/rf_param_tables.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "tools/config/param_docs.hpp"

namespace zenith::plant::rf::params {
namespace {

constexpr Range in(double lo, double hi) { return Range::at_least(lo, hi); }
constexpr Unit kN = Unit::kNone;
constexpr Unit kMs = Unit::kWholeMs;

using A = AntennaParams;
const std::array<Param<A>, 4> kAntenna{{
    {"diameter_m", kN, in(0.1, 100.0), "reflector diameter D", &A::diameter_m, "m"},
    {"frequency_hz", kN, in(1e8, 3e11), "beacon frequency (λ = c / f)", &A::frequency_hz, "Hz"},
    {"aperture_efficiency", kN, in(0.01, 1.0), "η of the peak gain η (π D / λ)²",
     &A::aperture_efficiency},
    {"edge_taper_db", kN, in(0.0, 40.0), "illumination at the rim below the centre",
     &A::edge_taper_db, "dB"},
}};

using G = GeoBeaconParams;
const std::array<Param<G>, 7> kGeo{{
    {"station_latitude_deg", kN, in(-90.0, 90.0), "geodetic (WGS 84)", &G::station_latitude_deg,
     "°"},
    {"station_longitude_deg", kN, in(-180.0, 180.0), "east positive", &G::station_longitude_deg,
     "°"},
    {"station_height_m", kN, in(-1000.0, 10000.0), "above the ellipsoid", &G::station_height_m,
     "m"},
    {"satellite_longitude_deg", kN, in(-360.0, 360.0), "mean longitude at t = 0, east positive",
     &G::satellite_longitude_deg, "°"},
    {"inclination_deg", kN, in(0.0, 15.0), "orbit inclination: the figure-of-eight's height",
     &G::inclination_deg, "°"},
    {"node_phase_deg", kN, in(-360.0, 360.0), "argument of latitude at t = 0 (0: at the node)",
     &G::node_phase_deg, "°"},
    {"drift_deg_per_day", kN, in(-10.0, 10.0), "of the mean longitude, per 86400 s",
     &G::drift_deg_per_day, "°/day"},
}};

using R = ReceiverParams;
const std::array<Param<R>, 11> kReceiver{{
    {"beacon_level_dbm", kN, in(-200.0, 30.0), "clear sky, on axis, at the receiver's input",
     &R::beacon_level_dbm, "dBm"},
    {"cn0_dbhz", kN, in(0.0, 120.0), "C/N0 clear sky, on axis", &R::cn0_dbhz, "dB-Hz"},
    {"averaging_time_ms", kMs, in(1.0, static_cast<double>(kMaxAveragingTimeMs)),
     "detector's window T (0x2110 at power-on)", &R::averaging_time_ms},
    {"lock_threshold_dbhz", kN, in(0.0, 120.0), "lock lost below (0x2111 at power-on)",
     &R::lock_threshold_dbhz, "dB-Hz"},
    {"lock_hysteresis_db", kN, in(0.0, 20.0), "regained above threshold + this",
     &R::lock_hysteresis_db, "dB"},
    {"reacquisition_ms", kMs, in(0.0, 600000.0), "that long above it before lock",
     &R::reacquisition_ms},
    {"latency_ms", kMs, in(0.0, static_cast<double>(kMaxLatencyMs)), "window end to transmission",
     &R::latency_ms},
    {"scintillation_sigma_db", kN, in(0.0, 5.0), "standard deviation; 0: none",
     &R::scintillation_sigma_db, "dB"},
    {"scintillation_corner_hz", kN, in(0.001, 100.0), "its spectrum falls as f⁻² above",
     &R::scintillation_corner_hz, "Hz"},
    {"system_noise_k", kN, in(10.0, 10000.0), "clear-sky system noise temperature",
     &R::system_noise_k, "K"},
    {"if_bandwidth_hz", kN, in(1.0, 1e8), "detector's band (interferer as noise, noise floor)",
     &R::if_bandwidth_hz, "Hz"},
}};

}  // namespace

std::span<const Param<AntennaParams>> antenna_params() { return kAntenna; }
std::span<const Param<GeoBeaconParams>> geo_beacon_params() { return kGeo; }
std::span<const Param<ReceiverParams>> receiver_params() { return kReceiver; }

std::vector<DocRow> rf_rows(std::string_view section, const RfConfig& c) {
  std::vector<DocRow> rows;
  if (section == "antenna") {
    append_rows(rows, antenna_params(), c.antenna, "");
  } else if (section == "beacon") {
    rows.push_back({"kind", "`geostationary` \\| `track`",
                    c.beacon.kind == BeaconKind::track ? "track" : "geostationary",
                    "a satellite on its orbit, or the table below"});
    append_rows(rows, geo_beacon_params(), c.beacon.geostationary, "");
    rows.push_back(
        {"track",
         fmt::format("a list of 2..{} rows `[t_s, az_deg, el_deg]`, t_s increasing", kMaxTrackRows),
         "absent", "kind track: the beacon's direction in the site frame"});
  } else if (section == "receiver") {
    append_rows(rows, receiver_params(), c.receiver, "");
  } else {
    throw std::invalid_argument(fmt::format("no parameter table for plant section {:?}", section));
  }
  return rows;
}

std::string generated_rf_docs(std::string_view docs_text) {
  const RfConfig defaults{};
  std::string text(docs_text);
  for (const std::string_view section : kRfSections) {
    const std::string name = fmt::format("plant {}", section);
    text = replace_between(text, markdown_begin(name), markdown_end(name),
                           docs_table(rf_rows(section, defaults)));
  }
  return text;
}

}  // namespace zenith::plant::rf::params
