// The local-polynomial differentiator: exact on polynomials at uneven steps, its
// kernel identity (α̂ equals the torque seen through the same kernel for a unit
// double integrator, held or interpolated), outlier rejection and noise estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "biped/identify/differentiator.h"

namespace biped::identify {
namespace {

std::vector<double> unevenTimes(int n, double dt, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1.0 - jitter, 1.0 + jitter);
  std::vector<double> t = {0.0};
  for (int i = 1; i < n; ++i) t.push_back(t.back() + dt * u(rng));
  return t;
}

TEST(Differentiator, ExactOnPolynomialsAtUnevenSteps) {
  const std::vector<double> t = unevenTimes(300, 0.002, 0.5, 3);
  auto f = [](double x) { return 0.3 - 1.2 * x + 2.5 * x * x - 4.0 * x * x * x + 3.0 * x * x * x * x; };
  auto df = [](double x) { return -1.2 + 5.0 * x - 12.0 * x * x + 12.0 * x * x * x; };
  auto d2f = [](double x) { return 5.0 - 24.0 * x + 36.0 * x * x; };
  std::vector<double> x(t.size());
  for (size_t i = 0; i < t.size(); ++i) x[i] = f(t[i]);
  for (size_t i : {0ul, 7ul, 150ul, 299ul}) {  // edges (one-sided windows) too
    const LocalWeights lw = localPolynomialWeights(t, i, 0.03, 4);
    double v[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (size_t j = lw.lo; j <= lw.hi; ++j) v[k] += lw.w[k][j - lw.lo] * x[j];
    EXPECT_NEAR(v[0], f(t[i]), 1e-9) << i;
    EXPECT_NEAR(v[1], df(t[i]), 1e-7) << i;
    EXPECT_NEAR(v[2], d2f(t[i]), 1e-5) << i;
  }
}

// A unit double integrator θ̈ = τ(t), integrated exactly between uneven samples.
struct Integrated {
  std::vector<double> t, theta, omega, tau;
};
Integrated integrate(TorqueTiming timing, unsigned seed) {
  Integrated s;
  s.t = unevenTimes(400, 0.005, 0.4, seed);
  std::mt19937 rng(seed + 1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (size_t i = 0; i < s.t.size(); ++i) s.tau.push_back(3.0 * std::sin(7.0 * s.t[i]) + n(rng));
  double th = 0.1, om = -0.2;
  for (size_t i = 0; i < s.t.size(); ++i) {
    s.theta.push_back(th);
    s.omega.push_back(om);
    if (i + 1 == s.t.size()) break;
    const double d = s.t[i + 1] - s.t[i];
    if (timing == TorqueTiming::kZoh) {
      th += om * d + 0.5 * s.tau[i] * d * d;
      om += s.tau[i] * d;
    } else {  // torque linear between samples
      th += om * d + d * d * (s.tau[i] / 3.0 + s.tau[i + 1] / 6.0);
      om += 0.5 * d * (s.tau[i] + s.tau[i + 1]);
    }
  }
  return s;
}

TEST(Differentiator, AccelerationEqualsKernelFilteredTorque) {
  for (TorqueTiming timing : {TorqueTiming::kZoh, TorqueTiming::kSample}) {
    const Integrated s = integrate(timing, 11);
    for (size_t i = 30; i < 370; i += 17) {
      const LocalWeights lw = localPolynomialWeights(s.t, i, 0.04, 4);
      double from_angles = 0.0, from_rates = 0.0;
      for (size_t j = lw.lo; j <= lw.hi; ++j) {
        from_angles += lw.w[2][j - lw.lo] * s.theta[j];
        from_rates += lw.w[1][j - lw.lo] * s.omega[j];
      }
      EXPECT_NEAR(from_angles, kernelTorque(s.t, s.tau, timing, i, lw, 2), 1e-8) << timingName(timing);
      EXPECT_NEAR(from_rates, kernelTorque(s.t, s.tau, timing, i, lw, 1), 1e-8) << timingName(timing);
      // Reading the torque with the other timing is measurably wrong.
      const TorqueTiming other = timing == TorqueTiming::kZoh ? TorqueTiming::kSample : TorqueTiming::kZoh;
      EXPECT_GT(std::fabs(from_angles - kernelTorque(s.t, s.tau, other, i, lw, 2)), 1e-4);
    }
  }
}

TEST(Differentiator, RejectsOutliersAndEstimatesNoise) {
  MotionLog log;
  log.source = "synthetic";
  log.t = unevenTimes(4000, 0.005, 0.3, 5);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_int_distribution<int> pick(0, 3999);
  for (double t : log.t) {
    log.theta1.push_back(0.05 * std::sin(3 * t) + noise(rng));
    log.theta2.push_back(-0.03 * std::sin(5 * t) + noise(rng));
    log.tau1.push_back(0.0);
    log.tau2.push_back(0.0);
  }
  std::vector<uint8_t> glitch(4000, 0);
  for (int k = 0; k < 40; ++k) {
    const int i = pick(rng);
    glitch[i] = 1;
    log.theta1[i] += (k % 2 ? 1 : -1) * 0.05;
  }
  log.line.assign(4000, 0);
  const SmoothedLog s = smoothLog(log, {});
  size_t found = 0, false_pos = 0;
  for (size_t i = 0; i < 4000; ++i) {
    if (glitch[i] && s.outlier[i]) ++found;
    if (!glitch[i] && s.outlier[i]) ++false_pos;
  }
  const size_t injected = static_cast<size_t>(std::count(glitch.begin(), glitch.end(), 1));
  EXPECT_EQ(found, injected);
  EXPECT_LE(false_pos, 4u);
  EXPECT_NEAR(s.angle_noise[0], 0.002, 0.0002);
  EXPECT_NEAR(s.angle_noise[1], 0.002, 0.0002);
  // The smoothed angle ignores the glitches.
  // A leaked glitch would add about 0.05 rad times its weight (0.1-0.3) to its neighbours.
  double worst = 0, ss = 0;
  for (size_t i = 200; i < 3800; ++i) {
    const double e = s.theta[0][i] - 0.05 * std::sin(3 * log.t[i]);
    worst = std::max(worst, std::fabs(e));
    ss += e * e;
  }
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(std::sqrt(ss / 3600), 0.0012);
}

}  // namespace
}  // namespace biped::identify
