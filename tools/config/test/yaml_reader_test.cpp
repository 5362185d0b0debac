// Every error class of the shared YAML reader names the source, the line and the field.
#include "tools/config/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>

using zenith::config::ConfigError;
using zenith::config::Loc;
using zenith::config::YamlReader;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

struct Doc {
  YAML::Node root;
  YamlReader reader{"case.yaml"};
  explicit Doc(const std::string& text) : root(zenith::config::load_yaml_text(text, "case.yaml")) {}
  YamlReader::Entry field(const std::string& key) {
    for (auto& e : reader.mapping(root, {1, ""}, {"a", "b", "c"})) {
      if (e.key == key) return e;
    }
    return {};
  }
};

}  // namespace

TEST(YamlReader, NumbersIntegersAndChoices) {
  Doc d("a: 1.5\nb: 0x1F\nc: typical\n");
  const auto a = d.field("a");
  EXPECT_DOUBLE_EQ(d.reader.number(a.value, a.loc), 1.5);
  const auto b = d.field("b");
  EXPECT_EQ(d.reader.integer(b.value, b.loc, 0, 100), 31);
  const auto c = d.field("c");
  EXPECT_EQ(d.reader.choice(c.value, c.loc, {"ideal", "typical"}), "typical");
}

TEST(YamlReader, ErrorsNameFileLineAndField) {
  Doc d("a: 1\nb: \"2\"\nc: worn\n");
  const auto b = d.field("b");
  EXPECT_EQ(error_of([&] { d.reader.number(b.value, b.loc); }),
            "case.yaml:2: b: expected a number, got \"2\" (a quoted string)");
  const auto c = d.field("c");
  EXPECT_EQ(error_of([&] {
              d.reader.choice(c.value, c.loc, {"ideal", "typical"});
            }),
            "case.yaml:3: c: expected one of ideal, typical, got \"worn\"");
  const auto a = d.field("a");
  EXPECT_EQ(error_of([&] { d.reader.integer(a.value, a.loc, 2, 5); }),
            "case.yaml:1: a: expected an integer in [2, 5], got \"1\"");
}

TEST(YamlReader, UnknownAndDuplicateKeys) {
  YamlReader r("x.yaml");
  const auto unknown = zenith::config::load_yaml_text("a: 1\nzz: 2\n", "x.yaml");
  EXPECT_EQ(error_of([&] {
              r.mapping(unknown, {1, "plant"}, {"a"});
            }),
            "x.yaml:2: plant.zz: unknown key (expected one of: a)");
  const auto dup = zenith::config::load_yaml_text("a: 1\na: 2\n", "x.yaml");
  EXPECT_EQ(error_of([&] {
              r.mapping(dup, {1, "plant"}, {"a"});
            }),
            "x.yaml:2: plant.a: duplicate key (first given on line 1)");
}

TEST(YamlReader, ListItemsCarryTheirIndexAndLine) {
  YamlReader r("x.yaml");
  const auto node = zenith::config::load_yaml_text("- 1\n- nan\n", "x.yaml");
  const auto items = r.list(node, {1, "faults"});
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].loc.path, "faults[1]");
  EXPECT_EQ(items[1].loc.line, 2);
  EXPECT_EQ(error_of([&] { r.number(items[1].value, items[1].loc); }),
            "x.yaml:2: faults[1]: expected a finite number, got \"nan\"");
}

TEST(YamlReader, SyntaxErrorsAndMissingFiles) {
  EXPECT_EQ(error_of([] {
              zenith::config::load_yaml_text("a: [1, 2\n", "bad.yaml");
            }).rfind("bad.yaml:", 0),
            0u);
  EXPECT_EQ(error_of([] { zenith::config::load_yaml_file("/nonexistent/p.yaml"); }),
            "/nonexistent/p.yaml: cannot open the file");
}
