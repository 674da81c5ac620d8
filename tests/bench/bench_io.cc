// CSV and JSON at the sizes users meet: a log of 1 M rows (an hour and a half at
// 200 Hz, 8 columns) read and written, beside the implementation the project had
// before (istringstream + strtod reading, a printf loop per cell writing), kept here
// verbatim in spirit so the ratio is measured in one run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/io/json.h"

namespace {

using namespace biped;

constexpr size_t kRows = 1000000;

// A log as `biped simulate` / `record` write it: a header, then time and seven
// columns of typical magnitudes with full-precision values.
const std::string& bigLog() {
  static const std::string text = [] {
    io::CsvWriter w({"time", "theta1", "theta2", "omega1", "omega2", "tau1", "tau2", "trunk_mass"});
    w.reserveRows(kRows);
    double x = 0.05;
    for (size_t i = 0; i < kRows; ++i) {
      const double t = i * 0.005;
      x = 0.05 * std::sin(1.3 * t) + 1e-4 * std::cos(97.0 * t);
      w.addRow({t, x, -0.9 * x, 1.3 * 0.05 * std::cos(1.3 * t), -1.1 * x, 2.0 * std::sin(0.7 * t), 0.0,
                6.25 + 2.25 * std::sin(0.01 * t)});
    }
    return w.str();
  }();
  return text;
}

// ----- the implementation before this change (src/io/csv.cc at the baseline commit) -----
namespace legacy {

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

// Rows parsed (the columns are built as before; errors are not the point here).
size_t parse(const std::string& text) {
  std::istringstream in(text);
  std::string raw;
  bool have_header = false;
  std::vector<std::vector<double>> columns;
  while (std::getline(in, raw)) {
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    auto cells = splitCommas(line);
    if (!have_header) {
      columns.assign(cells.size(), {});
      have_header = true;
      continue;
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      double v = std::strtod(cells[c].c_str(), &end);
      if (!std::isfinite(v)) throw InputError("non-finite");
      columns[c].push_back(v);
    }
  }
  return columns.empty() ? 0 : columns[0].size();
}

std::string formatDouble(double v) {
  char buf[32];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  return buf;
}

}  // namespace legacy

void BM_CsvRead1M(benchmark::State& st) {
  const std::string& text = bigLog();
  size_t rows = 0;
  for (auto _ : st) {
    const io::CsvTable t = io::CsvTable::parse(text, "big.csv");
    rows = t.rows();
    benchmark::DoNotOptimize(t.column("theta1").data());
  }
  st.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate);
  st.counters["MB"] = text.size() / 1e6;
}
BENCHMARK(BM_CsvRead1M)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_CsvRead1M_Before(benchmark::State& st) {
  const std::string& text = bigLog();
  size_t rows = 0;
  for (auto _ : st) benchmark::DoNotOptimize(rows = legacy::parse(text));
  st.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CsvRead1M_Before)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// Writing the same table: cells formatted and joined (no file: the disk is not measured).
void BM_CsvWrite1M(benchmark::State& st) {
  const io::CsvTable t = io::CsvTable::parse(bigLog(), "big.csv");
  std::vector<const std::vector<double>*> cols;
  for (const auto& n : t.names()) cols.push_back(&t.column(n));
  for (auto _ : st) {
    io::CsvWriter w(t.names());
    w.reserveRows(kRows);
    double row[8];
    for (size_t r = 0; r < kRows; ++r) {
      for (size_t c = 0; c < 8; ++c) row[c] = (*cols[c])[r];
      w.addRow(row, 8);
    }
    benchmark::DoNotOptimize(w.str().size());
  }
  st.counters["rows_per_s"] = benchmark::Counter(kRows, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CsvWrite1M)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_CsvWrite1M_Before(benchmark::State& st) {
  const io::CsvTable t = io::CsvTable::parse(bigLog(), "big.csv");
  std::vector<const std::vector<double>*> cols;
  for (const auto& n : t.names()) cols.push_back(&t.column(n));
  for (auto _ : st) {
    std::string body;
    for (size_t r = 0; r < kRows; ++r) {
      for (size_t c = 0; c < 8; ++c) {
        if (c) body += ',';
        body += legacy::formatDouble((*cols[c])[r]);
      }
      body += '\n';
    }
    benchmark::DoNotOptimize(body.size());
  }
  st.counters["rows_per_s"] = benchmark::Counter(kRows, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CsvWrite1M_Before)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// A sweep cell's worth of JSON (an evaluation with 200 episode outcomes), written and read.
io::Json cellJson() {
  io::Json j = io::Json::object();
  j.set("config", "a0.4-g0.8");
  j.set("seed", 3);
  io::Json per = io::Json::array();
  for (int i = 0; i < 200; ++i) {
    io::Json e = io::Json::object();
    e.set("steps", 500);
    e.set("success", i % 7 != 0);
    e.set("amplitude_theta1", 0.0198 + 1e-5 * std::sin(i));
    e.set("x0", io::Json::arrayOf(std::vector<double>{0.01 * std::sin(i), -0.02 * std::cos(i), 0.03, -0.04}));
    per.push(e);
  }
  j.set("episodes", per);
  return j;
}

void BM_JsonDump(benchmark::State& st) {
  const io::Json j = cellJson();
  size_t bytes = 0;
  for (auto _ : st) benchmark::DoNotOptimize(bytes = j.dump().size());
  st.counters["MB_per_s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_JsonDump)->Unit(benchmark::kMicrosecond);

void BM_JsonParse(benchmark::State& st) {
  const std::string text = cellJson().dump();
  for (auto _ : st) benchmark::DoNotOptimize(io::Json::parse(text, "cell.json").size());
  st.counters["MB_per_s"] = benchmark::Counter(text.size() / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_JsonParse)->Unit(benchmark::kMicrosecond);

}  // namespace
