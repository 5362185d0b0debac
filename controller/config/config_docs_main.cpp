// zenith-acu-config-docs DOCS.md EXAMPLE.yaml: rewrites the generated parts of the docs page and
// the example file from the parameter tables (config_docs.hpp); --check only says whether they
// differ (exit 1).
#include <fmt/format.h>

#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include "controller/config/config_docs.hpp"

namespace {

std::string read_file(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Returns whether the file was already as the tables give it.
bool update(const char* path, std::string (*generate)(std::string_view), bool check) {
  const std::string before = read_file(path);
  const std::string after = generate(before);
  if (after == before) return true;
  if (check) {
    fmt::print(stderr, "{}: differs from the parameter tables\n", path);
    return false;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << after;
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path));
  fmt::print("{}: rewritten\n", path);
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const bool check = argc == 4 && std::strcmp(argv[1], "--check") == 0;
  if (argc != 3 && !check) {
    fmt::print(stderr, "usage: zenith-acu-config-docs [--check] DOCS.md EXAMPLE.yaml\n");
    return 2;
  }
  try {
    const int first = check ? 2 : 1;
    const bool docs_same = update(argv[first], zenith::ctl::generated_docs, check);
    const bool example_same = update(argv[first + 1], zenith::ctl::generated_example, check);
    return check && !(docs_same && example_same) ? 1 : 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "zenith-acu-config-docs: {}\n", e.what());
    return 2;
  }
}
