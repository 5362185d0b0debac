// A fresh folder for the running GoogleTest test: TempDir/AREA/Suite.Name, emptied first, so
// that a test sees only what it writes and a rerun starts clean.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace zenith::testing {

inline std::filesystem::path fresh_test_dir(std::string_view area) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    std::string(area) /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace zenith::testing
