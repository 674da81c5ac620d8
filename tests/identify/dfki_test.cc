// The DFKI double pendulum (real hardware, ../shared/data/dfki-double-pendulum):
// models/dfki_c1*.yaml reproduce their equations of motion exactly through our
// absolute-from-upright convention, and friction fitted on one log predicts the other
// logs' measured torques no worse than their own model_2.0 parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

#include "biped/identify/identify.h"
#include "biped/identify/score.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/biped_dynamics.h"
#include "cli/identify_options.h"

namespace biped::identify {
namespace {

// The logs beside the repository (../shared/data), or where BIPED_DFKI_DATA says.
const std::string kData = std::getenv("BIPED_DFKI_DATA")
                              ? std::string(std::getenv("BIPED_DFKI_DATA")) + "/"
                              : std::string(BIPED_SOURCE_DIR) + "/../shared/data/dfki-double-pendulum/";
const std::string kLogs[3] = {kData + "c1_sysid_20230629-143339.csv", kData + "c1_sysid_20230629-143524.csv",
                              kData + "c1_sysid_20230629-143704.csv"};

// Their parameters (c1_model_{1.0,2.0,1.1,3.0}_parameters.yml) and their manipulator equations
// (double_pendulum/model/plant.py: M q̈ + C q̇ − G + F = τ, q1 from hanging, q2 relative).
struct Theirs {
  double m1, m2, l1, r1, r2, I1, I2, b1, b2, cf1, cf2, Ir = 6.287203962819607e-05, gr = 6.0, g = 9.81;
  void torque(const double q[2], const double qd[2], const double qdd[2], bool friction, double tau[2]) const {
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double h = m2 * l1 * r2;
    const double M00 = I1 + I2 + m2 * l1 * l1 + 2 * h * c2 + gr * gr * Ir + Ir;
    const double M01 = I2 + h * c2 - gr * Ir;
    const double M11 = I2 + gr * gr * Ir;
    const double C00 = -2 * h * s2 * qd[1], C01 = -h * s2 * qd[1], C10 = h * s2 * qd[0];
    const double G0 = -m1 * g * r1 * std::sin(q[0]) - m2 * g * (l1 * std::sin(q[0]) + r2 * std::sin(q[0] + q[1]));
    const double G1 = -m2 * g * r2 * std::sin(q[0] + q[1]);
    const double F0 = friction ? b1 * qd[0] + cf1 * std::atan(100 * qd[0]) : 0.0;
    const double F1 = friction ? b2 * qd[1] + cf2 * std::atan(100 * qd[1]) : 0.0;
    tau[0] = M00 * qdd[0] + M01 * qdd[1] + C00 * qd[0] + C01 * qd[1] - G0 + F0;
    tau[1] = M01 * qdd[0] + M11 * qdd[1] + C10 * qd[0] - G1 + F1;
  }
};
const Theirs kModel1{0.5234602302310271, 0.6255677234174437, 0.2, 0.2, 0.25569305436052964,
                     0.031887199591513114, 0.05086984812807257, 0.001, 0.001, 0.16, 0.12};
const Theirs kModel2{0.7586436245588385, 0.33693688400430855, 0.2, 0.2, 0.4684380078598044,
                     0.042111626356002546, 0.0510352807011669, 0.003690870343196907,
                     0.0006450852127932183, 0.17467189894350432, 0.10999997753612206};
const Theirs kModel11{0.5234602302310271, 0.6255677234174437, 0.2, 0.2, 0.25569305436052964,
                      0.031887199591513114, 0.05086984812807257, 0.0, 0.0, 0.0, 0.0, 0.0};
const Theirs kModel3{0.874595478947918, 0.22041458616752638, 0.2, 0.2, 0.3267491550003389,
                     0.03571133360368982, 0.010000000000000002, 0.049378979942464735, 0.020040916031588852,
                     0.03314955511059797, 0.03521137546780113, 5.1336718481407864e-05};

void ours(const BipedModel& m, const double q[2], const double qd[2], const double qdd[2], double tau[2]) {
  const auto in = dynamics::inertialOf<double>(m, m.trunk.mass);
  const auto a = dynamics::jointOf<double>(m.ankle), k = dynamics::jointOf<double>(m.knee);
  // theta1 = q1 + pi, theta2 = theta1 + q2 (calibration/dfki_c1_columns.yaml).
  dynamics::motorTorques(in, a, k, q[0] + M_PI, q[0] + q[1] + M_PI, qd[0], qd[0] + qd[1], qdd[0],
                         qdd[0] + qdd[1], tau);
}

TEST(DfkiModels, ReproduceTheirEquationsOfMotion) {
  const std::vector<std::string> frictionless = {"ankle.coulomb=0", "knee.coulomb=0", "ankle.damping=0",
                                                 "knee.damping=0"};
  const std::pair<std::string, const Theirs*> cases[4] = {{"/models/dfki_c1.yaml", &kModel1},
                                                          {"/models/dfki_c1_model2.yaml", &kModel2},
                                                          {"/models/dfki_c1_model1_1.yaml", &kModel11},
                                                          {"/models/dfki_c1_model3.yaml", &kModel3}};
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& [file, theirs] : cases) {
    const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + file, frictionless);
    const BipedModel mf = loadModel(std::string(BIPED_SOURCE_DIR) + file);
    for (int i = 0; i < 50; ++i) {
      const double q[2] = {3 * u(rng), 3 * u(rng)}, qd[2] = {8 * u(rng), 8 * u(rng)},
                   qdd[2] = {40 * u(rng), 40 * u(rng)};
      double a[2], b[2];
      theirs->torque(q, qd, qdd, false, a);
      ours(m, q, qd, qdd, b);
      EXPECT_NEAR(a[0], b[0], 1e-12) << file;
      EXPECT_NEAR(a[1], b[1], 1e-12) << file;
      // With friction: cf atan(100 v) vs f tanh(v / v_f), same slope at 0 and the same
      // saturation; beyond |v| = 0.5 rad/s they differ by < 1.3 % of f = cf pi/2.
      if (std::fabs(qd[0]) > 0.5 && std::fabs(qd[1]) > 0.5) {
        theirs->torque(q, qd, qdd, true, a);
        ours(mf, q, qd, qdd, b);
        EXPECT_NEAR(a[0], b[0], 0.013 * M_PI / 2 * theirs->cf1 + 1e-12) << file;
        EXPECT_NEAR(a[1], b[1], 0.013 * M_PI / 2 * theirs->cf2 + 1e-12) << file;
      }
    }
    EXPECT_NEAR(mf.ankle.coulomb / mf.ankle.coulomb_velocity, 100 * theirs->cf1, 1e-9) << file;
  }
}

TEST(DfkiHeldOut, FrictionFittedOnOneLogPredictsTheOthersNoWorseThanModel2) {
  if (!std::ifstream(kLogs[0]).good()) GTEST_SKIP() << "no DFKI logs at " << kData;
  const std::string src = BIPED_SOURCE_DIR;
  const BipedModel prior = loadModel(src + "/models/dfki_c1.yaml");
  const BipedModel theirs2 = loadModel(src + "/models/dfki_c1_model2.yaml");
  const ColumnMap map = readColumnMap(src + "/calibration/dfki_c1_columns.yaml");
  IdentifyOptions o;
  o.fit = cli::parseFitList("ankle.damping,ankle.coulomb,knee.damping,knee.coulomb");
  o.method = FitMethod::kEquation;
  o.differentiator.half_window_s = 0.05;  // README.md, "Identifying joint parameters": window and filter
  o.differentiator.filter_s = 0.15;
  std::vector<PreparedLog> train = {prepareLog(readMotionLog(kLogs[0], map), prior, o.differentiator)};
  std::vector<PreparedLog> held = {prepareLog(readMotionLog(kLogs[1], map), prior, o.differentiator),
                                   prepareLog(readMotionLog(kLogs[2], map), prior, o.differentiator)};
  EXPECT_EQ(train[0].log.timing, TorqueTiming::kSample);
  const IdentifyResult r = identify(prior, train, o);
  const auto rows = holdout({{"calibrated", r.calibrated}, {"model_2.0", theirs2}}, held);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].samples, rows[1].samples);  // the same samples for both
  EXPECT_LE(rows[0].rmse_both, rows[1].rmse_both);
  EXPECT_LE(rows[0].raw_rmse_both, rows[1].raw_rmse_both);
  EXPECT_GT(rows[0].rmse_both, 0.0);
}

TEST(DfkiScore, TheirModelsScoreAsTheirScriptsDo) {
  // NOTES §5: model_1.0 0.170 / 0.129 / 0.211 N m, model_2.0 0.179 / 0.136 / 0.210 N m
  // on 143339 / 143524 / 143704 (their Butterworth-filtered, twice-differentiated
  // positions, pooled over both joints).
  if (!std::ifstream(kLogs[0]).good()) GTEST_SKIP() << "no DFKI logs at " << kData;
  const std::string src = BIPED_SOURCE_DIR;
  const ColumnMap map = readColumnMap(src + "/calibration/dfki_c1_columns.yaml");
  const BipedModel m1 = loadModel(src + "/models/dfki_c1.yaml"), m2 = loadModel(src + "/models/dfki_c1_model2.yaml");
  const double want1[3] = {0.170, 0.129, 0.211}, want2[3] = {0.179, 0.136, 0.210};
  for (int i = 0; i < 3; ++i) {
    const MotionLog log = readMotionLog(kLogs[i], map);
    // Their equations (atan friction) on our preprocessing: their numbers.
    const DfkiSignals sg = dfkiSignals(log);
    for (int which = 0; which < 2; ++which) {
      const Theirs& th = which == 0 ? kModel1 : kModel2;
      double ss = 0;
      size_t n = 0;
      for (size_t r = 0; r < log.size(); ++r) {
        if (!sg.scored[r]) continue;
        // Back to theirs: q1 from hanging, q2 relative.
        const double q[2] = {sg.theta[0][r] - M_PI, sg.theta[1][r] - sg.theta[0][r]};
        const double qd[2] = {sg.omega[0][r], sg.omega[1][r] - sg.omega[0][r]};
        const double qdd[2] = {sg.alpha[0][r], sg.alpha[1][r] - sg.alpha[0][r]};
        double tau[2];
        th.torque(q, qd, qdd, true, tau);
        ss += std::pow(sg.tau[0][r] - tau[0], 2) + std::pow(sg.tau[1][r] - tau[1], 2);
        n += 2;
      }
      const double want = which == 0 ? want1[i] : want2[i];
      EXPECT_NEAR(std::sqrt(ss / n), want, 0.005 * want) << kLogs[i] << " model_" << which + 1 << ".0";
    }
    // Our files of their models (tanh friction): within 3 %.
    EXPECT_NEAR(dfkiScore(m1, log).pooled, want1[i], 0.03 * want1[i]) << kLogs[i];
    EXPECT_NEAR(dfkiScore(m2, log).pooled, want2[i], 0.03 * want2[i]) << kLogs[i];
  }
}

TEST(DfkiScore, FiltfiltAndGradientMatchTheirDefinitions) {
  // numpy.gradient is exact for a quadratic on uneven steps; the zero-phase
  // Butterworth passes a constant and a slow sine unchanged and has no lag.
  std::vector<double> t, f, c, s;
  for (double x = 0; x < 2; x += 0.002 + 0.001 * std::fabs(std::sin(37 * x))) {
    t.push_back(x);
    f.push_back(3 * x * x - x);
    c.push_back(1.5);
    s.push_back(std::sin(2 * M_PI * 0.5 * x));
  }
  const std::vector<double> g = gradient(f, t);
  for (size_t i = 1; i + 1 < t.size(); ++i) EXPECT_NEAR(g[i], 6 * t[i] - 1, 1e-9);
  for (double v : butterworthFiltfilt(c, 8, 500)) EXPECT_NEAR(v, 1.5, 1e-9);
  s.clear();
  for (int i = 0; i < 1000; ++i) s.push_back(std::sin(2 * M_PI * 0.5 * i / 500.0));  // 0.5 Hz at 500 Hz
  const std::vector<double> y = butterworthFiltfilt(s, 8, 500);
  for (size_t i = 100; i < 900; ++i) EXPECT_NEAR(y[i], s[i], 1e-3) << i;  // the ends: filtfilt transients
}

}  // namespace
}  // namespace biped::identify
