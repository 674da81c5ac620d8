// Log reading and column maps: every bad log gets one line naming the file, the row's
// line and the column; maps convert foreign conventions (units, signs, offsets,
// relative angles) exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "biped/identify/motion_log.h"
#include "biped/identify/prepared_log.h"
#include "biped/core/error.h"
#include "biped/core/random.h"
#include "biped/model/model_yaml.h"

namespace biped::identify {
namespace {

// A small valid motion log (docs/formats.md): a slow sine, rows at 100 Hz (line 1 is a comment, line 2 the
// header, data from line 3).
std::string specLog(int rows = 30) {
  std::string s = "# test log\ntime,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass\n";
  for (int i = 0; i < rows; ++i) {
    const double t = 0.01 * i;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.4f,%.9f,%.9f,%.9f,%.9f,0.5,0,8.5\n", t, 0.05 * std::sin(t),
                  -0.02 * std::sin(t), 0.05 * std::cos(t), -0.02 * std::cos(t));
    s += buf;
  }
  return s;
}

// The message of the InputError `f` throws (fails the test if none).
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool oneLine(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

TEST(MotionLog, ReadsTheLogColumns) {
  const MotionLog log = parseMotionLog(specLog(), "a.csv");
  ASSERT_EQ(log.size(), 30u);
  EXPECT_TRUE(log.hasVelocities());
  EXPECT_EQ(log.timing, TorqueTiming::kZoh);
  EXPECT_NEAR(log.theta1[10], 0.05 * std::sin(0.1), 1e-9);
  EXPECT_EQ(log.line[0], 3);
  EXPECT_EQ(log.trunk_mass[5], 8.5);
}

TEST(MotionLog, OptionalColumnsMayBeMissing) {
  const std::string text = "time,theta1,theta2,tau1\n0,0,0,1\n0.01,0,0,1\n0.02,0,0,1\n";
  const MotionLog log = parseMotionLog(text, "b.csv", specColumnMap(), 3);
  EXPECT_FALSE(log.hasVelocities());
  EXPECT_TRUE(log.trunk_mass.empty());
  EXPECT_EQ(log.tau2, std::vector<double>(3, 0.0));
  EXPECT_TRUE(log.tau2_known);
}

TEST(MotionLogErrors, MissingColumnNamesFileLineAndColumn) {
  const std::string text = "# c\ntime,theta1,tau1\n0,0,1\n0.01,0,1\n";
  const std::string e = errorOf([&] { parseMotionLog(text, "miss.csv", specColumnMap(), 2); });
  EXPECT_TRUE(oneLine(e)) << e;
  EXPECT_NE(e.find("miss.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'theta2'"), std::string::npos) << e;
}

TEST(MotionLogErrors, NaNNamesFileLineAndColumn) {
  std::string text = specLog(25);
  const size_t pos = text.find("\n0.0500,") + 1;  // row of t = 0.05: line 8
  const size_t comma = text.find(',', pos);
  text.replace(comma + 1, text.find(',', comma + 1) - comma - 1, "nan");
  const std::string e = errorOf([&] { parseMotionLog(text, "nan.csv"); });
  EXPECT_TRUE(oneLine(e)) << e;
  EXPECT_NE(e.find("nan.csv:8"), std::string::npos) << e;
  EXPECT_NE(e.find("'theta1'"), std::string::npos) << e;
}

TEST(MotionLogErrors, NonMonotonicTimeNamesFileLineAndColumn) {
  std::string text = specLog(25);
  const size_t pos = text.find("\n0.1000,") + 1;  // line 13
  text.replace(pos, 6, "0.0800");
  const std::string e = errorOf([&] { parseMotionLog(text, "time.csv"); });
  EXPECT_TRUE(oneLine(e)) << e;
  EXPECT_NE(e.find("time.csv:13"), std::string::npos) << e;
  EXPECT_NE(e.find("'time'"), std::string::npos) << e;
  EXPECT_NE(e.find("strictly increasing"), std::string::npos) << e;
}

TEST(MotionLogErrors, EmptyAndHeaderOnlyAndTooShort) {
  std::string e = errorOf([&] { parseMotionLog("", "empty.csv"); });
  EXPECT_TRUE(oneLine(e));
  EXPECT_NE(e.find("empty.csv"), std::string::npos) << e;
  e = errorOf([&] { parseMotionLog("# only\ntime,theta1,theta2,tau1\n", "header.csv"); });
  EXPECT_NE(e.find("header.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("no data rows"), std::string::npos) << e;
  e = errorOf([&] { parseMotionLog(specLog(5), "short.csv"); });
  EXPECT_TRUE(oneLine(e));
  EXPECT_NE(e.find("short.csv:7"), std::string::npos) << e;  // the last row
  EXPECT_NE(e.find("at least 20"), std::string::npos) << e;
}

TEST(MotionLogErrors, BadCellNamesColumn) {
  std::string text = specLog(25);
  const size_t pos = text.find("\n0.0300,") + 1;  // line 6
  text.insert(text.find(",0.5,", pos) + 1, "x");
  const std::string e = errorOf([&] { parseMotionLog(text, "cell.csv"); });
  EXPECT_NE(e.find("cell.csv:6"), std::string::npos) << e;
  EXPECT_NE(e.find("'tau1'"), std::string::npos) << e;
}

const char* kForeign = R"(# a robot logging in degrees, angles from hanging, a relative knee
t_ms,q1_deg,q2_deg,u1,u2
)";

TEST(ColumnMap, ConvertsUnitsSignsOffsetsAndRelativeAngles) {
  std::string text = kForeign;
  for (int i = 0; i < 30; ++i) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%d,%.6f,%.6f,%.3f,%.3f\n", 10 * i, 2.0 + 0.1 * i, -1.0 * i, 0.25, -0.5);
    text += buf;
  }
  const ColumnMap map = parseColumnMap(R"(
torque_timing: sample
time: {column: t_ms, units: ms}
theta1: {column: q1_deg, units: deg, sign: -1, offset: pi}
theta2: {column: q2_deg, units: deg, relative: true}
tau1: {column: u1, units: N m, sign: -1}
tau2: {column: u2, scale: 2.0}
)",
                                       "map.yaml");
  const MotionLog log = parseMotionLog(text, "foreign.csv", map);
  ASSERT_EQ(log.size(), 30u);
  EXPECT_EQ(log.timing, TorqueTiming::kSample);
  const double deg = M_PI / 180;
  EXPECT_NEAR(log.t[3], 0.03, 1e-12);
  const double th1 = -(2.0 + 0.3) * deg + M_PI;
  EXPECT_NEAR(log.theta1[3], th1, 1e-12);
  EXPECT_NEAR(log.theta2[3], th1 + (-3.0) * deg, 1e-12);
  EXPECT_DOUBLE_EQ(log.tau1[3], -0.25);
  EXPECT_DOUBLE_EQ(log.tau2[3], -1.0);
  EXPECT_FALSE(log.hasVelocities());
}

TEST(ColumnMap, TorqueWordsZeroAndUnknown) {
  const ColumnMap m = parseColumnMap("time: t\ntheta1: a\ntheta2: b\ntau1: u\ntau2: unknown\n", "m.yaml");
  EXPECT_EQ(m.tau2_source, TorqueSource::kUnknown);
  const MotionLog log = parseMotionLog("t,a,b,u\n0,0,0,1\n0.1,0,0,1\n0.2,0,0,1\n", "w.csv", m, 3);
  EXPECT_FALSE(log.tau2_known);
  EXPECT_TRUE(log.tau1_known);
  const ColumnMap z = parseColumnMap("time: t\ntheta1: a\ntheta2: b\ntau1: u\n", "z.yaml");
  EXPECT_EQ(z.tau2_source, TorqueSource::kZero);
}

TEST(ColumnMapErrors, WrongUnitsNamesMapLineAndKey) {
  const std::string e = errorOf([] {
    parseColumnMap("time: {column: t, units: s}\ntheta1: {column: a, units: degrees}\ntheta2: b\ntau1: u\n",
                   "units.yaml");
  });
  EXPECT_TRUE(oneLine(e)) << e;
  EXPECT_NE(e.find("units.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("theta1.units"), std::string::npos) << e;
  EXPECT_NE(e.find("deg"), std::string::npos) << e;  // lists the accepted units
}

TEST(ColumnMapErrors, UnknownKeySignAndMissingColumn) {
  std::string e = errorOf([] { parseColumnMap("time: t\ntheta1: a\ntheta2: b\ntau1: u\nomega: w\n", "k.yaml"); });
  EXPECT_NE(e.find("k.yaml:5"), std::string::npos) << e;
  e = errorOf([] { parseColumnMap("time: t\ntheta1: {column: a, sign: 2}\ntheta2: b\ntau1: u\n", "s.yaml"); });
  EXPECT_NE(e.find("s.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("theta1.sign"), std::string::npos) << e;
  // A mapped column the log does not have: the log's header line and the map's line.
  const ColumnMap m = parseColumnMap("time: t\ntheta1: a\ntheta2: {column: q9}\ntau1: u\n", "c.yaml");
  e = errorOf([&] { parseMotionLog("# x\nt,a,b,u\n0,0,0,1\n0.1,0,0,1\n0.2,0,0,1\n", "log.csv", m, 3); });
  EXPECT_TRUE(oneLine(e)) << e;
  EXPECT_NE(e.find("log.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'q9'"), std::string::npos) << e;
  EXPECT_NE(e.find("c.yaml:3"), std::string::npos) << e;
}

TEST(ColumnMapErrors, VelocitiesInOtherUnitsThanAnglesAreCaught) {
  // Angles in degrees declared as radians: the rate columns (true rad/s) are then 57x
  // smaller than the angles' derivative. prepareLog names the file and column.
  std::string text = "time,pos1,pos2,vel1,vel2,u1,u2\n";
  for (int i = 0; i < 400; ++i) {
    const double t = 0.005 * i;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%.4f,%.9f,%.9f,%.9f,%.9f,0,0\n", t, 0.3 * std::sin(3 * t) * 180 / M_PI,
                  0.2 * std::sin(2 * t) * 180 / M_PI, 0.9 * std::cos(3 * t), 0.4 * std::cos(2 * t));
    text += buf;
  }
  const ColumnMap m = parseColumnMap(R"(
time: time
theta1: {column: pos1, units: rad}
theta2: {column: pos2, units: rad}
omega1: {column: vel1, units: rad/s}
omega2: {column: vel2, units: rad/s}
tau1: u1
tau2: u2
)",
                                     "bad_units.yaml");
  const BipedModel model = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  const std::string e = errorOf([&] { prepareLog(parseMotionLog(text, "deg.csv", m), model, {}); });
  EXPECT_TRUE(oneLine(e)) << e;
  EXPECT_NE(e.find("deg.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'vel1'"), std::string::npos) << e;
  EXPECT_NE(e.find("units"), std::string::npos) << e;
  // Declared correctly, the same log reads fine.
  const ColumnMap ok = parseColumnMap(R"(
time: time
theta1: {column: pos1, units: deg}
theta2: {column: pos2, units: deg}
omega1: {column: vel1, units: rad/s}
omega2: {column: vel2, units: rad/s}
tau1: u1
tau2: u2
)",
                                      "good_units.yaml");
  EXPECT_NO_THROW(prepareLog(parseMotionLog(text, "deg.csv", ok), model, {}));
}

// A log with rows at jittered instants around `log_hz` whose torque is a command of a
// controller at `ctl_hz` (held between its instants) or, when ctl_hz is 0, a new value
// at every row.
MotionLog jitteredLog(double log_hz, double ctl_hz, TorqueTiming timing) {
  MotionLog log;
  log.source = "held.csv";
  log.timing = timing;
  Rng rng(11);
  double t = 0;
  for (int i = 0; i < 600; ++i) {
    log.t.push_back(t);
    log.theta1.push_back(0.05 * std::sin(t));
    log.theta2.push_back(-0.02 * std::sin(t));
    const double k = ctl_hz > 0 ? std::floor(t * ctl_hz) : i;
    log.tau1.push_back(std::sin(0.37 * k + 0.1));
    log.tau2.push_back(0.0);
    t += (1.0 / log_hz) * rng.uniform(0.5, 1.5);
  }
  return log;
}

TEST(TorqueTimingHint, AHeldCommandReadByAnUnevenLoggerNamesHeldSampledAndItsRate) {
  const std::string w = torqueTimingHint(jitteredLog(200, 50, TorqueTiming::kZoh));
  EXPECT_TRUE(oneLine(w)) << w;
  EXPECT_NE(w.find("held.csv"), std::string::npos) << w;
  EXPECT_NE(w.find("torque_timing: held_sampled"), std::string::npos) << w;
  EXPECT_NE(w.find("about 50 Hz"), std::string::npos) << w;
}

TEST(TorqueTimingHint, SilentWhereTheTimingIsDeclaredOrTheRowsAreTheCommandsOwn) {
  // Declared held_sampled: nothing to say.
  EXPECT_EQ(torqueTimingHint(jitteredLog(200, 50, TorqueTiming::kHeldSampled)), "");
  // A new torque at every uneven row: a controller at the rows, or a measurement.
  EXPECT_EQ(torqueTimingHint(jitteredLog(200, 0, TorqueTiming::kZoh)), "");
  // Even rows: a regular logger; a command held over several rows is zoh at the rows.
  MotionLog even = jitteredLog(200, 50, TorqueTiming::kZoh);
  for (size_t i = 0; i < even.size(); ++i) even.t[i] = 0.005 * i;
  EXPECT_EQ(torqueTimingHint(even), "");
}

}  // namespace
}  // namespace biped::identify
