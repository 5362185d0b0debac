// Writing case files for the tests into a private folder under ::testing::TempDir().
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bench/cases/case_loader.hpp"
#include "tools/config/yaml_reader.hpp"
#include "tools/testing/test_dir.hpp"

namespace zenith::bench::test {

/// A fresh folder named after the running test.
inline std::filesystem::path test_dir() {
  return zenith::testing::fresh_test_dir("zenith_bench_cases");
}

inline std::filesystem::path write_file(const std::filesystem::path& path,
                                        const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

/// The error loading the case gives, or "no error".
inline std::string load_error(const std::filesystem::path& path) {
  try {
    load_case(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace zenith::bench::test
