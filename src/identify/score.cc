#include "biped/identify/score.h"

#include <cmath>

#include "biped/identify/equation_error.h"
#include "biped/plant/biped_dynamics.h"

namespace biped::identify {
namespace {

// Direct form II transposed, zero initial state scaled by `zi`.
std::vector<double> lfilter(const double b[3], const double a[3], const std::vector<double>& x, const double zi[2]) {
  std::vector<double> y(x.size());
  double z1 = zi[0], z2 = zi[1];
  for (size_t n = 0; n < x.size(); ++n) {
    const double yn = b[0] * x[n] + z1;
    z1 = b[1] * x[n] - a[1] * yn + z2;
    z2 = b[2] * x[n] - a[2] * yn;
    y[n] = yn;
  }
  return y;
}

}  // namespace

std::vector<double> butterworthFiltfilt(const std::vector<double>& x, double fc, double fs) {
  // Bilinear transform with pre-warping (scipy.signal.butter(2, fc, fs=fs)).
  const double K = std::tan(M_PI * fc / fs), s2 = std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + s2 * K + K * K);
  const double b[3] = {K * K * norm, 2 * K * K * norm, K * K * norm};
  const double a[3] = {1.0, 2 * (K * K - 1) * norm, (1 - s2 * K + K * K) * norm};
  // filtfilt: odd extension by 3·max(len(a), len(b)) = 9 samples, steady-state start.
  const size_t n = x.size(), pad = std::min<size_t>(9, n > 1 ? n - 1 : 0);
  std::vector<double> ext;
  ext.reserve(n + 2 * pad);
  for (size_t i = pad; i >= 1; --i) ext.push_back(2 * x[0] - x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (size_t i = 1; i <= pad; ++i) ext.push_back(2 * x[n - 1] - x[n - 1 - i]);
  const double zi[2] = {1.0 - b[0], b[2] - a[2]};  // the state of a settled unit input
  const double z0[2] = {zi[0] * ext.front(), zi[1] * ext.front()};
  std::vector<double> y = lfilter(b, a, ext, z0);
  std::vector<double> r(y.rbegin(), y.rend());
  const double z1[2] = {zi[0] * r.front(), zi[1] * r.front()};
  y = lfilter(b, a, r, z1);
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = y[y.size() - 1 - pad - i];
  return out;
}

std::vector<double> gradient(const std::vector<double>& f, const std::vector<double>& t) {
  const size_t n = f.size();
  std::vector<double> g(n, 0.0);
  if (n < 2) return g;
  g[0] = (f[1] - f[0]) / (t[1] - t[0]);
  g[n - 1] = (f[n - 1] - f[n - 2]) / (t[n - 1] - t[n - 2]);
  for (size_t i = 1; i + 1 < n; ++i) {
    const double hm = t[i] - t[i - 1], hp = t[i + 1] - t[i];
    g[i] = (hm * hm * f[i + 1] - hp * hp * f[i - 1] + (hp * hp - hm * hm) * f[i]) / (hm * hp * (hm + hp));
  }
  return g;
}

DfkiSignals dfkiSignals(const MotionLog& log, const DfkiScoreOptions& o) {
  DfkiSignals d;
  const size_t n = log.size();
  const double fs = static_cast<double>(n - 1) / (log.t.back() - log.t.front());
  const std::vector<double>* th[2] = {&log.theta1, &log.theta2};
  const std::vector<double>* tq[2] = {&log.tau1, &log.tau2};
  for (int j = 0; j < 2; ++j) {
    d.theta[j] = butterworthFiltfilt(*th[j], o.cutoff_hz, fs);
    d.omega[j] = gradient(d.theta[j], log.t);
    d.alpha[j] = gradient(d.omega[j], log.t);
    d.tau[j] = butterworthFiltfilt(*tq[j], o.cutoff_hz, fs);
  }
  d.scored.resize(n);
  for (size_t i = 0; i < n; ++i)
    d.scored[i] = log.t[i] >= log.t.front() + o.trim_s && log.t[i] <= log.t.back() - o.trim_s;
  return d;
}

TorqueScore dfkiScore(const BipedModel& model, const MotionLog& log, const DfkiScoreOptions& o) {
  const size_t n = log.size();
  const bool known[2] = {log.tau1_known, log.tau2_known};
  const DfkiSignals sg = dfkiSignals(log, o);
  const std::vector<double>* const q = sg.theta;
  const std::vector<double>* const w = sg.omega;
  const std::vector<double>* const a = sg.alpha;
  const std::vector<double>* const tau = sg.tau;
  const TorqueSignal measured[2] = {rowSignal(log.t, tau[0], true), rowSignal(log.t, tau[1], true)};
  const double delay[2] = {model.ankle.delay, model.knee.delay};
  const auto ankle = dynamics::jointOf<double>(model.ankle);
  const auto knee = dynamics::jointOf<double>(model.knee);
  double ss[2] = {0, 0};
  TorqueScore s;
  for (size_t i = 0; i < n; ++i) {
    if (!sg.scored[i]) continue;
    const double m2 = log.trunk_mass.empty() ? model.trunk.mass : log.trunk_mass[i];
    const auto in = dynamics::inertialOf<double>(model, m2);
    double pred[2];
    dynamics::motorTorques(in, ankle, knee, q[0][i], q[1][i], w[0][i], w[1][i], a[0][i], a[1][i], pred);
    for (int j = 0; j < 2; ++j) {
      const double e = measured[j].at(log.t[i] - delay[j]) - pred[j];
      ss[j] += e * e;
    }
    ++s.samples;
  }
  double total = 0;
  int joints = 0;
  for (int j = 0; j < 2; ++j) {
    s.rmse[j] = known[j] && s.samples ? std::sqrt(ss[j] / s.samples) : std::nan("");
    if (known[j]) total += ss[j], ++joints;
  }
  s.pooled = joints && s.samples ? std::sqrt(total / (joints * s.samples)) : std::nan("");
  return s;
}

TorqueScore bipedScore(const BipedModel& model, const PreparedLog& log) {
  const TorqueRmse r = torqueRmse(model, {log}, false);
  TorqueScore s;
  s.samples = r.samples;
  double total = 0;
  int joints = 0;
  for (int j = 0; j < 2; ++j) {
    s.rmse[j] = r.joint[j];
    if (std::isfinite(r.joint[j])) total += r.joint[j] * r.joint[j], ++joints;
  }
  s.pooled = joints ? std::sqrt(total / joints) : std::nan("");
  return s;
}

TorqueScore pooled(const std::vector<TorqueScore>& scores) {
  TorqueScore out;
  double ss[2] = {0, 0}, all = 0;
  size_t n = 0;
  int joints = 0;
  for (const auto& s : scores) {
    for (int j = 0; j < 2; ++j)
      if (std::isfinite(s.rmse[j])) ss[j] += s.rmse[j] * s.rmse[j] * s.samples;
    if (std::isfinite(s.pooled)) all += s.pooled * s.pooled * s.samples;
    n += s.samples;
  }
  for (int j = 0; j < 2; ++j) out.rmse[j] = n && ss[j] > 0 ? std::sqrt(ss[j] / n) : std::nan("");
  for (int j = 0; j < 2; ++j) joints += std::isfinite(out.rmse[j]);
  out.pooled = n ? std::sqrt(all / n) : std::nan("");
  out.samples = n;
  (void)joints;
  return out;
}

std::vector<HoldoutScore> scoreModels(const std::vector<std::pair<std::string, BipedModel>>& models,
                                      const std::vector<MotionLog>& logs) {
  std::vector<HoldoutScore> rows;
  if (models.empty()) return rows;
  std::vector<PreparedLog> prepared;
  for (const auto& L : logs) prepared.push_back(prepareLog(L, models.front().second, DifferentiatorOptions{}));
  for (const auto& [name, m] : models) {
    HoldoutScore h;
    h.model = name;
    std::vector<TorqueScore> b, d;
    for (size_t i = 0; i < logs.size(); ++i) {
      b.push_back(bipedScore(m, prepared[i]));
      d.push_back(dfkiScore(m, logs[i]));
    }
    h.biped = pooled(b);
    h.dfki = pooled(d);
    rows.push_back(h);
  }
  return rows;
}

}  // namespace biped::identify
