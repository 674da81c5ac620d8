#include "biped/identify/differentiator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "biped/io/csv.h"
#include "biped/core/error.h"

namespace biped::identify {

LocalWeights localPolynomialWeights(const std::vector<double>& t, size_t i, double H, int degree,
                                    const std::vector<uint8_t>* rejected) {
  const size_t n = t.size();
  const double tol = 1e-9 * H;
  LocalWeights lw;
  size_t lo = i, hi = i;
  while (lo > 0 && t[i] - t[lo - 1] <= H + tol) --lo;
  while (hi + 1 < n && t[hi + 1] - t[i] <= H + tol) ++hi;
  // Near the ends of a log the window is one-sided: widen it to enough samples for the
  // fit (such rows are marked incomplete and left out of the equation-error fit).
  const size_t need = static_cast<size_t>(degree) + 2;
  while (hi - lo + 1 < need && (lo > 0 || hi + 1 < n)) {
    if (lo == 0) ++hi;
    else if (hi + 1 == n) --lo;
    else if (t[i] - t[lo - 1] < t[hi + 1] - t[i]) --lo;
    else ++hi;
  }
  const double Hw = std::max({H, t[i] - t[lo], t[hi] - t[i]});
  lw.lo = lo;
  lw.hi = hi;
  const int m = degree + 1;
  const size_t len = hi - lo + 1;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(len), m);
  Eigen::VectorXd wt(static_cast<Eigen::Index>(len));
  int used = 0;
  for (size_t j = lo; j <= hi; ++j) {
    const auto r = static_cast<Eigen::Index>(j - lo);
    const double u = (t[j] - t[i]) / Hw;
    double p = 1.0;
    for (int k = 0; k < m; ++k, p *= u) A(r, k) = p;
    wt(r) = (rejected && (*rejected)[j]) ? 0.0 : 1.0;
    used += wt(r) > 0;
  }
  if (used < m + 1 && rejected) {
    // Too many rejected samples here to fit: they are not isolated glitches; use them.
    return localPolynomialWeights(t, i, H, degree, nullptr);
  }
  if (used < m + 1)
    throw InputError("differentiator: only " + std::to_string(used) + " samples within ±" +
                     io::formatDouble(H) + " s of t = " + io::formatDouble(t[i]) +
                     " s; a degree-" + std::to_string(degree) +
                     " fit needs at least " + std::to_string(m + 1) +
                     " (widen DifferentiatorOptions::half_window_s or lower DifferentiatorOptions::degree)");
  const Eigen::MatrixXd AtW = A.transpose() * wt.asDiagonal();
  const Eigen::MatrixXd G = AtW * A;
  const Eigen::MatrixXd P = G.ldlt().solve(AtW);  // m × len: coefficients from samples
  const double scale[3] = {1.0, 1.0 / Hw, 2.0 / (Hw * Hw)};
  for (int k = 0; k < 3; ++k) {
    lw.w[k].resize(len);
    for (size_t j = 0; j < len; ++j)
      lw.w[k][j] = k < m ? P(k, static_cast<Eigen::Index>(j)) * scale[k] : 0.0;
  }
  return lw;
}

KernelPieces kernelPieces(const std::vector<double>& t, size_t i, const LocalWeights& lw, int order) {
  const std::vector<double>& w = lw.w[order];
  const size_t lo = lw.lo, hi = lw.hi;
  auto u = [&](size_t j) { return t[j] - t[i]; };
  // Kernel value at local time s on interval k (t_k ≤ s ≤ t_{k+1}), from partial sums
  // of the weights to the right (k ≥ i) or to the left (k < i) of the interval.
  KernelPieces K;
  K.a.resize(hi - lo + 1);
  K.ka.resize(hi - lo);
  K.kb.resize(hi - lo);
  for (size_t j = lo; j <= hi; ++j) K.a[j - lo] = u(j);
  double P0 = 0.0, P1 = 0.0;  // left side: prefix sums over j ≤ k
  for (size_t k = lo; k < i; ++k) {
    P0 += w[k - lo];
    P1 += w[k - lo] * u(k);
    K.ka[k - lo] = order == 2 ? P0 * u(k) - P1 : -P0;
    K.kb[k - lo] = order == 2 ? P0 * u(k + 1) - P1 : -P0;
  }
  double S0 = 0.0, S1 = 0.0;  // right side: suffix sums over j ≥ k + 1
  for (size_t k = hi; k-- > i;) {
    S0 += w[k + 1 - lo];
    S1 += w[k + 1 - lo] * u(k + 1);
    K.ka[k - lo] = order == 2 ? S1 - S0 * u(k) : S0;
    K.kb[k - lo] = order == 2 ? S1 - S0 * u(k + 1) : S0;
  }
  return K;
}

double kernelTorque(const std::vector<double>& t, const std::vector<double>& tau,
                    TorqueTiming timing, size_t i, const LocalWeights& lw, int order) {
  double v = 0.0;
  kernelIntegral(kernelPieces(t, i, lw, order), rowSignal(t, tau, timing == TorqueTiming::kSample), t[i],
                 0.0, &v, nullptr);
  return v;
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  return v[m];
}

double apply(const std::vector<double>& w, const std::vector<double>& x, size_t lo) {
  double s = 0.0;
  for (size_t j = 0; j < w.size(); ++j) s += w[j] * x[lo + j];
  return s;
}

double norm(const std::vector<double>& w) {
  double s = 0.0;
  for (double v : w) s += v * v;
  return std::sqrt(s);
}

// Standardized residuals of x against its local fit, and their robust scale.
struct Residuals {
  std::vector<double> z;  // residual / sqrt(1 − leverage) (or the prediction variance)
  double sigma = 0.0;
};

Residuals residuals(const std::vector<double>& x, const std::vector<LocalWeights>& W,
                    const std::vector<uint8_t>& rejected) {
  Residuals r;
  const size_t n = x.size();
  r.z.resize(n);
  std::vector<double> kept;
  double rms = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const LocalWeights& lw = W[i];
    const double fit = apply(lw.w[0], x, lw.lo);
    const double h = lw.w[0][i - lw.lo];
    const double var = rejected[i] ? 1.0 + std::pow(norm(lw.w[0]), 2) : std::max(1e-6, 1.0 - h);
    r.z[i] = (x[i] - fit) / std::sqrt(var);
    if (!rejected[i]) kept.push_back(std::fabs(r.z[i]));
    rms += x[i] * x[i];
  }
  r.sigma = std::max(1.4826 * median(kept), 1e-12 * (1.0 + std::sqrt(rms / n)));
  return r;
}

// The local fits of every row; after a rejection pass only those whose window saw a
// change are fitted again.
class LocalFits {
 public:
  LocalFits(const std::vector<double>& t, const DifferentiatorOptions& o) : t_(t), o_(o), W(t.size()) {}
  void update(const std::vector<uint8_t>& rejected) {
    for (size_t i = 0; i < W.size(); ++i) {
      if (!before_.empty()) {
        bool changed = false;
        for (size_t j = W[i].lo; j <= W[i].hi && !changed; ++j) changed = before_[j] != rejected[j];
        if (!changed) continue;
      }
      W[i] = localPolynomialWeights(t_, i, o_.half_window_s, o_.degree, &rejected);
    }
    before_ = rejected;
  }

 private:
  const std::vector<double>& t_;
  const DifferentiatorOptions& o_;
  std::vector<uint8_t> before_;

 public:
  std::vector<LocalWeights> W;
};

// The next pass's rejections: rows whose robust z-score on any channel exceeds
// outlier_z, the largest within ±2 rows only, at most 5 % of the rows.
std::vector<uint8_t> nextRejected(const std::vector<const std::vector<double>*>& channels, const LocalFits& fits,
                                  const std::vector<uint8_t>& rejected, double outlier_z,
                                  std::vector<double>& sigma) {
  const size_t n = rejected.size();
  std::vector<uint8_t> next(n, 0);
  std::vector<double> worst(n, 0.0);
  for (size_t c = 0; c < channels.size(); ++c) {
    const Residuals r = residuals(*channels[c], fits.W, rejected);
    sigma[c] = r.sigma;
    for (size_t i = 0; i < n; ++i) {
      const double z = std::fabs(r.z[i]) / r.sigma;
      worst[i] = std::max(worst[i], z);
      if (z > outlier_z) next[i] = 1;
    }
  }
  // A glitch raises its neighbours' residuals too (they were fitted with it): flag
  // only the largest within ±2 rows; the next pass, without it, judges the others.
  for (size_t i = 0; i < n; ++i) {
    if (!next[i]) continue;
    for (size_t j = i >= 2 ? i - 2 : 0; j <= std::min(n - 1, i + 2); ++j)
      if (j != i && worst[j] > worst[i]) next[i] = 0;
  }
  // Already rejected samples stay rejected while they still stand out.
  for (size_t i = 0; i < n; ++i)
    if (rejected[i] && worst[i] > outlier_z) next[i] = 1;
  // At most 5 % of the rows: beyond that it is not outliers but a bad window or model.
  size_t count = std::count(next.begin(), next.end(), 1);
  const size_t cap = n / 20;
  if (count > cap) {
    std::vector<double> z = worst;
    std::nth_element(z.begin(), z.begin() + static_cast<long>(n - cap - 1), z.end());
    const double cut = z[n - cap - 1];
    for (size_t i = 0; i < n; ++i) next[i] = worst[i] > cut && next[i];
  }
  return next;
}

// θ̂, ω̂, α̂ (from the angles, or ω̂ and α̂ from the rates), their kernels and where the
// window is complete, at every row.
void estimates(const MotionLog& log, const std::vector<LocalWeights>& W, const DifferentiatorOptions& o,
               SmoothedLog& out) {
  const size_t n = log.size();
  const std::vector<double>& t = log.t;
  const std::vector<double>* th[2] = {&log.theta1, &log.theta2};
  const std::vector<double>* om[2] = {&log.omega1, &log.omega2};
  for (int j = 0; j < 2; ++j) {
    out.theta[j].resize(n);
    out.omega[j].resize(n);
    out.alpha[j].resize(n);
    out.omega_from_angles[j].resize(n);
  }
  out.kernel.resize(n);
  out.complete.resize(n);
  const double tol = 1e-9 * o.half_window_s;
  for (size_t i = 0; i < n; ++i) {
    const LocalWeights& lw = W[i];
    for (int j = 0; j < 2; ++j) {
      out.theta[j][i] = apply(lw.w[0], *th[j], lw.lo);
      out.omega_from_angles[j][i] = apply(lw.w[1], *th[j], lw.lo);
      if (out.rates_used) {
        out.omega[j][i] = apply(lw.w[0], *om[j], lw.lo);
        out.alpha[j][i] = apply(lw.w[1], *om[j], lw.lo);
      } else {
        out.omega[j][i] = apply(lw.w[1], *th[j], lw.lo);
        out.alpha[j][i] = apply(lw.w[2], *th[j], lw.lo);
      }
    }
    out.kernel[i] = kernelPieces(t, i, lw, out.rates_used ? 1 : 2);
    out.complete[i] = t[i] - t.front() >= o.half_window_s - tol && t.back() - t[i] >= o.half_window_s - tol;
  }
}

}  // namespace

SmoothedLog smoothLog(const MotionLog& log, const DifferentiatorOptions& o) {
  if (o.degree < 2) throw InputError("DifferentiatorOptions::degree must be at least 2");
  if (!(o.half_window_s > 0)) throw InputError("DifferentiatorOptions::half_window_s must be > 0 s");
  const size_t n = log.size();
  const bool have_rates = log.hasVelocities() && o.use_rates != RateUse::kAngles;
  const std::vector<const std::vector<double>*> channels =
      have_rates ? std::vector<const std::vector<double>*>{&log.theta1, &log.theta2, &log.omega1,
                                                           &log.omega2}
                 : std::vector<const std::vector<double>*>{&log.theta1, &log.theta2};

  SmoothedLog out;
  std::vector<uint8_t> rejected(n, 0);
  LocalFits fits(log.t, o);
  fits.update(rejected);
  const std::vector<LocalWeights>& W = fits.W;
  std::vector<double> sigma(channels.size(), 0.0);
  const int passes = o.outlier_z > 0 ? std::max(1, o.outlier_passes) : 0;
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<uint8_t> next = nextRejected(channels, fits, rejected, o.outlier_z, sigma);
    if (next == rejected) break;
    rejected = next;
    fits.update(rejected);
  }
  if (passes == 0)
    for (size_t c = 0; c < channels.size(); ++c) sigma[c] = residuals(*channels[c], W, rejected).sigma;
  // The noise scale after the last refit.
  for (size_t c = 0; c < channels.size(); ++c) sigma[c] = residuals(*channels[c], W, rejected).sigma;
  out.outlier = rejected;
  out.outliers = static_cast<size_t>(std::count(rejected.begin(), rejected.end(), 1));
  out.angle_noise[0] = sigma[0];
  out.angle_noise[1] = sigma[1];
  if (have_rates) {
    out.rate_noise[0] = sigma[2];
    out.rate_noise[1] = sigma[3];
  }

  // Which path gives the quieter acceleration: σ_θ ||w2|| from angles, σ_ω ||w1|| from rates.
  if (have_rates) {
    double via_angles = 0, via_rates = 0;
    const size_t mid = n / 2;
    for (int j = 0; j < 2; ++j) {
      via_angles += out.angle_noise[j] * norm(W[mid].w[2]);
      via_rates += out.rate_noise[j] * norm(W[mid].w[1]);
    }
    out.rates_used = o.use_rates == RateUse::kRates || via_rates < via_angles;
  }
  estimates(log, W, o, out);
  return out;
}

}  // namespace biped::identify
