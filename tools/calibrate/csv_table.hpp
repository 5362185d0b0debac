// A numeric CSV file with a header row, as the bench writes telemetry.csv and truth.csv: columns
// by name, every cell a number or empty (NaN: not known). Errors name the file, the line and the
// column.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace zenith::calibrate {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CsvTable {
 public:
  /// Reads the whole file. Throws CsvError: a missing file, no header, a row whose cell count
  /// differs from the header's, a cell that is neither a number nor empty.
  static CsvTable read(const std::filesystem::path& path);
  static CsvTable parse(const std::string& text, const std::string& source_name);

  /// The index of a column; throws CsvError naming the file and the column when it is absent.
  std::size_t column(std::string_view name) const;
  std::size_t rows() const noexcept {
    return cells_.size() / std::max<std::size_t>(1, names_.size());
  }
  double at(std::size_t row, std::size_t col) const noexcept {
    return cells_[row * names_.size() + col];
  }
  const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<double> cells_;
};

}  // namespace zenith::calibrate
