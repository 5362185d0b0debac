// Error messages echo at most 120 characters of what they read, and say how long it was.
#include "bench/cases/excerpt.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/cases/case_loader.hpp"
#include "bench/cases/test/case_files.hpp"

namespace zenith::bench {
namespace {

using ::testing::HasSubstr;

TEST(Excerpt, ShortTextIsItselfLongTextItsHeadAndLength) {
  EXPECT_EQ(excerpt("abc"), "abc");
  EXPECT_EQ(excerpt(std::string(120, 'a')), std::string(120, 'a'));
  EXPECT_EQ(excerpt(std::string(121, 'a')), std::string(120, 'a') + "… (121 bytes)");
  // A cut never splits a UTF-8 character (é is two bytes).
  EXPECT_EQ(excerpt(std::string(119, 'a') + "é" + "zz"), std::string(119, 'a') + "… (123 bytes)");
  EXPECT_EQ(excerpt_of("abcdef", 1000, 4), "abcd… (1000 bytes)");
}

TEST(Excerpt, MessagesKeepTheirPathsAndLoseTheBulkOfWhatTheyEcho) {
  const std::string path = "/a/" + std::string(200, 'p') + "/case.yaml";
  const std::string value(1 << 20, 'v');
  const std::string bounded = bound_echoes(
      path + ":3: duration_s: expected a number, got \"" + value + "\" and " + value, {path});
  EXPECT_THAT(bounded, HasSubstr(path + ":3: duration_s: expected a number, got \""));
  EXPECT_THAT(bounded, HasSubstr(std::string(120, 'v') + "…\" (1048576 bytes) and " +
                                 std::string(120, 'v') + "… (1048576 bytes)"));
  EXPECT_LT(bounded.size(), path.size() + 400);
  // A long list of short words is kept up to the message's bound.
  std::string words;
  for (int i = 0; i < 100'000; ++i) words += "word ";
  EXPECT_LT(bound_echoes(words).size(), 4200u);
  EXPECT_THAT(bound_echoes(words), HasSubstr("… (500000 bytes)"));
}

TEST(Excerpt, ACaseWithAHugeValueGetsABoundedError) {
  const auto path = test::write_file(
      test::test_dir() / "case.yaml",
      "name: a-case\ndescription: x\nduration_s: " + std::string(1 << 20, '9') + "x\n");
  try {
    load_case(path);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr(path.string() + ":3: duration_s: expected a number, got \"" +
                                   std::string(120, '9') + "…\" (1048577 bytes)"));
    EXPECT_LT(message.size(), path.string().size() + 300);
  }
}

}  // namespace
}  // namespace zenith::bench
