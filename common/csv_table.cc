#include "common/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "common/parameters.h"

namespace grainflow {

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read " + path);
  CsvTable t;
  t.path_ = path;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty() && trim(line)[0] != '#') break;
  }
  if (trim(line).empty()) throw InputError(path + ": empty file (a header line is expected)");
  t.columns_ = split_list(line);
  for (const auto& c : t.columns_)
    if (c.empty()) throw InputError(path + ": empty column name in the header");
  t.data_.assign(t.columns_.size(), {});
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto cells = split_list(s);
    if (cells.size() < t.columns_.size())
      throw InputError(path + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) + " values, the header has " +
                       std::to_string(t.columns_.size()) + " columns");
    for (std::size_t j = 0; j < t.columns_.size(); ++j) {
      const std::string& c = cells[j];
      double v;
      if (c == "nan" || c == "NaN" || c == "-nan")
        v = std::numeric_limits<double>::quiet_NaN();
      else
        v = parse_real(c, path + ":" + std::to_string(line_no) + " column " + t.columns_[j]);
      t.data_[j].push_back(v);
    }
  }
  return t;
}

bool CsvTable::has(const std::string& column) const {
  for (const auto& c : columns_)
    if (c == column) return true;
  return false;
}

const std::vector<double>& CsvTable::column(const std::string& column) const {
  for (std::size_t j = 0; j < columns_.size(); ++j)
    if (columns_[j] == column) return data_[j];
  throw InputError(path_ + ": missing column '" + column + "'");
}

const std::vector<double>& CsvTable::column_any(const std::vector<std::string>& names) const {
  for (const auto& n : names)
    if (has(n)) return column(n);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "'" : " or '") + n + "'";
  throw InputError(path_ + ": missing column " + list);
}

}  // namespace grainflow
