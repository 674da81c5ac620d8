#include "biped/identify/validation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace biped::identify {
namespace {

std::string fmt(double v, const char* f = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Mean-removed copy of x with NaN kept where x has none.
std::vector<double> centred(const std::vector<double>& x) {
  double s = 0;
  size_t n = 0;
  for (double v : x)
    if (std::isfinite(v)) s += v, ++n;
  const double m = n ? s / n : 0.0;
  std::vector<double> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = std::isfinite(x[i]) ? x[i] - m : x[i];
  return y;
}

// Σ a(t) b(t − k) over rows where both exist.
double lagged(const std::vector<double>& a, const std::vector<double>& b, int k) {
  double s = 0;
  const long n = static_cast<long>(a.size());
  for (long t = std::max(0L, static_cast<long>(k)); t < n && t - k < n; ++t) {
    const double x = a[t], y = b[t - k];
    if (std::isfinite(x) && std::isfinite(y)) s += x * y;
  }
  return s;
}

}  // namespace

double normalQuantile(double p) {
  // Bisection on Φ(x) = erfc(−x/√2)/2: plenty for thresholds.
  double lo = -40, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double chiSquareQuantile(double p, int k) {
  const double z = normalQuantile(p), a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

namespace {

// The whiteness test of one channel's (centred) residuals: autocorrelation at lags
// 0..M and the portmanteau statistic N Σ r(k)², k = 1..M.
ResidualTest whiteness(const ResidualSeries& s, size_t c, const std::vector<double>& e, int M, double limit,
                       double z99, Validation& v) {
  ResidualTest t;
  t.log = s.log;
  t.channel = s.channels[c];
  for (double x : e) t.samples += std::isfinite(x);
  const double N = static_cast<double>(t.samples);
  const double r0 = lagged(e, e, 0);
  t.band = z99 / std::sqrt(N);
  t.r.assign(M + 1, 0.0);
  double q = 0, worst = -1;
  for (int k = 0; k <= M; ++k) {
    t.r[k] = r0 > 0 ? lagged(e, e, k) / r0 : 0.0;
    if (k == 0) continue;
    q += t.r[k] * t.r[k];
    if (std::fabs(t.r[k]) > worst) worst = std::fabs(t.r[k]), t.worst_lag = k;
  }
  t.statistic = N * q;
  t.limit = limit;
  t.passed = t.statistic <= limit;
  if (!t.passed)
    v.findings.push_back("residuals of " + t.channel + " (" + t.log + ") are not white: r = " +
                         fmt(t.r[t.worst_lag], "%.2f") + " at lag " + std::to_string(t.worst_lag) +
                         " rows (99 % band +-" + fmt(t.band, "%.2g") + "), portmanteau " +
                         fmt(t.statistic, "%.4g") + " > " + fmt(limit, "%.4g") +
                         ": the model leaves structure in the motion");
  return t;
}

// Joint test over lags 1..M: ζ = N R̂ᵀ (λ R_u)⁻¹ R̂, with φ(t) = (u(t−1), ..., u(t−M)).
double crossStatistic(const std::vector<double>& e, const std::vector<double>& u, int M) {
  Eigen::MatrixXd Ru = Eigen::MatrixXd::Zero(M, M);
  Eigen::VectorXd R = Eigen::VectorXd::Zero(M);
  Eigen::VectorXd phi(M);
  double lambda = 0;
  size_t n = 0;
  for (size_t tt = static_cast<size_t>(M); tt < e.size(); ++tt) {
    if (!std::isfinite(e[tt])) continue;
    bool ok = true;
    for (int k = 1; k <= M && ok; ++k) {
      phi[k - 1] = u[tt - k];
      ok = std::isfinite(phi[k - 1]);
    }
    if (!ok) continue;
    Ru.noalias() += phi * phi.transpose();
    R += e[tt] * phi;
    lambda += e[tt] * e[tt];
    ++n;
  }
  if (!(n > static_cast<size_t>(2 * M) && lambda > 0 && Ru.trace() > 0)) return 0.0;
  const double nn = static_cast<double>(n);
  Ru /= nn;
  R /= nn;
  lambda /= nn;
  Ru.diagonal().array() += 1e-12 * Ru.trace() / M;
  return nn * R.dot(Ru.ldlt().solve(R)) / lambda;
}

// The cross-correlation test of a channel's residuals `e` with the (centred) input u.
CrossTest crossTest(const ResidualTest& t, const std::string& input, const std::vector<double>& e,
                    const std::vector<double>& u, int M, double limit, Validation& v) {
  CrossTest x;
  x.input = input;
  const double r0 = lagged(e, e, 0);
  const double uu = lagged(u, u, 0);
  x.r.assign(2 * M + 1, 0.0);
  double worst_x = -1;
  for (int k = -M; k <= M; ++k) {
    x.r[k + M] = (r0 > 0 && uu > 0) ? lagged(e, u, k) / std::sqrt(r0 * uu) : 0.0;
    if (k >= 1 && std::fabs(x.r[k + M]) > worst_x) worst_x = std::fabs(x.r[k + M]), x.worst_lag = k;
  }
  x.statistic = crossStatistic(e, u, M);
  x.limit = limit;
  x.passed = x.statistic <= limit;
  if (!x.passed)
    v.findings.push_back("residuals of " + t.channel + " (" + t.log + ") correlate with " + x.input +
                         " at lag +" + std::to_string(x.worst_lag) + " rows (r = " +
                         fmt(x.r[x.worst_lag + M], "%.2f") + ", 99 % band +-" + fmt(t.band, "%.2g") +
                         "; joint test " + fmt(x.statistic, "%.4g") + " > " + fmt(limit, "%.4g") +
                         "): the torque acts later or otherwise than the model says (an unmodelled delay?)");
  return x;
}

}  // namespace

Validation validateResiduals(const std::vector<ResidualSeries>& series, int max_lag) {
  Validation v;
  size_t ntests = 0, shortest = 0;
  for (const auto& s : series) {
    for (const auto& e : s.e) {
      size_t n = 0;
      for (double x : e) n += std::isfinite(x);
      shortest = shortest == 0 ? n : std::min(shortest, n);
      ntests += 1 + s.u.size();
    }
  }
  if (ntests == 0 || shortest < 50) return v;
  v.done = true;
  v.max_lag = max_lag > 0 ? max_lag : static_cast<int>(std::min<size_t>(25, shortest / 20));
  const int M = std::max(1, v.max_lag);
  const double per_test = v.level / static_cast<double>(ntests);
  const double limit = chiSquareQuantile(1.0 - per_test, M);
  const double z99 = normalQuantile(0.995);
  for (const auto& s : series) {
    std::vector<std::vector<double>> u;
    for (const auto& x : s.u) u.push_back(centred(x));
    for (size_t c = 0; c < s.e.size(); ++c) {
      const std::vector<double> e = centred(s.e[c]);
      ResidualTest t = whiteness(s, c, e, M, limit, z99, v);
      for (size_t i = 0; i < u.size(); ++i) {
        CrossTest x = crossTest(t, s.inputs[i], e, u[i], M, limit, v);
        v.passed = v.passed && x.passed;
        t.cross.push_back(x);
      }
      v.passed = v.passed && t.passed;
      v.tests.push_back(std::move(t));
    }
  }
  return v;
}

}  // namespace biped::identify
