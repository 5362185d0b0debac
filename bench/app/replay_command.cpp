#include "bench/app/replay_command.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "bench/app/process_configs.hpp"
#include "bench/app/report_tool.hpp"
#include "bench/cases/case_loader.hpp"
#include "bench/cases/input_file.hpp"
#include "bench/replay/compare.hpp"
#include "bench/replay/cycles.hpp"
#include "bench/replay/replay_session.hpp"
#include "bench/run/atomic_file.hpp"
#include "bench/run/case_commands.hpp"
#include "can_frames/log/log_writer.hpp"

namespace zenith::bench {

namespace {

// What the replay reads before it starts: the log (its interfaces renamed, one kept), the
// comparison's tolerances, and the case that made the log when it is known.
struct ReplayInputs {
  replay::RecordedLog log;
  replay::Tolerances tolerances;
  std::optional<TestCase> test_case;
};

can::InterfaceMap interface_map(const std::vector<std::string>& specs) {
  can::InterfaceMap map;
  for (const auto& spec : specs) {
    std::string why;
    if (!map.add_spec(spec, &why))
      throw std::invalid_argument("--map-interface " + spec + ": " + why);
  }
  return map;
}

// The case that made the log: given, or named by the bench's run folder beside the log.
std::optional<std::string> case_file_of(const ReplayCommandOptions& o) {
  std::optional<std::string> case_file = o.case_file;
  const auto beside = std::filesystem::path(o.log).parent_path() / "case_file";
  if (!case_file && std::filesystem::exists(beside)) {
    // Refused unless a regular file (a FIFO there would hang the replay), and short.
    const std::string text = read_input_file(beside, "the case that made the log", 4096);
    const std::string line = text.substr(0, text.find('\n'));
    if (!line.empty()) case_file = line;
  }
  return case_file;
}

/// Throws what makes an input unreadable or invalid.
void read_inputs(const ReplayCommandOptions& o, ReplayInputs& in) {
  in.log = replay::load_log(o.log, interface_map(o.interface_maps));
  if (!o.interface.empty()) replay::keep_interface(in.log, o.interface);
  for (const auto& t : o.tolerances) in.tolerances = replay::parse_tolerance(t, in.tolerances);
  if (const std::optional<std::string> case_file = case_file_of(o)) {
    in.test_case = load_case(*case_file);
    check_process_configs(*in.test_case, o.controller_path);
  }
}

void print_log_summary(const std::string& path, const replay::RecordedLog& log) {
  std::fprintf(stderr,
               "zenith-bench replay: %s: %zu frames (%zu plant, %zu controller, %zu unknown), %zu "
               "malformed lines\n",
               path.c_str(), log.frames.size(), log.plant_frames, log.controller_frames,
               log.unknown_frames, log.malformed_lines);
  for (const auto& e : log.errors) {
    std::fprintf(stderr, "zenith-bench replay: %s:%zu: %s\n", path.c_str(), e.line_number,
                 e.message.c_str());
  }
  for (const auto& [id, n] : log.unknown_ids) {
    std::fprintf(stderr,
                 "zenith-bench replay: unknown identifier 0x%03X: %zu frames kept, not replayed\n",
                 id, n);
  }
}

/// The replay's processes' options: the case's commands, mode and controller config (written to
/// the results folder), unless the command line says otherwise. Throws WriteError.
replay::ReplayOptions replay_options(const ReplayCommandOptions& o,
                                     const std::optional<TestCase>& test_case,
                                     const std::string& out_dir) {
  replay::ReplayOptions ro;
  ro.controller_path = o.controller_path;
  ro.canbus_path = o.canbus_path;
  ro.out_dir = out_dir;
  if (test_case) {
    ro.commands = commands_for(*test_case);
    ro.mode = test_case->controller_mode == ControllerMode::kJoint ? "joint" : "workspace";
    const std::string acu_yaml = controller_config_yaml(*test_case);
    if (!acu_yaml.empty()) {
      create_out_dir(out_dir);
      write_file_atomically(std::filesystem::path(out_dir) / "acu.yaml", acu_yaml);
      ro.controller_config = std::filesystem::path(out_dir) / "acu.yaml";
    }
    std::fprintf(stderr, "zenith-bench replay: commands of %s (%zu)\n", test_case->source.c_str(),
                 ro.commands.size());
  } else {
    std::fprintf(stderr,
                 "zenith-bench replay: no case given (--case) or beside the log: the controller "
                 "gets no commands\n");
  }
  if (o.controller_config) ro.controller_config = *o.controller_config;
  ro.answer_sdo = o.answer_sdo;
  if (o.mode) ro.mode = *o.mode;
  return ro;
}

/// replay.log (what the replayed controller sent) and summary.json. Throws WriteError.
void write_results(const std::string& out_dir, const std::string& log_path,
                   const replay::RecordedLog& log, const replay::ReplayRun& run,
                   const replay::Comparison& cmp) {
  AtomicFile file(std::filesystem::path(out_dir) / "replay.log");
  {
    can::LogWriter out(file.file());
    for (const auto& f : run.controller_frames) out.write(f.t_ns, "zenith0", f.frame);
  }
  file.commit();
  write_file_atomically(
      std::filesystem::path(out_dir) / "summary.json",
      fmt::format("{{\"replay\": {{\"log\": \"{}\", \"frames\": {}, \"plant_frames_sent\": {}, "
                  "\"sdo_answered\": {}, \"sdo_unanswered\": {}, \"malformed_lines\": {}, "
                  "\"comparison\": {}}}}}\n",
                  log_path, log.frames.size(), run.plant_frames_sent, run.sdo_answered,
                  run.sdo_unanswered, log.malformed_lines, replay::to_json(cmp)));
}

int print_error(const char* what) {
  std::fprintf(stderr, "zenith-bench replay: %s\n", what);
  return 2;
}

}  // namespace

int replay_command(const ReplayCommandOptions& o) {
  ReplayInputs in;
  // A candump log stamps frames to the microsecond: replayed frames end up to 0.5 µs off their
  // original times, and a controller that extrapolates its samples to the SYNC may round a
  // target 1 pu the other way now and then. That much is the log's resolution, not a change.
  in.tolerances.target_pu = 1;
  try {
    read_inputs(o, in);
  } catch (const std::exception& e) {
    return print_error(e.what());
  }
  print_log_summary(o.log, in.log);
  std::string out_dir = o.out_dir;
  if (out_dir.empty()) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    out_dir = fmt::format("out/replay-{:%Y%m%d-%H%M%S}", fmt::localtime(now));
  }
  replay::ReplayOptions ro;
  try {
    ro = replay_options(o, in.test_case, out_dir);
  } catch (const WriteError& e) {
    return print_error(e.what());
  }
  replay::ReplayRun run;
  try {
    create_out_dir(out_dir);
    run = replay::run_replay(in.log, ro);
  } catch (const std::exception& e) {
    return print_error(e.what());
  }
  const auto recorded = replay::controller_cycles(in.log.frames, can::kDefaultNodeMap);
  const auto replayed = replay::controller_cycles(run.controller_frames, can::kDefaultNodeMap);
  const replay::Comparison cmp = replay::compare(recorded.cycles, replayed.cycles, in.tolerances);
  try {
    write_results(out_dir, o.log, in.log, run, cmp);
  } catch (const WriteError& e) {
    std::fprintf(stderr, "zenith-bench replay: %s: the replay's results are not on disk\n",
                 e.what());
    return 2;
  }
  std::printf("zenith-bench replay: %s\n", replay::describe(cmp).c_str());
  std::printf(
      "zenith-bench replay: %zu plant frames sent, %zu SDO requests answered (%zu "
      "unanswered); %s/summary.json, %s/replay.log\n",
      run.plant_frames_sent, run.sdo_answered, run.sdo_unanswered, out_dir.c_str(),
      out_dir.c_str());
  if (!o.no_report) make_report(out_dir);
  return cmp.agree ? 0 : 1;
}

}  // namespace zenith::bench
