// The antenna:, beacon: and receiver: sections: absent, defaults, every key, the track table,
// errors naming file, line and key, and docs/plant.md's tables as the tables give them.
#include "plant/rf/rf_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "plant/rf/beacon.hpp"
#include "plant/rf/rf_param_tables.hpp"
#include "tools/config/param_docs.hpp"

namespace zenith::plant::rf {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_rf_string(text, "rf.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RfConfig, AbsentIsNoReceiverEmptyIsTheDefaults) {
  EXPECT_FALSE(parse_rf_string("{}\n", "rf.yaml").has_value());
  const auto c = parse_rf_string("receiver:\n", "rf.yaml");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->antenna.diameter_m, 1.2);
  EXPECT_EQ(c->antenna.frequency_hz, 12e9);
  EXPECT_EQ(c->antenna.edge_taper_db, 12.0);
  EXPECT_EQ(c->beacon.kind, BeaconKind::geostationary);
  EXPECT_EQ(c->receiver.averaging_time_ms, 100);
  EXPECT_EQ(c->receiver.lock_threshold_dbhz, 40.0);
  EXPECT_TRUE(is_rf_section("beacon"));
  EXPECT_FALSE(is_rf_section("site"));
}

TEST(RfConfig, ReadsEveryKey) {
  const auto c = parse_rf_string(R"(
antenna: {diameter_m: 2.4, frequency_hz: 20.2e9, aperture_efficiency: 0.7, edge_taper_db: 10}
beacon:
  kind: geostationary
  station_latitude_deg: -33.9
  station_longitude_deg: 18.4
  station_height_m: 12
  satellite_longitude_deg: 7
  inclination_deg: 2.5
  node_phase_deg: 90
  drift_deg_per_day: -0.02
receiver:
  beacon_level_dbm: -65
  cn0_dbhz: 62
  averaging_time_ms: 50
  lock_threshold_dbhz: 38
  lock_hysteresis_db: 2
  reacquisition_ms: 1500
  latency_ms: 12
  scintillation_sigma_db: 0.3
  scintillation_corner_hz: 0.2
  system_noise_k: 120
  if_bandwidth_hz: 3000
)",
                                 "rf.yaml");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->antenna.diameter_m, 2.4);
  EXPECT_EQ(c->antenna.frequency_hz, 20.2e9);
  EXPECT_EQ(c->antenna.aperture_efficiency, 0.7);
  EXPECT_EQ(c->antenna.edge_taper_db, 10.0);
  const GeoBeaconParams& g = c->beacon.geostationary;
  EXPECT_EQ(g.station_latitude_deg, -33.9);
  EXPECT_EQ(g.station_longitude_deg, 18.4);
  EXPECT_EQ(g.station_height_m, 12.0);
  EXPECT_EQ(g.satellite_longitude_deg, 7.0);
  EXPECT_EQ(g.inclination_deg, 2.5);
  EXPECT_EQ(g.node_phase_deg, 90.0);
  EXPECT_EQ(g.drift_deg_per_day, -0.02);
  const ReceiverParams& r = c->receiver;
  EXPECT_EQ(r.beacon_level_dbm, -65.0);
  EXPECT_EQ(r.cn0_dbhz, 62.0);
  EXPECT_EQ(r.averaging_time_ms, 50);
  EXPECT_EQ(r.lock_threshold_dbhz, 38.0);
  EXPECT_EQ(r.lock_hysteresis_db, 2.0);
  EXPECT_EQ(r.reacquisition_ms, 1500);
  EXPECT_EQ(r.latency_ms, 12);
  EXPECT_EQ(r.scintillation_sigma_db, 0.3);
  EXPECT_EQ(r.scintillation_corner_hz, 0.2);
  EXPECT_EQ(r.system_noise_k, 120.0);
  EXPECT_EQ(r.if_bandwidth_hz, 3000.0);
}

TEST(RfConfig, ReadsATrack) {
  const auto c = parse_rf_string(R"(
beacon:
  kind: track
  track:
    - [0, 120, 10]
    - [1.5, 121, 11.5]
    - [3, 122.5, 13]
)",
                                 "rf.yaml");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->beacon.kind, BeaconKind::track);
  ASSERT_EQ(c->beacon.track.size(), 3u);
  EXPECT_EQ(c->beacon.track[1].t_s, 1.5);
  EXPECT_EQ(c->beacon.track[1].az_deg, 121.0);
  EXPECT_EQ(c->beacon.track[2].el_deg, 13.0);
  EXPECT_NO_THROW(Beacon{c->beacon});
}

TEST(RfConfig, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of("receiver:\n  cn0_dbhz: 130\n"),
            "rf.yaml:2: receiver.cn0_dbhz: expected a number in [0, 120], got \"130\"");
  EXPECT_EQ(error_of("antenna:\n  diameter_m: 1\n  colour: red\n").rfind("rf.yaml:3: antenna", 0),
            0u)
      << error_of("antenna:\n  diameter_m: 1\n  colour: red\n");
  EXPECT_NE(error_of("receiver:\n  averaging_time_ms: 1.5\n")
                .find("rf.yaml:2: receiver.averaging_time_ms"),
            std::string::npos);
  EXPECT_NE(error_of("beacon:\n  kind: moon\n").find("rf.yaml:2: beacon.kind"), std::string::npos);
  EXPECT_EQ(error_of("beacon:\n  kind: track\n"),
            "rf.yaml:2: beacon.kind: kind track needs a track: table");
  EXPECT_NE(error_of("beacon:\n  track:\n    - [0, 1, 2]\n    - [0, 1, 3]\n")
                .find("rf.yaml:4: beacon.track[1]: expected t_s > 0 (the row before), got 0"),
            std::string::npos)
      << error_of("beacon:\n  track:\n    - [0, 1, 2]\n    - [0, 1, 3]\n");
  EXPECT_NE(error_of("beacon:\n  track:\n    - [0, 1, 2]\n    - [1, 1, 95]\n")
                .find("rf.yaml:4: beacon.track[1]: expected el_deg in -90..90, got 95"),
            std::string::npos);
  EXPECT_NE(error_of("beacon:\n  track:\n    - [0, 1, 2]\n").find("rf.yaml:3: beacon.track"),
            std::string::npos);
  EXPECT_NE(error_of("site: {}\n").find("rf.yaml:1"), std::string::npos);
}

TEST(RfConfig, DocsTablesAreTheTables) {
  const std::string text = config::params::read_text(ZENITH_PLANT_DOCS);
  EXPECT_EQ(params::generated_rf_docs(text), text) << "run zenith-plant-config-docs docs/plant.md";
  EXPECT_THROW((void)params::rf_rows("antennae", RfConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant::rf
