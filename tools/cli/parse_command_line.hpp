// Every Zenith program reads its command line the same way: --help prints the help and exits
// 0; a bad command line says "PROGRAM: what is wrong" on stderr and exits 2 (bad input).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>

namespace zenith::cli {

/// Parses argv into `app`. Empty when the program goes on, else the status to exit with.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace zenith::cli
