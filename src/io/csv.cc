// CSV tables: one pass over the text with std::from_chars on input, std::to_chars
// (shortest round trip) on output. Hours of 1 kHz logs are normal input, so neither
// direction goes through streams or allocates per cell.
#include "biped/io/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string_view>

#include "biped/io/atomic_file.h"
#include "biped/core/error.h"

namespace biped::io {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// [b, e) without leading and trailing blanks.
void trim(const char*& b, const char*& e) {
  while (b < e && isBlank(*b)) ++b;
  while (e > b && isBlank(e[-1])) --e;
}

// Writes formatDouble(v) into buf (at least 32 bytes) and returns the end.
char* formatInto(char* buf, double v) {
  if (std::isnan(v)) {
    const char* s = std::signbit(v) ? "-nan" : "nan";
    const size_t n = std::strlen(s);
    std::memcpy(buf, s, n);
    return buf + n;
  }
  if (std::isinf(v)) {
    const char* s = v < 0 ? "-inf" : "inf";
    const size_t n = std::strlen(s);
    std::memcpy(buf, s, n);
    return buf + n;
  }
  if (v == 0) {
    char* p = buf;
    if (std::signbit(v)) *p++ = '-';
    *p++ = '0';
    return p;
  }
  // The shortest round-trip digits d1.d2d3…e±X, then laid out as %.Pg would with
  // P = max(6, digits): scientific when X < -4 or X >= P, else plain decimal.
  // Subnormals carry fewer than 6 significant digits, where %.6g's rounding differs
  // from the shortest digits padded with zeros: keep the printf loop for them (rare).
  if (std::fabs(v) < 2.2250738585072014e-308) {
    // to_chars(general, P) is printf's %.Pg by definition, without its locale and
    // multi-precision slow path (a long LQR run decays into subnormals).
    for (int prec = 6; prec <= 17; ++prec) {
      char* e = std::to_chars(buf, buf + 31, v, std::chars_format::general, prec).ptr;
      double back = 0;
      std::from_chars(buf, e, back);
      if (back == v || prec == 17) return e;
    }
  }
  char sci[40];
  char* end = std::to_chars(sci, sci + sizeof sci - 1, v, std::chars_format::scientific).ptr;
  *end = '\0';
  const char* p = sci;
  const bool negative = *p == '-';
  if (negative) ++p;
  char digits[24];
  int d = 0;
  for (; p < end && *p != 'e'; ++p)
    if (*p != '.') digits[d++] = *p;
  // "e+05" -> 5, "e-123" -> -123
  int exponent = 0;
  for (const char* e = p + 2; e < end; ++e) exponent = exponent * 10 + (*e - '0');
  if (p[1] == '-') exponent = -exponent;
  const int precision = std::max(6, d);
  if (exponent < -4 || exponent >= precision) {
    const size_t n = static_cast<size_t>(end - sci);
    std::memcpy(buf, sci, n);
    return buf + n;
  }
  char* o = buf;
  if (negative) *o++ = '-';
  if (exponent >= 0) {
    for (int i = 0; i <= exponent; ++i) *o++ = i < d ? digits[i] : '0';
    if (d > exponent + 1) {
      *o++ = '.';
      for (int i = exponent + 1; i < d; ++i) *o++ = digits[i];
    }
  } else {
    *o++ = '0';
    *o++ = '.';
    for (int i = 0; i < -exponent - 1; ++i) *o++ = '0';
    for (int i = 0; i < d; ++i) *o++ = digits[i];
  }
  return o;
}

// One number cell [b, e) (already trimmed): a leading '+' is allowed as strtod allowed
// it; the value must fill the cell. Returns false if the text is not a number.
bool parseNumber(const char* b, const char* e, double& v) {
  if (b < e && *b == '+' && b + 1 < e && b[1] != '-' && b[1] != '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    // Overflow or underflow: let strtod decide (±inf, refused below, or a tiny value).
    v = std::strtod(std::string(b, e).c_str(), nullptr);
    return true;
  }
  return r.ec == std::errc() && r.ptr == e;
}

// The common row in one pass: every cell a finite number that from_chars takes whole,
// blanks around it, a comma after all but the last. Returns false (nothing stored) on
// anything else; the checked path then parses the row again and names the fault.
bool fastRow(const char* c, const char* e, size_t ncols, double* out) {
  for (size_t col = 0; col < ncols; ++col) {
    while (c < e && isBlank(*c)) ++c;
    double v = 0;
    const auto r = std::from_chars(c, e, v, std::chars_format::general);
    if (r.ec != std::errc() || r.ptr == c || !std::isfinite(v)) return false;
    c = r.ptr;
    while (c < e && isBlank(*c)) ++c;
    if (col + 1 < ncols) {
      if (c == e || *c != ',') return false;
      ++c;
    } else if (c != e) {
      return false;
    }
    out[col] = v;
  }
  return true;
}

// The header row [b, e): comma-separated column names, none empty, none twice.
// `where` names the line in errors.
std::vector<std::string> headerNames(const char* b, const char* e, const std::string& where) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const char* c = b;;) {
    const char* comma = static_cast<const char*>(std::memchr(c, ',', static_cast<size_t>(e - c)));
    const char* ce = comma ? comma : e;
    const char* cb = c;
    trim(cb, ce);
    std::string name(cb, ce);
    if (name.empty()) throw InputError(where + ": header has an empty column name");
    if (!seen.insert(name).second)
      throw InputError(where + ": column '" + name + "' appears twice in the header");
    names.push_back(std::move(name));
    if (!comma) break;
    c = comma + 1;
  }
  return names;
}

// A row fastRow refused, parsed again cell by cell into out[0..names.size()) to name
// the fault: the cell count, a cell that is not a number, a non-finite value.
void checkedRow(const char* b, const char* e, const std::vector<std::string>& names, const std::string& where,
                double* out) {
  const size_t ncols = names.size();
  const long cells = std::count(b, e, ',') + 1;
  if (cells != static_cast<long>(ncols))
    throw InputError(where + ": row has " + std::to_string(cells) + " cells, header has " +
                     std::to_string(ncols));
  const char* c = b;
  for (size_t col = 0; col < ncols; ++col) {
    const char* comma =
        col + 1 < ncols ? static_cast<const char*>(std::memchr(c, ',', static_cast<size_t>(e - c)))
                        : nullptr;
    const char* cb = c;
    const char* ce = comma ? comma : e;
    trim(cb, ce);
    double v = 0;
    if (!parseNumber(cb, ce, v))
      throw InputError(where + ": column '" + names[col] + "': expected a number, got '" +
                       std::string(cb, ce) + "'");
    if (!std::isfinite(v))
      throw InputError(where + ": column '" + names[col] + "': value is " +
                       std::string(cb, ce) + " (must be finite)");
    out[col] = v;
    if (comma) c = comma + 1;
  }
}

}  // namespace

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  CsvTable t;
  t.source_ = source;
  const char* p = text.data();
  const char* const end = p + text.size();
  if (text.size() >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
  int lineno = 0;
  bool have_header = false;
  size_t ncols = 0;
  std::vector<double> row;  // one row's values, fast path
  auto where = [&] { return source + ":" + std::to_string(lineno); };
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    ++lineno;
    const char* b = p;
    const char* e = eol;
    p = eol < end ? eol + 1 : end;
    trim(b, e);
    if (b == e || *b == '#') continue;
    if (!have_header) {
      t.names_ = headerNames(b, e, where());
      ncols = t.names_.size();
      t.columns_.assign(ncols, {});
      // Reserve for the rows still to come: one per remaining line at most, and a row
      // takes at least 2 bytes per cell.
      const size_t lines_left = std::min(static_cast<size_t>(std::count(p, end, '\n')) + 1,
                                         static_cast<size_t>(end - p) / (2 * ncols) + 1);
      for (auto& c : t.columns_) c.reserve(lines_left);
      t.line_.reserve(lines_left);
      row.assign(ncols, 0.0);
      have_header = true;
      continue;
    }
    if (fastRow(b, e, ncols, row.data())) {
      for (size_t col = 0; col < ncols; ++col) t.columns_[col].push_back(row[col]);
      t.line_.push_back(lineno);
      continue;
    }
    checkedRow(b, e, t.names_, where(), row.data());
    for (size_t col = 0; col < ncols; ++col) t.columns_[col].push_back(row[col]);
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

namespace {

// Appends one row of cells (NaN: an empty cell) and its line break to `out`.
void appendRow(std::string& out, const double* values, size_t n) {
  char buf[40 * 16];
  char* o = buf;
  for (size_t i = 0; i < n; ++i) {
    if (o - buf > static_cast<long>(sizeof buf) - 48) {
      out.append(buf, static_cast<size_t>(o - buf));
      o = buf;
    }
    if (i) *o++ = ',';
    if (!std::isnan(values[i])) o = formatInto(o, values[i]);
  }
  *o++ = '\n';
  out.append(buf, static_cast<size_t>(o - buf));
}

std::string headerLine(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i ? "," : "") + names[i];
  return out + '\n';
}

}  // namespace

void CsvWriter::addRow(const double* values, size_t n) { appendRow(body_, values, n); }

CsvFileWriter::CsvFileWriter(const std::string& path, const std::vector<std::string>& names)
    : out_(path) {
  out_.write(headerLine(names));
}

void CsvFileWriter::addRow(const double* values, size_t n) {
  appendRow(out_.buffer(), values, n);
  out_.flushIfFull();
}

void CsvWriter::reserveRows(size_t rows) {
  // 20 bytes a cell covers the shortest round-trip text of most doubles ("-0.1234567890123456,").
  body_.reserve(body_.size() + rows * (names_.size() * 20 + 1));
}

void CsvWriter::addRow(const std::vector<double>& values) { addRow(values.data(), values.size()); }

void CsvWriter::addRow(std::initializer_list<double> values) { addRow(values.begin(), values.size()); }

std::string CsvWriter::str() const {
  std::string out = headerLine(names_);
  out.reserve(out.size() + body_.size());
  out += body_;
  return out;
}

void CsvWriter::write(const std::string& path) const { writeFileAtomic(path, {headerLine(names_), body_}); }

std::string formatDouble(double v) {
  char buf[40];
  return std::string(buf, formatInto(buf, v));
}

void appendDouble(std::string& out, double v) {
  char buf[40];
  out.append(buf, formatInto(buf, v));
}

std::string csvText(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string metadataPath(const std::string& csv_path) {
  const std::string ext = ".csv";
  if (csv_path.size() > ext.size() && csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0)
    return csv_path.substr(0, csv_path.size() - ext.size()) + ".meta.json";
  return csv_path + ".meta.json";
}

}  // namespace biped::io
