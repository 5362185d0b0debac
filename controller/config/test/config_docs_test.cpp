// The docs table and the example file are what the parameter tables give: a key, range or
// default changed in a table and not regenerated (zenith-acu-config-docs) fails here.
#include "controller/config/config_docs.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "controller/config/acu_config.hpp"
#include "tools/config/param_docs.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::ctl {
namespace {

using config::params::markdown_begin;
using config::params::markdown_end;
using config::params::replace_between;

using ::testing::HasSubstr;

// The first line where `actual` differs from `wanted`, or empty.
std::string first_difference(const std::string& wanted, const std::string& actual) {
  std::istringstream w(wanted);
  std::istringstream a(actual);
  std::string wl;
  std::string al;
  for (int line = 1;; ++line) {
    const bool more_w = static_cast<bool>(std::getline(w, wl));
    const bool more_a = static_cast<bool>(std::getline(a, al));
    if (!more_w && !more_a) return {};
    if (more_w != more_a || wl != al) {
      return "line " + std::to_string(line) + ": the tables give \"" + wl + "\", the file has \"" +
             al + "\"";
    }
  }
}

TEST(ConfigDocs, DocsTableIsTheTables) {
  const std::string docs = config::params::read_text(ZENITH_ACU_DOCS);
  ASSERT_FALSE(docs.empty());
  EXPECT_EQ(first_difference(generated_docs(docs), docs), "")
      << "docs/acu-config.md differs from the parameter tables: run zenith-acu-config-docs";
}

TEST(ConfigDocs, ExampleIsTheTables) {
  const std::string example = config::params::read_text(ZENITH_ACU_EXAMPLE);
  ASSERT_FALSE(example.empty());
  EXPECT_EQ(first_difference(generated_example(example), example), "")
      << "examples/acu.yaml differs from the parameter tables: run zenith-acu-config-docs";
}

TEST(ConfigDocs, TableRowsComeFromOneDeclaration) {
  const std::string table = control_docs_table();
  EXPECT_THAT(table, HasSubstr("| `gains.rest_deadzone_deg` | 0..10 ° | 0.016 |"));
  EXPECT_THAT(table, HasSubstr("| `target_lead_ms` | 0..3600000 ms | 20 |"));
  EXPECT_THAT(table, HasSubstr("| `gains.kp` | [0, 1) | 0 |"));
  EXPECT_THAT(control_example_yaml(), HasSubstr("  gains:\n    kp: 0\n"));
  EXPECT_THAT(loop_docs_table(), HasSubstr("| `lock_memory` | `true` \\| `false` | true |"));
  EXPECT_THAT(loop_example_yaml(),
              HasSubstr("  rt_priority: 0\n  cpus: []\n  lock_memory: true\n"));
  EXPECT_THAT(supervision_docs_table(),
              HasSubstr("| `encoder_missing_hold_cycles` | 1..1000000 | 3 |"));
}

// A struct built in code is held to the range a file is: there is one range per key.
TEST(ConfigDocs, OneRangeForTheFileAndForCode) {
  AcuConfig c = default_acu_config();
  c.control.gains.rest_deadzone_rad = deg_to_rad(11.0);
  EXPECT_THAT(validate(c),
              HasSubstr("control: gains.rest_deadzone_deg: expected a number in [0, 10], got 11"));
  try {
    (void)parse_acu_config_string("control: {gains: {rest_deadzone_deg: 11}}\n", "acu.yaml");
    ADD_FAILURE() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("acu.yaml:1: control.gains.rest_deadzone_deg: expected a "
                                    "number in [0, 10], got \"11\""));
  }
  c = default_acu_config();
  c.supervision.beta_alpha_threshold_rad = deg_to_rad(200.0);
  EXPECT_THAT(validate(c), HasSubstr("supervision: beta_alpha_threshold_deg: expected a number in "
                                     "(0, 180], got 200"));
  c = default_acu_config();
  c.loop.telemetry_ring_samples = 1u << 21;
  EXPECT_EQ(validate(c),
            "loop.telemetry_ring_samples: expected a number in [1, 1048576], got 2097152");
}

TEST(ConfigDocs, CanopenRowsComeFromItsTables) {
  const std::string table = canopen_docs_table();
  EXPECT_THAT(table, HasSubstr("| `startup.sdo.retries` | 0..10 | 2 | attempts = retries + 1 |"));
  EXPECT_THAT(table, HasSubstr("| `startup.heartbeat_producer_ms` | 1..65535 ms | 100 |"));
  EXPECT_THAT(table, HasSubstr("| `cycle.sync_counter_overflow` | 0, 2..240 | 240 |"));
  EXPECT_THAT(table, HasSubstr("| `nodes.encoders` | 3 node ids, 1..127 | [0x11, 0x12, 0x13] |"));
  EXPECT_THAT(canopen_example_yaml(),
              HasSubstr("  startup:\n    sdo:\n      response_timeout_ms: 200\n      retries: 2\n"
                        "    boot_timeout_ms: 2000\n"));
  const AcuConfig c = parse_acu_config_string(canopen_example_yaml(), "example.yaml");
  EXPECT_EQ(c.canopen.can.nodes.encoder_nodes,
            default_acu_config().canopen.can.nodes.encoder_nodes);
  EXPECT_EQ(c.canopen.startup.mode_display_reread_ns,
            default_acu_config().canopen.startup.mode_display_reread_ns);
}

// canopen::validate's own checks come first; what they let through is held to the table.
TEST(ConfigDocs, CanopenRangesHoldForCode) {
  AcuConfig c = default_acu_config();
  c.canopen.startup.heartbeat_timeout_factor = 101;
  EXPECT_EQ(validate(c),
            "canopen: startup.heartbeat_timeout_factor: expected a number in [2, 100], got 101");
  c = default_acu_config();
  c.canopen.startup.encoder_transmission_type = 245;
  EXPECT_EQ(
      validate(c),
      "canopen: startup.encoder_transmission_type: expected 1..240 (every n SYNCs) or 254/255 "
      "(on the encoder's timer), got 245");
  c = default_acu_config();
  c.canopen.drive.fault_reset_attempts = 101;
  EXPECT_EQ(
      validate(c),
      "canopen: drive_commander.fault_reset_attempts: expected a number in [1, 100], got 101");
}

// The generated example reads back to the defaults exactly, not within a tolerance.
TEST(ConfigDocs, GeneratedExampleReadsBackExactly) {
  const AcuConfig c = parse_acu_config_string(control_example_yaml(), "example.yaml");
  const ControlConfig d = default_acu_config().control;
  EXPECT_EQ(c.control.gains.rest_deadzone_rad, d.gains.rest_deadzone_rad);
  EXPECT_EQ(c.control.beta_latency_ns, d.beta_latency_ns);
  EXPECT_EQ(c.control.workspace.min_forward_rcond, d.workspace.min_forward_rcond);
  EXPECT_EQ(c.control.stow_mount.el_rad, d.stow_mount.el_rad);
}

TEST(ConfigDocs, AStaleRowIsReplacedAndMissingMarkersAreErrors) {
  const std::string stale =
      "intro\n" + markdown_begin("control") + "\n| old |\n" + markdown_end("control") + "\nafter\n";
  const auto regenerate = [](const std::string& text) {
    return replace_between(text, markdown_begin("control"), markdown_end("control"),
                           control_docs_table());
  };
  const std::string fresh = regenerate(stale);
  EXPECT_NE(fresh, stale);
  EXPECT_THAT(fresh, HasSubstr("intro\n" + markdown_begin("control") + "\n| key |"));
  EXPECT_THAT(fresh, HasSubstr(markdown_end("control") + "\nafter\n"));
  EXPECT_EQ(regenerate(fresh), fresh);
  EXPECT_THROW(generated_docs("no markers\n"), std::runtime_error);
}

}  // namespace
}  // namespace zenith::ctl
