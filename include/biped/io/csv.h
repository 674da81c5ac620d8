#pragma once
// Comma-separated numeric tables: a header row of column names, one row per sample,
// '#' lines and blank lines ignored. Every cell must be a finite number.
#include <string>
#include <vector>

namespace biped::io {

// A numeric table read from a file. Owns its cells column by column and remembers the
// file line of every row so later checks (e.g. time monotonicity) can name it.
class CsvTable {
 public:
  // Parses `text`; `source` names the file in error messages. Throws InputError
  // ("file:line: column 'x': ...") on a malformed header, a short or long row, a cell
  // that is not a number, NaN/Inf, or a duplicated column name; and on an empty table.
  static CsvTable parse(const std::string& text, const std::string& source);
  static CsvTable read(const std::string& path);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& names() const { return names_; }
  size_t rows() const { return line_.empty() ? 0 : columns_.empty() ? 0 : columns_[0].size(); }
  bool has(const std::string& name) const { return index(name) >= 0; }
  int index(const std::string& name) const;
  // The column named `name`; throws InputError naming the file if it is missing.
  const std::vector<double>& column(const std::string& name) const;
  int line(size_t row) const { return line_[row]; }

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::vector<int> line_;
};

// Builds a CSV file in memory: set the header, add rows, then write atomically.
class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> names);
  void addComment(const std::string& comment);  // written as "# comment" above the header
  void addRow(const std::vector<double>& values);
  std::string str() const;
  void write(const std::string& path) const;

 private:
  std::vector<std::string> names_;
  std::string comments_;
  std::string body_;
};

// Shortest text that reads back as the same double ("%.17g" trimmed).
std::string formatDouble(double v);

}  // namespace biped::io
