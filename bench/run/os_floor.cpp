#include "bench/run/os_floor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace zenith::bench {

namespace fs = std::filesystem;

std::vector<std::string> cyclictest_args(const OsFloorOptions& o) {
  if (o.interval_us <= 0) {
    throw std::invalid_argument("cyclictest: interval must be > 0 µs, got " +
                                std::to_string(o.interval_us));
  }
  if (o.priority < 0 || o.priority > 99) {
    throw std::invalid_argument("cyclictest: priority must be 0..99, got " +
                                std::to_string(o.priority));
  }
  if (!(o.duration_s > 0) || !std::isfinite(o.duration_s)) {
    throw std::invalid_argument("cyclictest: duration must be > 0 s");
  }
  if (o.json_path.empty()) throw std::invalid_argument("cyclictest: no path for its --json");

  std::vector<std::string> a{"-q",  // a summary only, at the end
                             "-m",  // mlockall, as the controller does
                             "-i", std::to_string(o.interval_us),
                             "-t", "1"};  // one measurement thread
  if (!o.cpus.empty()) {
    std::string list;
    for (const int cpu : o.cpus) {
      if (cpu < 0) throw std::invalid_argument("cyclictest: bad CPU " + std::to_string(cpu));
      if (!list.empty()) list += ',';
      list += std::to_string(cpu);
    }
    // cyclictest 2.40 pins each measurement thread to a single CPU: with -t 1 the lowest-numbered
    // CPU of this list (-a 0,1 runs it on CPU 0 only; without -a it is the first CPU of its
    // inherited mask). With one CPU that is exactly the controller's; with several, the floor is
    // measured on the first while the controller's loop may move between them.
    a.insert(a.end(), {"-a", list});
  }
  if (o.priority > 0) {
    a.insert(a.end(), {"-p", std::to_string(o.priority), "--policy=fifo"});
  } else {
    // No -p at all: cyclictest turns a policy of other with a priority into SCHED_FIFO, and
    // fifo with priority 0 into a default real-time priority. (It still checks, whatever the
    // policy, that it could switch to SCHED_FIFO, so it needs CAP_SYS_NICE or RLIMIT_RTPRIO.)
    a.emplace_back("--policy=other");
  }
  // Whole seconds, rounded up (the controller runs duration_s; we must cover all of it).
  const double whole = std::max(1.0, std::ceil(o.duration_s - 1e-9));
  a.insert(a.end(), {"-D", std::to_string(static_cast<long long>(whole))});
  // A histogram of 1 µs bins up to 100 ms (ten periods); later samples count as overflows.
  // The histogram goes to the JSON; the text copy (100 000 lines) to /dev/null.
  a.insert(a.end(), {"-h", "100000", "--histfile=/dev/null", "--json=" + o.json_path.string()});
  // We measure the machine as it is, as the controller meets it: without this, cyclictest writes
  // 0 to /dev/cpu_dma_latency (keeping every CPU out of deep C-states for the whole machine while
  // it runs), which would both flatter the floor and change the conditions of the controller.
  a.emplace_back("--default-system");
  return a;
}

namespace {

[[noreturn]] void bad(const fs::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

bool is_count(const nlohmann::json& v) {
  return v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
}

// Smallest latency whose cumulative count reaches num/den of all samples; among the overflows
// (beyond the histogram), the maximum.
double quantile(const std::vector<std::pair<int, std::uint64_t>>& hist, std::uint64_t samples,
                std::uint64_t num, std::uint64_t den, double max_us) {
  std::uint64_t cum = 0;
  for (const auto& [latency, count] : hist) {
    cum += count;
    if (cum * den >= num * samples) return latency;
  }
  return max_us;
}

}  // namespace

OsFloor parse_cyclictest_json(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) bad(path, "missing file (cyclictest wrote no results)");
  std::ifstream in(path);
  if (!in) bad(path, std::string("cannot read: ") + std::strerror(errno));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    bad(path, std::string("not JSON (") + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("thread") || !j["thread"].is_object() ||
      !j["thread"].contains("0") || !j["thread"]["0"].is_object()) {
    bad(path, "no thread 0 (expected \"thread\": {\"0\": {...}})");
  }
  const nlohmann::json& t = j["thread"]["0"];
  // cyclictest -N reports nanoseconds; we never pass it, but read such a file right.
  const bool ns = j.contains("resolution_in_ns") && j["resolution_in_ns"].is_number() &&
                  j["resolution_in_ns"].get<double>() != 0;
  const double to_us = ns ? 1e-3 : 1.0;

  if (!t.contains("histogram") || !t["histogram"].is_object()) {
    bad(path, "thread 0: no histogram (cyclictest runs without -h)");
  }
  std::map<int, std::uint64_t> bins;
  std::uint64_t in_hist = 0;
  for (const auto& [key, value] : t["histogram"].items()) {
    long long latency = -1;
    const auto [end, err] = std::from_chars(key.data(), key.data() + key.size(), latency);
    if (err != std::errc() || end != key.data() + key.size() || latency < 0) {
      bad(path, "thread 0: histogram key \"" + key + "\" is not a latency");
    }
    if (!is_count(value)) bad(path, "thread 0: histogram[\"" + key + "\"] is not a count");
    const auto count = value.get<std::uint64_t>();
    bins[static_cast<int>(ns ? latency / 1000 : latency)] += count;
    in_hist += count;
  }

  auto number = [&](const char* name) -> const nlohmann::json* {
    if (!t.contains(name)) return nullptr;
    if (!t[name].is_number()) bad(path, std::string("thread 0: \"") + name + "\" is not a number");
    return &t[name];
  };
  std::uint64_t cycles = in_hist;
  if (t.contains("cycles")) {
    if (!is_count(t["cycles"])) bad(path, "thread 0: \"cycles\" is not a count");
    cycles = t["cycles"].get<std::uint64_t>();
  }
  if (in_hist == 0) {
    bad(path, "thread 0: empty histogram (" + std::to_string(cycles) + " cycles" +
                  (cycles == 0 ? ", no samples)" : " but none in the histogram)"));
  }

  OsFloor f;
  f.samples = std::max(cycles, in_hist);
  f.overflows = f.samples - in_hist;
  f.histogram_us.assign(bins.begin(), bins.end());
  const double first = f.histogram_us.front().first;
  const double last = f.histogram_us.back().first;
  // The "max" field is exact even beyond the histogram's range; the histogram bounds it below.
  const nlohmann::json* max = number("max");
  f.max_us = std::max(last, max ? max->get<double>() * to_us : last);
  const nlohmann::json* min = number("min");
  f.min_us = std::min(first, min ? min->get<double>() * to_us : first);
  if (const nlohmann::json* avg = number("avg")) {
    f.mean_us = avg->get<double>() * to_us;
  } else {
    double sum = 0;
    for (const auto& [latency, count] : f.histogram_us) sum += double(latency) * double(count);
    f.mean_us = sum / double(in_hist);  // without the overflows, which it cannot know
  }
  f.p50_us = quantile(f.histogram_us, f.samples, 1, 2, f.max_us);
  f.p99_us = quantile(f.histogram_us, f.samples, 99, 100, f.max_us);
  f.p999_us = quantile(f.histogram_us, f.samples, 999, 1000, f.max_us);
  if (t.contains("cpu") && t["cpu"].is_number_integer()) f.cpu = t["cpu"].get<int>();
  return f;
}

namespace {

bool executable(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

const char kNotFound[] = "(Debian package rt-tests; tools/setup installs it)";

fs::path find_cyclictest(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    if (executable(name)) return name;
    throw std::runtime_error("cyclictest not found at " + name + " " + kNotFound);
  }
  const char* env = std::getenv("PATH");
  std::stringstream dirs(env && *env ? env : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (executable(candidate)) return candidate;
  }
  throw std::runtime_error("cyclictest not found " + std::string(kNotFound));
}

// The first few lines of cyclictest's log that say something (not its histogram dump, not the
// warning that --default-system always prints).
std::string log_head(const fs::path& log) {
  std::ifstream in(log);
  std::string out, line;
  for (int n = 0; n < 200 && out.size() < 400 && std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#' || std::isdigit(static_cast<unsigned char>(line[0])) ||
        line.rfind("WARN: not setting cpu_dma_latency", 0) == 0) {
      continue;
    }
    out += (out.empty() ? "" : "; ") + line;
  }
  return out;
}

}  // namespace

OsFloorRun::OsFloorRun(OsFloorOptions options) : options_(std::move(options)) {
  const std::vector<std::string> args = cyclictest_args(options_);
  const fs::path exe = find_cyclictest(options_.cyclictest);
  std::error_code ec;
  fs::remove(options_.json_path, ec);  // a failed run must not leave an older run's results

  // Everything the child needs is prepared here: after fork, in a multithreaded bench, only
  // async-signal-safe calls.
  std::vector<std::string> all{exe.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : all) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string log = options_.stderr_log.empty() ? "/dev/null" : options_.stderr_log.string();
  static const char kExecFailed[] = "zenith-bench: cannot execute cyclictest\n";
  const pid_t parent = ::getpid();

  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the bench died before the signal was armed
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (null >= 0) ::dup2(null, 0);
    // Only stdio goes along (the bench's DDS and bus sockets stay with the bench).
    ::close_range(3, ~0U, 0);
    // A signal mask and ignored signals survive exec: SIGINT must reach cyclictest's handler
    // even when the bench blocks it in its threads to take it in one place.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(sig, &dfl, nullptr);
    sigset_t none;
    ::sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(argv[0], argv.data());
    [[maybe_unused]] const auto w = ::write(2, kExecFailed, sizeof kExecFailed - 1);
    ::_exit(127);
  }
}

bool OsFloorRun::exited() {
  if (pid_ <= 0) return true;
  int st = 0;
  if (::waitpid(pid_, &st, WNOHANG) == pid_) {
    pid_ = -1;
    status_ = st;
    return true;
  }
  return false;
}

bool OsFloorRun::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!exited()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void OsFloorRun::stop() {
  if (exited()) return;
  ::kill(pid_, SIGINT);  // cyclictest ends its threads and writes its results
  if (wait(std::chrono::seconds(3))) return;
  ::kill(pid_, SIGKILL);
  int st = 0;
  ::waitpid(pid_, &st, 0);
  pid_ = -1;
  status_ = st;
}

OsFloor OsFloorRun::result() {
  if (!exited()) {
    throw std::runtime_error("cyclictest (pid " + std::to_string(pid_) + ") is still running");
  }
  if (!WIFEXITED(status_) || WEXITSTATUS(status_) != 0) {
    std::string why = WIFEXITED(status_) ? "exit status " + std::to_string(WEXITSTATUS(status_))
                                         : "killed by signal " + std::to_string(WTERMSIG(status_));
    std::string msg = "cyclictest failed (" + why + ")";
    if (!options_.stderr_log.empty()) {
      const std::string head = log_head(options_.stderr_log);
      msg += head.empty() ? "; see " + options_.stderr_log.string() : ": " + head;
    }
    throw std::runtime_error(msg);
  }
  return parse_cyclictest_json(options_.json_path);
}

}  // namespace zenith::bench
