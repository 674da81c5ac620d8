#include "biped/io/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/error.h"

namespace biped::io {
namespace {

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  CsvTable t;
  t.source_ = source;
  std::istringstream in(text);
  std::string raw;
  int lineno = 0;
  bool have_header = false;
  while (std::getline(in, raw)) {
    ++lineno;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    auto cells = splitCommas(line);
    const std::string where = source + ":" + std::to_string(lineno);
    if (!have_header) {
      std::set<std::string> seen;
      for (auto& name : cells) {
        if (name.empty()) throw InputError(where + ": header has an empty column name");
        if (!seen.insert(name).second)
          throw InputError(where + ": column '" + name + "' appears twice in the header");
      }
      t.names_ = cells;
      t.columns_.assign(cells.size(), {});
      have_header = true;
      continue;
    }
    if (cells.size() != t.names_.size())
      throw InputError(where + ": row has " + std::to_string(cells.size()) +
                       " cells, header has " + std::to_string(t.names_.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      char* end = nullptr;
      double v = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size())
        throw InputError(where + ": column '" + t.names_[c] + "': expected a number, got '" +
                         cell + "'");
      if (!std::isfinite(v))
        throw InputError(where + ": column '" + t.names_[c] + "': value is " + cell +
                         " (must be finite)");
      t.columns_[c].push_back(v);
    }
    t.line_.push_back(lineno);
  }
  if (!have_header) throw InputError(source + ": empty file (no header row)");
  if (t.line_.empty()) throw InputError(source + ": no data rows after the header");
  return t;
}

CsvTable CsvTable::read(const std::string& path) { return parse(readFile(path), path); }

int CsvTable::index(const std::string& name) const {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  int i = index(name);
  if (i < 0) throw InputError(source_ + ": missing column '" + name + "'");
  return columns_[static_cast<size_t>(i)];
}

CsvWriter::CsvWriter(std::vector<std::string> names) : names_(std::move(names)) {}

void CsvWriter::addComment(const std::string& comment) { comments_ += "# " + comment + "\n"; }

void CsvWriter::addRow(const std::vector<double>& values) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) body_ += ',';
    body_ += formatDouble(values[i]);
  }
  body_ += '\n';
}

std::string CsvWriter::str() const {
  std::string header;
  for (size_t i = 0; i < names_.size(); ++i) header += (i ? "," : "") + names_[i];
  return comments_ + header + "\n" + body_;
}

void CsvWriter::write(const std::string& path) const { writeFileAtomic(path, str()); }

std::string formatDouble(double v) {
  char buf[32];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  return buf;
}

}  // namespace biped::io
