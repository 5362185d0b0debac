// Reading Zenith's YAML configuration files (plant, controller, test cases) with errors that say
// where and what:
//   <source>:<line>: <field path>: expected <what>, got <what was found>
// e.g. `plant.yaml:7: plant.faults[1].at_s: expected a number, got "abc"` (lines 1-based, list
// indices 0-based). Unknown and duplicate keys, quoted numbers and non-finite numbers are errors.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace zenith::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a value came from, for messages raised after a whole section is read.
struct Loc {
  int line = 0;  ///< 1-based, 0 = unknown
  std::string path;

  Loc child(std::string_view key, int child_line) const;
  Loc index(std::size_t i, int child_line) const;
};

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const Loc& loc, std::string_view what) const;
  [[noreturn]] void expected(const YAML::Node& node, const Loc& loc, std::string_view what) const;

  static int line_of(const YAML::Node& node, int fallback_line);
  static std::string describe(const YAML::Node& node);
  Loc at(const YAML::Node& node, const Loc& parent) const {
    return {line_of(node, parent.line), parent.path};
  }

  double number(const YAML::Node& node, const Loc& loc) const;
  /// A number in [min, max].
  double number_in(const YAML::Node& node, const Loc& loc, double min, double max) const;
  /// The same, but every refusal (not a number, not finite, out of range) names the range.
  double number_within(const YAML::Node& node, const Loc& loc, double min, double max) const;
  /// An integer written in decimal or 0x hex, in [min, max].
  std::int64_t integer(const YAML::Node& node, const Loc& loc, std::int64_t min,
                       std::int64_t max) const;
  /// An unsigned integer in [min, max] (up to 2^64 - 1, e.g. a seed).
  std::uint64_t unsigned_integer(const YAML::Node& node, const Loc& loc, std::uint64_t min,
                                 std::uint64_t max) const;
  bool boolean(const YAML::Node& node, const Loc& loc) const;
  std::string string(const YAML::Node& node, const Loc& loc) const;
  /// One of `choices`.
  std::string choice(const YAML::Node& node, const Loc& loc,
                     std::initializer_list<std::string_view> choices) const;
  std::vector<double> numbers(const YAML::Node& node, const Loc& loc, std::size_t count) const;

  struct Entry {
    std::string key;
    YAML::Node value;
    Loc loc;           ///< of the value (the key's line when the value is null)
    int key_line = 0;  ///< of the key (mappings only)
  };

  /// Entries of a mapping, rejecting unknown, duplicate and non-scalar keys. Null = empty.
  std::vector<Entry> mapping(const YAML::Node& node, const Loc& loc,
                             const std::vector<std::string_view>& allowed) const;
  /// Items of a list with their locations. Null = empty.
  std::vector<Entry> list(const YAML::Node& node, const Loc& loc) const;

  const std::string& source() const { return source_; }

 private:
  /// The value of a plain (unquoted) scalar number, or nothing.
  static std::optional<double> parse_number(const YAML::Node& node);
  /// Sign and magnitude of a plain scalar integer (decimal or 0x hex), or nothing.
  struct SignedMagnitude {
    bool negative = false;
    std::uint64_t magnitude = 0;
  };
  static std::optional<SignedMagnitude> parse_integer(const YAML::Node& node);

  std::string source_;
};

/// Parses a YAML file; a syntax error names the file and line. Throws ConfigError.
YAML::Node load_yaml_file(const std::filesystem::path& path);
/// Parses YAML text; messages name `source_name`. Throws ConfigError.
YAML::Node load_yaml_text(const std::string& text, const std::string& source_name);

}  // namespace zenith::config
