// io::CsvTable / CsvWriter / formatDouble: exact round trips, the %g-style text the
// model hash depends on, header-first output, and the error messages of bad tables.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "biped/io/csv.h"
#include "biped/core/error.h"

namespace biped::io {
namespace {

// The implementation formatDouble had before it moved to std::to_chars: the first
// "%.Ng" (N = 6..17) that reads back exactly. Kept here as the reference.
std::string formatDoubleBefore(double v) {
  char buf[32];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  return buf;
}

std::string errorOf(const std::string& text, const std::string& source = "log.csv") {
  try {
    CsvTable::parse(text, source);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

uint64_t bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(FormatDouble, SameTextAsThePrintfLoopItReplaced) {
  // Model hashes are taken over text written with formatDouble: not one byte may move.
  std::vector<double> values = {0.0,    -0.0,   1.0,     -1.0,   0.1,     0.2,    1.0 / 3,  2.5,
                                0.0001, 1e-5,   0.00012, 1e-4,   100000,  123456, 1234567,  1e6,
                                999999, 9999995, 1e15,   1e16,   1e21,    1e22,   1e-300,   5e-324,
                                1.7976931348623157e308, 8.5, 0.02, 6.25, 41.7, -0.209, 0.1046,
                                123456.7, 0.000123456789, 1e100, 2.2250738585072014e-308};
  std::mt19937_64 rng(42);
  for (int i = 0; i < 100000; ++i) {
    double v;
    const uint64_t b = rng();
    std::memcpy(&v, &b, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (int i = 0; i < 20000; ++i) {
    // Subnormals (a long balanced run decays into them), where the text is %.Pg's own.
    const uint64_t b = rng() & ((uint64_t{1} << 52) - 1) >> (i % 52);
    double v;
    std::memcpy(&v, &b, sizeof v);
    values.push_back(i % 2 ? -v : v);
  }
  std::uniform_real_distribution<double> u(-5, 5);
  std::uniform_int_distribution<int> digits(1, 9), expo(-12, 12);
  for (int i = 0; i < 100000; ++i) {
    // Short decimals like the ones models and configs are written with.
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*fe%d", digits(rng), u(rng), expo(rng));
    values.push_back(std::strtod(buf, nullptr));
  }
  for (double v : values) ASSERT_EQ(formatDouble(v), formatDoubleBefore(v)) << bits(v);
  EXPECT_EQ(formatDouble(NAN), "nan");
  EXPECT_EQ(formatDouble(INFINITY), "inf");
  EXPECT_EQ(formatDouble(-INFINITY), "-inf");
}

TEST(FormatDouble, ReadsBackBitForBit) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200000; ++i) {
    double v;
    const uint64_t b = rng();
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    ASSERT_EQ(bits(std::strtod(formatDouble(v).c_str(), nullptr)), bits(v)) << formatDouble(v);
  }
}

TEST(CsvRoundTrip, WrittenBytesReadBackExactly) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-10, 10);
  CsvWriter w({"time", "a", "b", "c"});
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < 5000; ++i) {
    double raw;
    const uint64_t b = rng();
    std::memcpy(&raw, &b, sizeof raw);
    if (!std::isfinite(raw)) raw = 0.5;
    rows.push_back({i * 0.02, u(rng), raw, i % 7 == 0 ? -0.0 : 1e-310 * i});
    w.addRow(rows.back());
  }
  const std::string text = w.str();
  const CsvTable t = CsvTable::parse(text, "rt.csv");
  ASSERT_EQ(t.rows(), rows.size());
  for (size_t c = 0; c < 4; ++c)
    for (size_t r = 0; r < rows.size(); ++r)
      ASSERT_EQ(bits(t.column(t.names()[c])[r]), bits(rows[r][c])) << "row " << r << " col " << c;
  // And writing what was read gives the same bytes again.
  CsvWriter again({"time", "a", "b", "c"});
  for (size_t r = 0; r < rows.size(); ++r)
    again.addRow({t.column("time")[r], t.column("a")[r], t.column("b")[r], t.column("c")[r]});
  EXPECT_EQ(again.str(), text);
}

TEST(CsvWriter, HeaderRowFirstNaNIsAnEmptyCell) {
  CsvWriter w({"x", "y"});
  w.addRow({1.5, NAN});
  w.addRow(std::vector<double>{NAN, 2.0});
  EXPECT_EQ(w.str(), "x,y\n1.5,\n,2\n");
}

TEST(CsvTable, CommentsBlankLinesCrLfAndByteOrderMarkAreIgnored) {
  const std::string text = "\xEF\xBB\xBF# exported\r\n\r\n time , theta1 \r\n# mid\r\n0,0.5\r\n  \r\n0.1,+0.25\r\n";
  const CsvTable t = CsvTable::parse(text, "x.csv");
  ASSERT_EQ(t.names(), (std::vector<std::string>{"time", "theta1"}));
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("theta1")[1], 0.25);
  EXPECT_EQ(t.line(0), 5);
  EXPECT_EQ(t.line(1), 7);
}

TEST(CsvTable, OnePassRowsAndCheckedRowsReadTheSame) {
  // Rows the one-pass scan takes and rows it hands to the checked path (a '+' sign, a
  // value out of double's range) give the values strtod gives.
  const std::string text = "a,b,c\n1,-2.5e-3, 7\n +1 ,\t0.1,1e-320\n1e400,2,3\n";
  const CsvTable t = CsvTable::parse(text.substr(0, text.rfind("1e400")), "x.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("a"), (std::vector<double>{1, 1}));
  EXPECT_EQ(t.column("b"), (std::vector<double>{-2.5e-3, 0.1}));
  EXPECT_EQ(t.column("c"), (std::vector<double>{7, std::strtod("1e-320", nullptr)}));
  EXPECT_EQ(errorOf("a,b,c\n1e400,2,3\n").rfind("log.csv:2: column 'a'", 0), 0u) << errorOf("a,b,c\n1e400,2,3\n");
  EXPECT_EQ(errorOf("a,b,c\n1,2\n"), "log.csv:2: row has 2 cells, header has 3");
}

TEST(CsvTable, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(errorOf(""), "log.csv: empty file (no header row)");
  EXPECT_EQ(errorOf("# only a comment\n"), "log.csv: empty file (no header row)");
  EXPECT_EQ(errorOf("a,b\n"), "log.csv: no data rows after the header");
  EXPECT_EQ(errorOf("a,,b\n1,2,3\n"), "log.csv:1: header has an empty column name");
  EXPECT_EQ(errorOf("a,b,a\n1,2,3\n"), "log.csv:1: column 'a' appears twice in the header");
  EXPECT_EQ(errorOf("a,b\n1,2\n1\n"), "log.csv:3: row has 1 cells, header has 2");
  EXPECT_EQ(errorOf("a,b\n1,2,\n"), "log.csv:2: row has 3 cells, header has 2");
  EXPECT_EQ(errorOf("a,b\n1,x\n"), "log.csv:2: column 'b': expected a number, got 'x'");
  EXPECT_EQ(errorOf("a,b\n1,\n"), "log.csv:2: column 'b': expected a number, got ''");
  EXPECT_EQ(errorOf("a,b\n1,2 3\n"), "log.csv:2: column 'b': expected a number, got '2 3'");
  EXPECT_EQ(errorOf("a,b\n1,++2\n"), "log.csv:2: column 'b': expected a number, got '++2'");
  EXPECT_EQ(errorOf("a,b\n1,0x10\n"), "log.csv:2: column 'b': expected a number, got '0x10'");
  EXPECT_EQ(errorOf("a,b\nnan,1\n"), "log.csv:2: column 'a': value is nan (must be finite)");
  EXPECT_EQ(errorOf("a,b\n1,-inf\n"), "log.csv:2: column 'b': value is -inf (must be finite)");
  EXPECT_EQ(errorOf("a,b\n1,1e999\n"), "log.csv:2: column 'b': value is 1e999 (must be finite)");
  // Underflow is a (tiny) finite number, as strtod reads it.
  EXPECT_EQ(CsvTable::parse("a\n1e-400\n", "u.csv").column("a")[0], 0.0);
}

TEST(CsvTable, MissingColumnNamesTheFile) {
  const CsvTable t = CsvTable::parse("time,theta1\n0,0\n", "run.csv");
  try {
    t.column("tau1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "run.csv: missing column 'tau1'");
  }
}

TEST(CsvText, CellsWithCommasOrQuotesAreQuoted) {
  EXPECT_EQ(csvText("plain"), "plain");
  EXPECT_EQ(csvText("omega1, omega2"), "\"omega1, omega2\"");
  EXPECT_EQ(csvText("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvText("two\nlines"), "\"two\nlines\"");
}

TEST(CsvMetadata, JsonBesideTheCsv) {
  EXPECT_EQ(metadataPath("out/run.csv"), "out/run.meta.json");
  EXPECT_EQ(metadataPath("log"), "log.meta.json");
  EXPECT_EQ(metadataPath(".csv"), ".csv.meta.json");
}

}  // namespace
}  // namespace biped::io
