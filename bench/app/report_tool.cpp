#include "bench/app/report_tool.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <vector>

extern char** environ;

namespace zenith::bench {

void make_report(const std::string& out_dir) {
  std::string script = ZENITH_REPORT_TOOL;
  std::string dir = out_dir;
  std::vector<char*> argv{script.data(), dir.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, script.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "zenith-bench: cannot run %s: no HTML report\n", script.c_str());
    return;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    std::fprintf(stderr, "zenith-bench: report %s/report.html\n", out_dir.c_str());
  } else {
    std::fprintf(stderr, "zenith-bench: the HTML report failed (see above); results are in %s\n",
                 out_dir.c_str());
  }
}

}  // namespace zenith::bench
