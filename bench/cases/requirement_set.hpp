// The requirements the catalogue's criteria trace to (docs/requirements.md): read from the
// Markdown tables of that file, where each row is | ID | requirement | bound | rationale |.
// The same file is the reference for readers and the list the validator checks `req:` against.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace zenith::bench {

struct Requirement {
  std::string id;         ///< e.g. PNT-2
  std::string statement;  ///< the requirement column
  std::string bound;      ///< the bound column
  int line = 0;           ///< in the file
};

class RequirementSet {
 public:
  RequirementSet() = default;
  explicit RequirementSet(std::vector<Requirement> requirements, std::string source)
      : requirements_(std::move(requirements)), source_(std::move(source)) {}

  const std::vector<Requirement>& all() const noexcept { return requirements_; }
  const Requirement* find(std::string_view id) const noexcept;
  const std::string& source() const noexcept { return source_; }
  bool empty() const noexcept { return requirements_.empty(); }

 private:
  std::vector<Requirement> requirements_;
  std::string source_;
};

/// Thrown with "FILE:LINE: what" for a malformed row or a repeated ID.
class RequirementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Whether `text` has the form of a requirement ID: two to four capitals, a dash, digits.
bool is_requirement_id(std::string_view text) noexcept;

/// Parses Markdown text (`source` names it in errors). Rows whose first cell is an ID are
/// requirements; every other line is prose.
RequirementSet parse_requirements(std::string_view markdown, const std::string& source);

/// Reads and parses a file; RequirementError when it cannot be read.
RequirementSet load_requirements(const std::filesystem::path& path);

}  // namespace zenith::bench
