#include "bench/app/process_configs.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

#include "bench/cases/plant_beacon.hpp"
#include "bench/oracle/trajectory_table.hpp"
#include "bench/run/child_process.hpp"
#include "plant/core/plant_setup.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

// plant.beacon.from: trajectory becomes the beacon's track: the case's target, sampled
// (the loader has checked the option: bench/cases/plant_beacon.hpp).
void beacon_along_trajectory(const TestCase& c, YAML::Node& root) {
  YAML::Node beacon = root["beacon"];
  beacon.remove("from");
  std::vector<TablePoint> rows = expand_trajectory(c, kBeaconTrackStepS);
  // A fixed direction is one row; the track wants two.
  if (rows.size() == 1)
    rows.push_back({std::max(c.duration_s, rows[0].t_s + 1.0), rows[0].az_deg, rows[0].el_deg});
  YAML::Node track(YAML::NodeType::Sequence);
  for (const TablePoint& p : rows) {
    YAML::Node row(YAML::NodeType::Sequence);
    row.SetStyle(YAML::EmitterStyle::Flow);
    row.push_back(p.t_s);
    row.push_back(p.az_deg);
    row.push_back(p.el_deg);
    track.push_back(row);
  }
  beacon["track"] = track;
}

std::string emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

std::string plant_config_yaml(const TestCase& c) {
  YAML::Node root =
      c.plant.node.IsMap() ? YAML::Clone(c.plant.node) : YAML::Node(YAML::NodeType::Map);
  // The case's `plant.seed` is the plant's physics.seed.
  if (root["seed"]) {
    root["physics"]["seed"] = root["seed"];
    root.remove("seed");
  }
  // The bench applies bus and controller faults itself.
  YAML::Node faults(YAML::NodeType::Sequence);
  for (const Fault& f : c.faults) {
    if (f.site == FaultSite::kPlant) faults.push_back(YAML::Clone(f.node.node));
  }
  if (faults.size() > 0) root["faults"] = faults;
  if (c.beacon_from_trajectory) beacon_along_trajectory(c, root);
  return emit(root);
}

std::string controller_config_yaml(const TestCase& c) {
  if (!c.tracking) {
    if (!c.controller_config.node.IsMap()) return {};
    return emit(c.controller_config.node);
  }
  // A case that commands a tracking mode tells the controller to expect the plant's receiver,
  // unless its own configuration says otherwise.
  YAML::Node root = c.controller_config.node.IsMap() ? YAML::Clone(c.controller_config.node)
                                                     : YAML::Node(YAML::NodeType::Map);
  YAML::Node canopen = root["canopen"];
  if (canopen && !canopen.IsMap()) return emit(root);  // the controller names the error
  if (!canopen) canopen = YAML::Node(YAML::NodeType::Map);
  YAML::Node receiver = canopen["receiver"];
  if (receiver && !receiver.IsMap()) return emit(root);
  if (!receiver) receiver = YAML::Node(YAML::NodeType::Map);
  if (!receiver["expected"]) receiver["expected"] = true;
  canopen["receiver"] = receiver;
  root["canopen"] = canopen;
  return emit(root);
}

namespace {

// The processes' readers name their own source and line; the bench reports the case file, the
// section's line and the field path within the section ("case.yaml:6: plant.loads.wind...").
constexpr const char* kMarker = "@section@";

[[noreturn]] void rethrow(const std::exception& e, const std::string& where, int line,
                          const char* section) {
  std::string message = e.what();
  const std::string prefix = std::string(kMarker) + ":";
  if (message.rfind(prefix, 0) == 0) {
    const std::size_t field = message.find(": ", prefix.size());
    message = field == std::string::npos ? message.substr(prefix.size())
                                         : std::string(section) + "." + message.substr(field + 2);
  }
  throw config::ConfigError(fmt::format("{}:{}: {}", where, line, message));
}

// A temporary file that goes when the check is done.
class TempFile {
 public:
  explicit TempFile(const std::string& suffix) {
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") +
                          "/zenith-bench-config-XXXXXX" + suffix;
    const int fd = mkstemps(pattern.data(), static_cast<int>(suffix.size()));
    if (fd < 0) throw std::runtime_error("cannot create a temporary file in " + pattern);
    ::close(fd);
    path_ = pattern;
  }
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The controller under test reads its own section: `--check-config` validates and exits, 2 with
// "zenith-acu: FILE:LINE: field: message" on stderr for a bad one.
void check_controller_config(const std::string& yaml, const std::string& controller_path,
                             const std::string& where, int line) {
  const TempFile config(".yaml");
  const TempFile log(".stderr");
  std::ofstream(config.path()) << yaml;
  ChildProcess acu(controller_path,
                   {"--check-config", "--quiet", "--bus", "sim:/nonexistent", "--config",
                    config.path().string()},
                   log.path());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!acu.exited()) {
    if (std::chrono::steady_clock::now() > deadline) {
      acu.stop();
      throw config::ConfigError(
          fmt::format("{}:{}: controller.config: {} --check-config did not "
                      "answer within 10 s",
                      where, line, controller_path));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const int status = acu.wait_status();
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::string said = read_all(log.path());
  while (!said.empty() && (said.back() == '\n' || said.back() == ' ')) said.pop_back();
  if (const auto nl = said.rfind('\n'); nl != std::string::npos) said = said.substr(nl + 1);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    throw config::ConfigError(fmt::format("{}:{}: controller.config: cannot run {} to check it",
                                          where, line, controller_path));
  }
  // "zenith-acu: /tmp/...yaml:2: control.alignment.heading_deg: expected ..." becomes
  // "case.yaml:LINE: controller.config.control.alignment.heading_deg: expected ...".
  const std::string file_prefix = config.path().string() + ":";
  if (const auto at = said.find(file_prefix); at != std::string::npos) {
    const std::string rest = said.substr(at + file_prefix.size());
    const auto field = rest.find(": ");
    said = field == std::string::npos ? rest : rest.substr(field + 2);
    const bool is_field = said.find(' ') > said.find(':');
    throw config::ConfigError(
        fmt::format("{}:{}: controller.config{}{}", where, line, is_field ? "." : ": ", said));
  }
  throw config::ConfigError(
      fmt::format("{}:{}: controller.config: {} --check-config: {}", where, line, controller_path,
                  said.empty() ? "exit status " + std::to_string(status) : said));
}

}  // namespace

void check_process_configs(const TestCase& c, const std::string& controller_path) {
  const std::string where = c.source.string();
  try {
    (void)plant::parse_plant_setup_string(plant_config_yaml(c), kMarker);
  } catch (const std::exception& e) {
    rethrow(e, where, c.plant.line, "plant");
  }
  const std::string acu = controller_config_yaml(c);
  if (acu.empty()) return;
  check_controller_config(acu, controller_path, where, c.controller_config.line);
}

}  // namespace zenith::bench
