// zenith-bench (or any command) run by a test through the shell: its exit status and what it
// printed, and a file's text, for the process-level tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace zenith::bench::test {

/// Runs a shell command; its output (stdout and stderr, with 2>&1 in it) goes to `output`.
/// Returns the wait status (WIFEXITED, WEXITSTATUS), or -1.
inline int run_command(const std::string& command, std::string& output) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) {
    output.append(buffer, n);
  }
  return pclose(pipe);
}

inline std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace zenith::bench::test
