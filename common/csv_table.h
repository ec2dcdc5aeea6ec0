// A numeric CSV file with a header line, read by column name.
#pragma once

#include <string>
#include <vector>

namespace grainflow {

class CsvTable {
 public:
  /// Reads `path`; throws InputError naming the file (and line) if it is missing, has no
  /// header, has rows of the wrong length or non-numeric cells ("inf"/"nan" accepted).
  static CsvTable read(const std::string& path);

  bool has(const std::string& column) const;
  /// The column named `column`; throws InputError naming the file and the column.
  const std::vector<double>& column(const std::string& column) const;
  /// The first of `names` that exists; throws InputError listing them otherwise.
  const std::vector<double>& column_any(const std::vector<std::string>& names) const;
  std::size_t rows() const { return data_.empty() ? 0 : data_[0].size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> data_;  // data_[column][row]
};

}  // namespace grainflow
