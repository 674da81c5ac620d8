// Torque timing and delays: the controller clock of a held command read at a logger's
// own rows is found from the rows, the commands are rebuilt, the kernel integral of a
// shifted signal and its derivative in the delay are exact, and the recorder writes
// the logs these model (a logger clock, jitter, quantization, delayed actuation).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>

#include "biped/identify/differentiator.h"
#include "biped/identify/recorder.h"
#include "biped/identify/torque_signal.h"
#include "biped/core/error.h"
#include "biped/core/random.h"
#include "biped/model/model_yaml.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::paper;


// A 200 Hz controller's commands, held, read by a logger with 4-6 ms steps.
struct Sampled {
  std::vector<double> t, tau, commands;
  double phase;
};
Sampled sampledHold(uint64_t seed, double phase) {
  Rng rng(seed);
  Sampled s;
  s.phase = phase;
  const double T = 0.005;
  for (int k = 0; k < 2100; ++k) s.commands.push_back(std::sin(0.01 * k) + 0.3 * rng.normal());
  for (double t = 0.001; t < 10.0; t += 0.004 + 0.002 * rng.uniform()) {
    s.t.push_back(t);
    const long k = static_cast<long>(std::floor((t - phase) / T)) + 1;  // the command in force (k ≥ 0)
    s.tau.push_back(s.commands[static_cast<size_t>(k)]);
  }
  return s;
}

TEST(HeldSampled, FindsTheControllerClockAndRebuildsTheCommands) {
  for (double phase : {0.0, 0.0013, 0.0041}) {
    const Sampled s = sampledHold(7, phase);
    const HeldCommandClock c = findHeldCommandClock(s.t, {&s.tau}, 200.0);
    double d = std::fabs(c.phase_s - phase);
    d = std::min(d, 0.005 - d);  // circular
    EXPECT_LT(d, 2e-5) << phase;
    EXPECT_EQ(c.switches_unexplained, 0u);
    const TorqueSignal g = heldSampledSignal(s.t, s.tau, c);
    // Every seen command is where the controller held it: between rows the signal
    // switches at the controller's instants, not at the rows.
    size_t seen = 0, unseen = 0, wrong = 0;
    for (size_t k = 0; k < g.knot.size(); ++k) {
      const long idx = std::lround((g.knot[k] - phase) / 0.005) + 1;
      if (idx < 0 || idx >= static_cast<long>(s.commands.size())) continue;
      if (g.unseen[k]) {
        ++unseen;
      } else {
        wrong += g.value[k] != s.commands[static_cast<size_t>(idx)];
        ++seen;
      }
    }
    // A row closer to a switch than the phase is known (µs) can land one command off.
    EXPECT_LE(wrong, 2u);
    EXPECT_GT(seen, 1800u);
    EXPECT_GT(unseen, 20u);   // rows 4-6 ms apart miss some 5 ms commands
    // The commands are a slow sine plus a white part of 0.3 N m: the prior of an unseen
    // one averages many seen neighbours (the line through two would carry half of each
    // one's white part: spread 0.3 √1.5 = 0.37) and says how far it strays.
    EXPECT_GE(g.unseen_window, 4);
    EXPECT_GT(g.unseen_sigma, 0.3 * 0.9);
    EXPECT_LT(g.unseen_sigma, 0.3 * 1.12);
    double se_prior = 0.0, se_line = 0.0;
    size_t m = 0;
    for (size_t k = 1; k + 1 < g.knot.size(); ++k) {
      const long idx = std::lround((g.knot[k] - phase) / 0.005) + 1;
      if (!g.unseen[k] || idx < 1 || idx + 1 >= static_cast<long>(s.commands.size())) continue;
      const double truth = s.commands[static_cast<size_t>(idx)];
      se_prior += std::pow(g.value[k] - truth, 2);
      se_line += std::pow(0.5 * (g.value[k - 1] + g.value[k + 1]) - truth, 2);
      ++m;
    }
    ASSERT_GT(m, 20u);
    const double rms_prior = std::sqrt(se_prior / m), rms_line = std::sqrt(se_line / m);
    EXPECT_LT(rms_prior, rms_line);                           // nearer the truth than the line
    EXPECT_NEAR(rms_prior / g.unseen_sigma, 1.0, 0.3) << m;   // and its width honest
    // The wrong rate leaves changes unexplained.
    EXPECT_GT(findHeldCommandClock(s.t, {&s.tau}, 150.0).switches_unexplained, 100u);
  }
}

TEST(HeldSampled, AFastNoiselessCommandKeepsTheLineThroughItsNeighbours) {
  // No white part and a command that turns within a few instants: averaging more
  // neighbours would only blur it, so the leave-one-out choice is the line (m = 1).
  Rng rng(3);
  std::vector<double> commands, t, tau;
  for (int k = 0; k < 2100; ++k) commands.push_back(std::sin(0.3 * k));
  for (double r = 0.001; r < 10.0; r += 0.004 + 0.002 * rng.uniform()) {
    t.push_back(r);
    tau.push_back(commands[static_cast<size_t>(std::floor(r / 0.005)) + 1]);
  }
  const TorqueSignal g = heldSampledSignal(t, tau, findHeldCommandClock(t, {&tau}, 200.0));
  EXPECT_EQ(g.unseen_window, 1);
  EXPECT_LT(g.unseen_sigma, 0.06);  // 1 − cos 0.3 = 0.045 of the amplitude
  size_t unseen = 0;
  for (size_t k = 0; k < g.knot.size(); ++k) {
    if (!g.unseen[k]) continue;
    ++unseen;
    const long idx = std::lround(g.knot[k] / 0.005) + 1;
    EXPECT_NEAR(g.value[k], commands[static_cast<size_t>(idx)], 0.06) << k;
  }
  EXPECT_GT(unseen, 20u);
}

// ∫ K(s) g(t0 + s − d) ds by brute force: the midpoint rule on a 1 µs grid.
double bruteKernelIntegral(const KernelPieces& K, const TorqueSignal& g, double t0, double d) {
  double s = 0;
  for (size_t p = 0; p + 1 < K.a.size(); ++p) {
    const int n = std::max(1, static_cast<int>((K.a[p + 1] - K.a[p]) / 1e-6));
    const double h = (K.a[p + 1] - K.a[p]) / n;
    for (int q = 0; q < n; ++q) {
      const double sl = K.a[p] + (q + 0.5) * h;
      const double k = K.ka[p] + (K.kb[p] - K.ka[p]) * (sl - K.a[p]) / (K.a[p + 1] - K.a[p]);
      s += h * k * g.at(t0 + sl - d);
    }
  }
  return s;
}

TEST(KernelIntegral, ShiftedSignalAndItsDelayDerivativeAreExact) {
  // A kernel on uneven rows, a held and a linear signal with knots between the rows.
  std::vector<double> t;
  Rng rng(3);
  for (double x = 0; x < 1.0; x += 0.004 + 0.002 * rng.uniform()) t.push_back(x);
  const size_t i = t.size() / 2;
  const LocalWeights lw = localPolynomialWeights(t, i, 0.05, 4);
  for (int order : {1, 2}) {
    const KernelPieces K = kernelPieces(t, i, lw, order);
    for (bool linear : {false, true}) {
      TorqueSignal g;
      g.linear = linear;
      for (double x = 0.0013; x < 1.0; x += 0.005) {
        g.knot.push_back(x);
        g.value.push_back(std::sin(20 * x) + 0.2 * rng.normal());
      }
      auto brute = [&](double d) { return bruteKernelIntegral(K, g, t[i], d); };
      for (double d : {0.0, 0.0031, -0.0072}) {
        double v = 0, dv = 0;
        kernelIntegral(K, g, t[i], d, &v, &dv);
        EXPECT_NEAR(v, brute(d), 1e-3 * (1 + std::fabs(v))) << order << linear << d;
        // The derivative against a central difference smaller than any knot spacing.
        double vp = 0, vm = 0;
        kernelIntegral(K, g, t[i], d + 1e-7, &vp, nullptr);
        kernelIntegral(K, g, t[i], d - 1e-7, &vm, nullptr);
        if (order == 2 || linear) EXPECT_NEAR(dv, (vp - vm) / 2e-7, 1e-3 * (1 + std::fabs(dv))) << order << linear << d;
      }
    }
  }
}

// A delayed signal read before its first knot (a row near the log's start with the
// delay reaching back past the controller's first instant): the piece up to the first
// knot ends at lo = knot0 − shift, and lo + shift can round below knot0 again. Found on
// `uneven_study.sh 20 0.01` seed 5 (a), where equation error's first iteration never
// ended: the loop took the same empty piece for ever. Run in a child with an alarm, so
// a regression fails (SIGALRM) instead of hanging the suite; the value must also equal
// the brute-force integral.
TEST(KernelIntegral, ADelayReachingBeforeTheFirstKnotEnds) {
  std::vector<double> t;
  Rng rng(5);
  for (double x = 0; x < 0.3; x += 0.004 + 0.002 * rng.uniform()) t.push_back(x);
  TorqueSignal g;  // held, first knot before the first row (as heldSampledSignal builds it)
  for (double x = -0.0013; x < 0.3; x += 0.005) {
    g.knot.push_back(x);
    g.value.push_back(std::sin(20 * x) + 0.2 * rng.normal());
  }
  size_t i = 0;
  while (t[i] < 0.052) ++i;  // the first rows whose window lies inside the log
  const LocalWeights lw = localPolynomialWeights(t, i, 0.05, 4);
  const KernelPieces K = kernelPieces(t, i, lw, 2);
  // The first delay on a fine sweep (10 ms and up) whose crossing of the first knot rounds
  // back below it.
  double d = 0.0;
  for (int k = 0; k < 200000 && d == 0.0; ++k) {
    const double dk = 0.01 + 1.234567e-9 * k;
    const double shift = t[i] - dk, lo = g.knot[0] - shift;
    if (lo > K.a.front() && lo < K.a.back() && lo + shift < g.knot[0]) d = dk;
  }
  ASSERT_GT(d, 0.0) << "no delay in the sweep rounds back";
  const double brute = bruteKernelIntegral(K, g, t[i], d);
  const auto run = [&] {
    alarm(10);
    double v = 0;
    double dv = 0;
    kernelIntegral(K, g, t[i], d, &v, &dv);
    std::exit(std::fabs(v - brute) <= 1e-3 * (1 + std::fabs(v)) ? 0 : 1);
  };
  EXPECT_EXIT(run(), ::testing::ExitedWithCode(0), "");
}

RecordOptions uneven(uint64_t seed) {
  RecordOptions o;
  o.duration_s = 3;
  o.rate_hz = 200;
  o.log_rate_hz = 200;
  o.log_jitter_s = 0.001;
  o.excitation.kind = ExcitationKind::kMultisine;
  o.excitation.amplitude = 1.5;
  o.noise = 0.002;
  o.seed = seed;
  o.lqr_mass = 6.25;
  o.plant = PlantKind::kAnalytic;
  return o;
}

TEST(Recorder, LoggerClockOfItsOwnHoldsTheCommandInForce) {
  const BipedModel m = paper({"ankle.stiffness=2.5", "ankle.damping=0.15"});
  const RecordResult r = record(m, uneven(1));
  const auto& s = r.measured.samples;
  ASSERT_GT(s.size(), 500u);
  for (size_t i = 1; i < s.size(); ++i) {
    EXPECT_GE(s[i].t - s[i - 1].t, 0.004 - 1e-12);
    EXPECT_LE(s[i].t - s[i - 1].t, 0.006 + 1e-12);
  }
  EXPECT_EQ(r.commands, 601u);
  // The column changes only where a controller instant lies between two rows.
  std::vector<double> t, tau;
  for (const auto& x : s) t.push_back(x.t), tau.push_back(x.tau[0]);
  const HeldCommandClock c = findHeldCommandClock(t, {&tau}, 200.0);
  EXPECT_EQ(c.switches_unexplained, 0u);
  EXPECT_LT(std::min(c.phase_s, 0.005 - c.phase_s), 2e-5);  // the controller ticks at k/200 s
}

TEST(Recorder, SameSeedSameBytesFromTheProjectsGenerator) {
  // The first angle reading of seed 1 is pinned: std::normal_distribution would give
  // other numbers with another standard library.
  const BipedModel m = paper({"ankle.stiffness=2.5"});
  RecordOptions o = uneven(1);
  o.log_rate_hz = 0;
  o.log_jitter_s = 0;
  const RecordResult a = record(m, o), b = record(m, o);
  ASSERT_EQ(a.measured.samples.size(), b.measured.samples.size());
  for (size_t i = 0; i < a.measured.samples.size(); ++i)
    ASSERT_EQ(a.measured.samples[i].x, b.measured.samples[i].x);
  Rng rng = Rng::stream(1, 1, 0);
  EXPECT_DOUBLE_EQ(a.measured.samples[0].x[0], 0.002 * rng.normal());
}

TEST(Recorder, SaturationShareCountsRowsNotJoints) {
  // Both joints actuated with a limit the LQR always exceeds: every row is saturated
  // on both joints, and the share is 1 (per-joint counting over rows gave 2).
  const BipedModel m = paper({"ankle.stiffness=2.5", "ankle.torque_limit=0.05", "knee.torque_limit=0.05"});
  RecordOptions o = uneven(2);
  o.duration_s = 0.2;
  o.log_rate_hz = 0;
  o.log_jitter_s = 0;
  o.excitation.amplitude = 1.0;
  o.fall_angle = 10;
  const RecordResult r = record(m, o);
  EXPECT_GT(r.saturated, 0.9);
  EXPECT_LE(r.saturated, 1.0);
}

TEST(Recorder, EncoderQuantizationAndDelayedActuation) {
  const BipedModel m = paper({"ankle.stiffness=2.5", "ankle.damping=0.15"});
  RecordOptions o = uneven(3);
  o.quantization = 0.001;
  const RecordResult q = record(m, o);
  for (const auto& s : q.measured.samples)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(s.x[j] / 0.001, std::round(s.x[j] / 0.001), 1e-6);
  // A delay changes the motion but not the logged command's timing.
  o.quantization = 0;
  o.log_rate_hz = 0;
  o.log_jitter_s = 0;
  o.noise = 0;
  o.velocity_noise = 0;
  const RecordResult now = record(m, o);
  const RecordResult late = record(paper({"ankle.stiffness=2.5", "ankle.damping=0.15", "ankle.delay=0.0125"}), o);
  EXPECT_EQ(now.measured.samples[0].tau, late.measured.samples[0].tau);
  double diff = 0;
  for (size_t i = 0; i < now.truth.samples.size(); ++i)
    diff = std::max(diff, std::fabs(now.truth.samples[i].x[0] - late.truth.samples[i].x[0]));
  EXPECT_GT(diff, 1e-3);
  // For the first 12.5 ms the delayed ankle has no torque at all: it moves only by
  // gravity and its spring from rest.
  EXPECT_NEAR(late.truth.samples[1].x[0], 0.0, 1e-9);
  EXPECT_THROW(record(paper({"ankle.delay=-0.01"}), o), InputError);
}

}  // namespace
}  // namespace biped::identify
