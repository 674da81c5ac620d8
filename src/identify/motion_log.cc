#include "biped/identify/motion_log.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"

namespace biped::identify {
namespace {

enum class Kind { kTime, kAngle, kRate, kTorque, kMass };

// Units a channel of each kind accepts, with their factor to SI.
const std::vector<std::pair<std::string, double>>& unitsOf(Kind k) {
  static const std::vector<std::pair<std::string, double>> time = {
      {"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}};
  static const std::vector<std::pair<std::string, double>> angle = {{"rad", 1.0},
                                                                    {"deg", M_PI / 180.0}};
  static const std::vector<std::pair<std::string, double>> rate = {
      {"rad/s", 1.0}, {"deg/s", M_PI / 180.0}, {"rpm", 2.0 * M_PI / 60.0}};
  static const std::vector<std::pair<std::string, double>> torque = {
      {"N m", 1.0}, {"Nm", 1.0}, {"mN m", 1e-3}, {"mNm", 1e-3}};
  static const std::vector<std::pair<std::string, double>> mass = {{"kg", 1.0}, {"g", 1e-3}};
  switch (k) {
    case Kind::kTime: return time;
    case Kind::kAngle: return angle;
    case Kind::kRate: return rate;
    case Kind::kTorque: return torque;
    case Kind::kMass: return mass;
  }
  return time;
}

std::string lineOf(const YAML::Node& n, const std::string& source) {
  const int l = n.Mark().line;
  return l >= 0 ? source + ":" + std::to_string(l + 1) : source;
}

// Reads one channel: either a column name or a mapping {column, units|scale, sign,
// offset, relative}. Returns false when the key is absent.
bool readChannel(io::FieldReader& r, const std::string& key, Kind kind, bool may_be_relative,
                 Channel& ch) {
  YAML::Node n = r.raw(key);
  if (!n.IsDefined() || n.IsNull()) return false;
  ch = Channel{};
  ch.line = lineOf(n, r.source());
  if (n.IsScalar()) {
    ch.column = n.Scalar();
    if (ch.column.empty()) r.fail(key, "expected a column name");
    return true;
  }
  if (!n.IsMap()) r.fail(key, "expected a column name or a mapping {column, units, sign, offset}");
  io::FieldReader c(n, r.source(), r.path(key));
  ch.column = c.string("column");
  if (ch.column.empty()) c.fail("column", "expected a column name");
  const bool has_units = c.has("units"), has_scale = c.has("scale");
  if (has_units && has_scale) c.fail("scale", "give either 'units' or 'scale', not both");
  if (has_units) {
    const std::string u = c.string("units");
    bool found = false;
    std::string list;
    for (const auto& [name, factor] : unitsOf(kind)) {
      list += (list.empty() ? "" : ", ") + name;
      if (name == u) {
        ch.scale = factor;
        found = true;
      }
    }
    if (!found) c.fail("units", "unknown unit '" + u + "' (expected one of {" + list + "})");
  } else {
    ch.scale = c.number("scale", 1.0);
    if (!(ch.scale != 0.0)) c.fail("scale", "must not be 0");
  }
  ch.sign = c.number("sign", 1.0);
  if (ch.sign != 1.0 && ch.sign != -1.0)
    c.fail("sign", "expected 1 or -1, got " + io::formatDouble(ch.sign));
  // Offsets in SI; "pi" / "-pi" are accepted for angles measured from hanging.
  YAML::Node off = c.raw("offset");
  if (off.IsDefined() && !off.IsNull()) {
    const std::string s = off.IsScalar() ? off.Scalar() : "";
    if (s == "pi") ch.offset = M_PI;
    else if (s == "-pi") ch.offset = -M_PI;
    else {
      char* end = nullptr;
      ch.offset = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(ch.offset))
        c.fail("offset", "expected a number (SI units) or pi/-pi, got '" + s + "'");
    }
  }
  if (may_be_relative) ch.relative = c.boolean("relative", false);
  c.finish();
  return true;
}

// A torque channel: a column (name or mapping), or the words `zero` / `unknown`.
void readTorque(io::FieldReader& r, const std::string& key, Channel& ch, TorqueSource& src,
                TorqueSource absent) {
  YAML::Node n = r.raw(key);
  if (n.IsDefined() && n.IsScalar() && (n.Scalar() == "zero" || n.Scalar() == "unknown")) {
    src = n.Scalar() == "zero" ? TorqueSource::kZero : TorqueSource::kUnknown;
    ch = Channel{};
    return;
  }
  src = readChannel(r, key, Kind::kTorque, false, ch) ? TorqueSource::kColumn : absent;
}

std::string channelYaml(const std::string& key, const Channel& c) {
  if (c.column.empty()) return "";
  std::string s = key + ": {column: " + c.column;
  if (c.scale != 1.0) s += ", scale: " + io::formatDouble(c.scale);
  if (c.sign != 1.0) s += ", sign: " + io::formatDouble(c.sign);
  if (c.offset != 0.0) s += ", offset: " + io::formatDouble(c.offset);
  if (c.relative) s += ", relative: true";
  return s + "}\n";
}

}  // namespace

const char* timingName(TorqueTiming t) {
  return t == TorqueTiming::kZoh ? "zoh" : t == TorqueTiming::kSample ? "sample" : "held_sampled";
}

ColumnMap specColumnMap() {
  ColumnMap m;
  m.time.column = "time";
  m.theta1.column = "theta1";
  m.theta2.column = "theta2";
  m.omega1.column = "omega1";
  m.omega2.column = "omega2";
  m.tau1.column = "tau1";
  m.tau2.column = "tau2";
  m.trunk_mass.column = "trunk_mass";
  return m;
}

ColumnMap parseColumnMap(const std::string& text, const std::string& source) {
  YAML::Node root = io::parseYaml(text, source);
  io::FieldReader r(root, source);
  ColumnMap m;
  m.source = source;
  m.optional_spec_columns = false;
  const std::string timing = r.choice("torque_timing", {"zoh", "sample", "held_sampled"}, std::string("zoh"));
  m.timing = timing == "zoh" ? TorqueTiming::kZoh
             : timing == "sample" ? TorqueTiming::kSample
                                  : TorqueTiming::kHeldSampled;
  if (m.timing == TorqueTiming::kHeldSampled) {
    if (!r.has("controller_rate"))
      r.fail("controller_rate", "missing: torque_timing held_sampled needs the controller's rate in Hz");
    m.controller_rate_hz = r.number("controller_rate", 0.0);
    if (!(m.controller_rate_hz > 0)) r.fail("controller_rate", "must be > 0 Hz");
  } else if (r.has("controller_rate")) {
    r.fail("controller_rate", "only with torque_timing: held_sampled");
  }
  if (!readChannel(r, "time", Kind::kTime, false, m.time)) r.fail("time", "missing (the time column)");
  if (!readChannel(r, "theta1", Kind::kAngle, false, m.theta1))
    r.fail("theta1", "missing (the link-1 angle column)");
  if (!readChannel(r, "theta2", Kind::kAngle, true, m.theta2))
    r.fail("theta2", "missing (the link-2 angle column)");
  readChannel(r, "omega1", Kind::kRate, false, m.omega1);
  readChannel(r, "omega2", Kind::kRate, true, m.omega2);
  if (m.omega1.column.empty() != m.omega2.column.empty())
    r.fail(m.omega1.column.empty() ? "omega1" : "omega2",
           "give both velocity columns or neither (missing ones are estimated from positions)");
  readTorque(r, "tau1", m.tau1, m.tau1_source, TorqueSource::kUnknown);
  if (m.tau1_source == TorqueSource::kUnknown && m.tau1.column.empty() && !r.has("tau1"))
    r.fail("tau1", "missing (a torque column, or 'zero' / 'unknown')");
  readTorque(r, "tau2", m.tau2, m.tau2_source, TorqueSource::kZero);
  if (m.tau1_source == TorqueSource::kUnknown && m.tau2_source == TorqueSource::kUnknown)
    r.fail("tau2", "both torques unknown: nothing to identify from");
  readChannel(r, "trunk_mass", Kind::kMass, false, m.trunk_mass);
  r.finish();
  return m;
}

ColumnMap readColumnMap(const std::string& path) {
  return parseColumnMap(io::readFile(path), path);
}

std::string columnMapToYaml(const ColumnMap& m) {
  std::string s = std::string("torque_timing: ") + timingName(m.timing) + "\n";
  if (m.timing == TorqueTiming::kHeldSampled)
    s += "controller_rate: " + io::formatDouble(m.controller_rate_hz) + "\n";
  s += channelYaml("time", m.time) + channelYaml("theta1", m.theta1) +
       channelYaml("theta2", m.theta2) + channelYaml("omega1", m.omega1) +
       channelYaml("omega2", m.omega2);
  auto torque = [&](const std::string& key, const Channel& c, TorqueSource src) {
    if (src == TorqueSource::kZero) return key + ": zero\n";
    if (src == TorqueSource::kUnknown) return key + ": unknown\n";
    return channelYaml(key, c);
  };
  s += torque("tau1", m.tau1, m.tau1_source) + torque("tau2", m.tau2, m.tau2_source);
  s += channelYaml("trunk_mass", m.trunk_mass);
  return s;
}

std::string MotionLog::where(size_t i) const {
  return source + ":" + std::to_string(i < line.size() ? line[i] : 0);
}

namespace {

// The header's line: the first non-comment line before the first data row.
int headerLine(const std::string& text) {
  int lineno = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    ++lineno;
    std::string l = text.substr(pos, e - pos);
    const size_t b = l.find_first_not_of(" \t\r");
    if (b != std::string::npos && l[b] != '#') return lineno;
    pos = e + 1;
  }
  return 1;
}

}  // namespace

MotionLog parseMotionLog(const std::string& text, const std::string& source,
                         const ColumnMap& map, size_t min_rows) {
  const io::CsvTable table = io::CsvTable::parse(text, source);
  const size_t n = table.rows();
  const int header_line = headerLine(text);
  const std::string header_where = source + ":" + std::to_string(header_line);
  const bool from_map = !map.optional_spec_columns;
  auto missing = [&](const std::string& what, const Channel& ch) {
    std::string have;
    for (const auto& c : table.names()) have += (have.empty() ? "" : ",") + c;
    throw InputError(header_where + ": column '" + ch.column + "' (" + what +
                     (from_map ? ", mapped at " + ch.line : "") + ") is missing; the header has " +
                     have);
  };
  auto read = [&](const std::string& what, const Channel& ch, bool required,
                  std::vector<double>& out) {
    out.clear();
    if (ch.column.empty()) return false;
    if (!table.has(ch.column)) {
      if (required) missing(what, ch);
      return false;
    }
    const auto& raw = table.column(ch.column);
    out.resize(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) out[i] = ch.sign * ch.scale * raw[i] + ch.offset;
    return true;
  };

  MotionLog log;
  log.source = source;
  log.timing = map.timing;
  log.controller_rate_hz = map.controller_rate_hz;
  for (size_t i = 0; i < n; ++i) log.line.push_back(table.line(i));
  const bool opt = map.optional_spec_columns;
  read("time", map.time, true, log.t);
  read("theta1", map.theta1, true, log.theta1);
  read("theta2", map.theta2, true, log.theta2);
  log.theta1_column = map.theta1.column;
  log.theta2_column = map.theta2.column;
  if (map.theta2.relative)
    for (size_t i = 0; i < n; ++i) log.theta2[i] += log.theta1[i];
  const bool w1 = read("omega1", map.omega1, !opt, log.omega1);
  const bool w2 = read("omega2", map.omega2, !opt, log.omega2);
  if (w1 != w2)
    throw InputError(header_where + ": column '" + (w1 ? map.omega2.column : map.omega1.column) +
                     "' is missing while '" + (w1 ? map.omega1.column : map.omega2.column) +
                     "' is present: give both velocity columns or neither");
  if (w1) {
    log.omega1_column = map.omega1.column;
    log.omega2_column = map.omega2.column;
    if (map.omega2.relative)
      for (size_t i = 0; i < n; ++i) log.omega2[i] += log.omega1[i];
  }
  auto torque = [&](const std::string& what, const Channel& ch, TorqueSource src,
                    std::vector<double>& out, bool& known) {
    known = src != TorqueSource::kUnknown;
    if (src == TorqueSource::kColumn) {
      const bool required = !(opt && what == "tau2");
      if (read(what, ch, required, out)) return;
    }
    out.assign(n, 0.0);
  };
  torque("tau1", map.tau1, map.tau1_source, log.tau1, log.tau1_known);
  torque("tau2", map.tau2, map.tau2_source, log.tau2, log.tau2_known);
  read("trunk_mass", map.trunk_mass, !opt, log.trunk_mass);
  for (size_t i = 0; i < log.trunk_mass.size(); ++i)
    if (!(log.trunk_mass[i] > 0))
      throw InputError(log.where(i) + ": column '" + map.trunk_mass.column +
                       "': trunk mass must be > 0 kg, got " + io::formatDouble(log.trunk_mass[i]));
  for (size_t i = 1; i < n; ++i)
    if (!(log.t[i] > log.t[i - 1]))
      throw InputError(log.where(i) + ": column '" + map.time.column + "': time " +
                       io::formatDouble(log.t[i]) + " s is not after the previous row's " +
                       io::formatDouble(log.t[i - 1]) + " s (time must be strictly increasing)");
  if (n < min_rows)
    throw InputError(source + ":" + std::to_string(n ? table.line(n - 1) : header_line) + ": " +
                     std::to_string(n) + " data rows; identification needs at least " +
                     std::to_string(min_rows));
  return log;
}

MotionLog readMotionLog(const std::string& path, const ColumnMap& map, size_t min_rows) {
  return parseMotionLog(io::readFile(path), path, map, min_rows);
}

std::string torqueTimingHint(const MotionLog& log) {
  const size_t n = log.size();
  if (log.timing != TorqueTiming::kZoh || n < 20 || !(log.tau1_known || log.tau2_known)) return "";
  std::vector<double> sorted(n - 1);  // the row intervals, shortest first
  for (size_t i = 0; i + 1 < n; ++i) sorted[i] = log.t[i + 1] - log.t[i];
  std::sort(sorted.begin(), sorted.end());
  // Uneven: the longest tenth of the intervals at least 1.5 times the shortest tenth.
  const double short_dt = sorted[sorted.size() / 10], long_dt = sorted[sorted.size() * 9 / 10];
  if (!(long_dt > 1.5 * short_dt)) return "";
  std::vector<double> change_t;  // the rows where any known torque column changes
  for (size_t i = 1; i < n; ++i)
    if ((log.tau1_known && log.tau1[i] != log.tau1[i - 1]) || (log.tau2_known && log.tau2[i] != log.tau2[i - 1]))
      change_t.push_back(log.t[i]);
  // A held command changes at no more rows than there are controller instants; a
  // measurement or a command at the rows changes at (nearly) all of them.
  if (change_t.size() < 3 || change_t.size() > (n - 1) * 8 / 10) return "";
  std::vector<double> gaps;
  for (size_t i = 1; i < change_t.size(); ++i) gaps.push_back(change_t[i] - change_t[i - 1]);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double period = gaps[gaps.size() / 2];
  std::ostringstream o;
  o << log.source << ": the rows are uneven and the torque changes at only " << change_t.size() << " of "
    << n - 1 << " of them, as a command held by a controller with its own clock and read by a logger does; "
    << "read as zoh (held from each row) it is misplaced in time: declare torque_timing: held_sampled "
    << "with controller_rate (the changes suggest about " << io::formatDouble(std::round(1.0 / period)) << " Hz)";
  return o.str();
}

}  // namespace biped::identify
