#pragma once
// Comma-separated numeric tables: a header row of column names, one row per sample,
// '#' lines and blank lines ignored on input. Every cell read must be a finite number.
// Written files start with their header row (no comment lines, so any CSV reader takes
// them as they are); a missing value (NaN) is written as an empty cell.
#include <initializer_list>
#include <string>
#include <vector>

#include "biped/io/atomic_file.h"

namespace biped::io {

// A numeric table read from a file. Owns its cells column by column and remembers the
// file line of every row so later checks (e.g. time monotonicity) can name it.
class CsvTable {
 public:
  // Parses `text`; `source` names the file in error messages. Throws InputError
  // ("file:line: column 'x': ...") on a malformed header, a short or long row, a cell
  // that is not a number, NaN/Inf, or a duplicated column name; and on an empty table.
  // A UTF-8 byte-order mark before the header is skipped.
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
// Cells are formatted as formatDouble() does; NaN becomes an empty cell.
class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> names);
  // Room for `rows` rows up front (a hint: no copying as the text grows).
  void reserveRows(size_t rows);
  void addRow(const std::vector<double>& values);
  void addRow(std::initializer_list<double> values);  // no allocation per row
  void addRow(const double* values, size_t n);
  std::string str() const;
  void write(const std::string& path) const;

 private:
  std::vector<std::string> names_;
  std::string body_;
};

// The same rows written to `path` as they come, in blocks (AtomicFileWriter): a
// table of hours of samples is never held in memory as text. commit() makes the file
// appear whole; without it (an exception on the way) nothing is left behind.
class CsvFileWriter {
 public:
  CsvFileWriter(const std::string& path, const std::vector<std::string>& names);
  void addRow(std::initializer_list<double> values) { addRow(values.begin(), values.size()); }
  void addRow(const double* values, size_t n);
  void commit() { out_.commit(); }

 private:
  AtomicFileWriter out_;
};

// Shortest text that reads back as the same double, in printf's %g style with at
// least 6 significant digits (what "%.Ng" gives for the smallest N >= 6 that reads
// back exactly). Model hashes are taken over text written with it, so its output
// must never change. "nan", "inf", "-inf" for non-finite values.
std::string formatDouble(double v);

// Appends formatDouble(v) to `out` without a temporary string.
void appendDouble(std::string& out, double v);

// A text cell of a CSV row (RFC 4180): as it is, or in double quotes (quotes doubled)
// when it holds a comma, a quote or a line break, so "omega1, omega2" stays one cell.
std::string csvText(const std::string& cell);

// Where the metadata of a CSV the project writes goes (a JSON file beside it):
// "dir/run.csv" -> "dir/run.meta.json"; other names get ".meta.json" appended.
std::string metadataPath(const std::string& csv_path);

}  // namespace biped::io
