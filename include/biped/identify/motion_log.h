#pragma once
// Recorded motion logs for identification, and the column maps that read foreign logs
// into the project's conventions (docs/formats.md, motion logs and column maps).
//
// A log is read through a ColumnMap: for each quantity (time, θ1, θ2, ω1, ω2, τ1, τ2,
// trunk mass) the source column, its unit (or a scale factor to SI), a sign, an
// offset added after scaling (e.g. π for angles measured from hanging), and for θ2/ω2
// whether the column is relative to link 1 (θ2 = θ1 + q2). Without a map the standard
// columns are read as they are. Every failure names the file, the row's line and the
// column ("log.csv:57: column 'time': ...").
#include <string>
#include <vector>

namespace biped::identify {

// How a row's torque relates to time (torque_signal.h). kZoh: the torque applied from
// the row's time until the next row's (the command of a digital controller running at
// the rows; what `biped record` and `biped simulate` write by default). kSample: an
// instantaneous measurement at the row's time (e.g. a motor current), linearly
// interpolated between rows. kHeldSampled: the command of a controller with its own
// clock (`controller_rate`), as a logger with another clock saw it at each row.
enum class TorqueTiming { kZoh, kSample, kHeldSampled };
const char* timingName(TorqueTiming t);

// One quantity of the log: SI value = sign · scale · raw + offset (then + θ1 / ω1 when
// relative).
struct Channel {
  std::string column;     // source column name; empty = not in the log
  double scale = 1.0;     // SI units per unit of the column (from `units` or `scale`)
  double sign = 1.0;      // +1 or −1
  double offset = 0.0;    // SI, added after sign and scale
  bool relative = false;  // θ2/ω2 only: the column is relative to link 1
  std::string line;       // "map.yaml:7" where it was declared (for messages)
};

// What is known about a joint torque that is not a column.
enum class TorqueSource { kColumn, kZero, kUnknown };

struct ColumnMap {
  std::string source = "(standard columns)";  // the map file, for messages
  TorqueTiming timing = TorqueTiming::kZoh;
  double controller_rate_hz = 0.0;  // held_sampled: the controller's rate, Hz
  Channel time, theta1, theta2, omega1, omega2, tau1, tau2, trunk_mass;
  // Torques not given as a column: kZero = known to be zero (passive joint),
  // kUnknown = not measured (that joint's equation is left out of the fit).
  TorqueSource tau1_source = TorqueSource::kColumn;
  TorqueSource tau2_source = TorqueSource::kColumn;
  // Standard columns: omega*, tau2, trunk_mass optional (tau2 = 0 when absent).
  bool optional_spec_columns = true;
};

// The standard columns (time,theta1,...,trunk_mass), read as they are.
ColumnMap specColumnMap();
// Reads a column map YAML (schema in docs/formats.md, "Column maps"); InputError names the
// map file, line and key on anything wrong (unknown key or unit, bad sign, ...).
ColumnMap readColumnMap(const std::string& path);
ColumnMap parseColumnMap(const std::string& text, const std::string& source);
std::string columnMapToYaml(const ColumnMap& m);

// A log in SI units and the project's conventions (absolute angles from upright).
struct MotionLog {
  std::string source;
  TorqueTiming timing = TorqueTiming::kZoh;
  double controller_rate_hz = 0.0;     // held_sampled: the controller's rate, Hz
  std::vector<double> t, theta1, theta2;
  std::vector<double> omega1, omega2;  // empty when the log has no velocity columns
  std::vector<double> tau1, tau2;      // unknown torques are all zero, see *_known
  bool tau1_known = true, tau2_known = true;
  std::vector<double> trunk_mass;  // empty: from the model's schedule
  std::vector<int> line;           // file line of each row
  std::string omega1_column, omega2_column, theta1_column, theta2_column;  // for messages

  size_t size() const { return t.size(); }
  bool hasVelocities() const { return !omega1.empty(); }
  // "file:line" of row i.
  std::string where(size_t i) const;
};

// Reads `path` through `map`. Checks: every mapped column present, every cell a
// finite number, at least `min_rows` rows, time strictly increasing.
MotionLog readMotionLog(const std::string& path, const ColumnMap& map = specColumnMap(),
                        size_t min_rows = 20);
MotionLog parseMotionLog(const std::string& text, const std::string& source,
                         const ColumnMap& map = specColumnMap(), size_t min_rows = 20);

// What a log read as zoh (the default) says about its torque timing: empty, or a
// warning when its rows are uneven and its known torque columns change at only some of
// them (a controller with its own clock, read by a logger), naming the timing to
// declare and the controller rate the changes suggest.
std::string torqueTimingHint(const MotionLog& log);

}  // namespace biped::identify
