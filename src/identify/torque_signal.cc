#include "biped/identify/torque_signal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace biped::identify {

size_t TorqueSignal::segment(double t) const {
  const auto it = std::upper_bound(knot.begin(), knot.end(), t);
  return it == knot.begin() ? 0 : static_cast<size_t>(it - knot.begin()) - 1;
}

double TorqueSignal::at(double t) const {
  if (knot.empty()) return 0.0;
  if (t <= knot.front()) return value.front();
  const size_t k = segment(t);
  if (!linear || k + 1 >= knot.size()) return value[k];
  const double f = (t - knot[k]) / (knot[k + 1] - knot[k]);
  return value[k] + f * (value[k + 1] - value[k]);
}

TorqueSignal rowSignal(const std::vector<double>& t, const std::vector<double>& tau, bool linear) {
  TorqueSignal s;
  s.linear = linear;
  s.knot = t;
  s.value = tau;
  return s;
}

HeldCommandClock findHeldCommandClock(const std::vector<double>& t,
                                      const std::vector<const std::vector<double>*>& columns,
                                      double rate_hz) {
  HeldCommandClock c;
  c.period_s = 1.0 / rate_hz;
  const double T = c.period_s;
  const size_t n = t.size();
  // Score of each phase bin: +1 for a changed pair with no controller instant between
  // (impossible for a held command), +0.01 for an unchanged pair with one (a command
  // can repeat, e.g. at the torque limit, so this only breaks ties).
  constexpr int M = 4000;
  std::vector<double> diff(M + 1, 0.0);
  auto addCircular = [&](double from, double len, double w) {  // phases in (from, from + len]
    if (len >= T) {
      diff[0] += w;
      diff[M] -= w;
      return;
    }
    const double a = std::fmod(std::fmod(from, T) + T, T);
    int lo = static_cast<int>(std::floor(a / T * M)), hi = static_cast<int>(std::floor((a + len) / T * M));
    lo = std::min(lo, M - 1);
    if (hi < M) {
      diff[lo] += w;
      diff[hi + 1 > M ? M : hi + 1] -= w;
    } else {
      diff[lo] += w;
      diff[M] -= w;
      diff[0] += w;
      diff[std::min(hi - M + 1, M)] -= w;
    }
  };
  size_t changes = 0;
  for (size_t i = 0; i + 1 < n; ++i) {
    bool changed = false;
    for (const auto* col : columns) changed = changed || (*col)[i + 1] != (*col)[i];
    const double g = t[i + 1] - t[i];
    if (changed) {
      ++changes;
      // Violation everywhere except where an instant lies in (t_i, t_i+1].
      diff[0] += 1.0;
      diff[M] -= 1.0;
      addCircular(t[i], g, -1.0);
    } else {
      addCircular(t[i], g, 0.01);
    }
  }
  std::vector<double> score(M);
  double acc = 0.0;
  for (int m = 0; m < M; ++m) score[m] = (acc += diff[m]);
  const double best = *std::min_element(score.begin(), score.end());
  // The centre of the longest circular run of best bins.
  int best_len = 0, best_start = 0;
  for (int m = 0; m < M; ++m) {
    if (score[m] > best + 1e-9 || (m > 0 && score[m - 1] <= best + 1e-9)) continue;
    int len = 0;
    while (len < M && score[(m + len) % M] <= best + 1e-9) ++len;
    if (len > best_len) best_len = len, best_start = m;
  }
  if (best_len == 0) best_len = 1;
  c.phase_s = std::fmod((best_start + 0.5 * best_len) / M * T, T);
  // Count what the chosen clock leaves unexplained.
  for (size_t i = 0; i + 1 < n; ++i) {
    bool changed = false;
    for (const auto* col : columns) changed = changed || (*col)[i + 1] != (*col)[i];
    if (!changed) continue;
    const double k = std::floor((t[i] - c.phase_s) / T) + 1.0;  // first instant after t_i
    if (c.phase_s + k * T > t[i + 1]) ++c.switches_unexplained;
  }
  (void)changes;
  return c;
}

TorqueSignal heldSampledSignal(const std::vector<double>& t, const std::vector<double>& tau,
                               const HeldCommandClock& c) {
  TorqueSignal s;
  s.linear = false;
  const double T = c.period_s;
  const size_t n = t.size();
  if (n == 0) return s;
  const long k0 = static_cast<long>(std::floor((t.front() - c.phase_s) / T));
  const long k1 = static_cast<long>(std::floor((t.back() - c.phase_s) / T));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> cmd(static_cast<size_t>(k1 - k0 + 1), nan);
  for (size_t i = 0; i < n; ++i) {
    const long k = static_cast<long>(std::floor((t[i] - c.phase_s) / T));
    const size_t slot = static_cast<size_t>(std::clamp(k, k0, k1) - k0);
    if (std::isnan(cmd[slot])) cmd[slot] = tau[i];
  }
  s.unseen.assign(cmd.size(), 0);
  for (size_t k = 0; k < cmd.size(); ++k) s.unseen[k] = std::isnan(cmd[k]);
  // The prior of a command no row saw. A controller's command is a smooth part (its
  // feedback on the motion, its excitation) plus the white part its own sensor noise
  // puts in, which no neighbour predicts: the line through the two neighbours carries
  // half of each neighbour's white part into the prediction (spread √1.5 × the white
  // part's) and, through the previous command, a part the motion already responded
  // to. The mean of the seen commands within ±m instants averages the white parts
  // away (spread √(1 + 1/2m) ×) as long as the smooth part is flat there. m is the
  // half-width whose leave-one-out prediction of the seen commands has the least
  // robust spread (m = 1 is the line through the neighbours), and that spread is the
  // prior's width: it is measured on the same kind of prediction.
  const auto seen = [&](long q) { return q >= 0 && q < static_cast<long>(cmd.size()) && !std::isnan(cmd[q]); };
  auto localMean = [&](long k, int m, bool both_sides) {
    double sum = 0.0;
    int left = 0, right = 0;
    for (long q = k - m; q <= k + m; ++q)
      if (q != k && seen(q)) sum += cmd[q], (q < k ? left : right) += 1;
    if (left + right == 0 || (both_sides && (left == 0 || right == 0))) return std::numeric_limits<double>::quiet_NaN();
    return sum / (left + right);
  };
  constexpr int kHalfWidths[] = {1, 2, 3, 4, 6, 8, 12, 16};
  s.unseen_window = 1;
  {
    double best = std::numeric_limits<double>::infinity();
    for (int m : kHalfWidths) {
      std::vector<double> d;
      for (long k = 1; k + 1 < static_cast<long>(cmd.size()); ++k) {
        // Seen commands with both neighbours seen (as an unseen one has), m = 1 the line.
        if (!seen(k) || !seen(k - 1) || !seen(k + 1)) continue;
        const double mean = localMean(k, m, true);
        if (!std::isnan(mean)) d.push_back(std::fabs(cmd[k] - mean));
      }
      if (d.size() < 8) continue;
      std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
      const double spread = 1.4826 * d[d.size() / 2];
      if (spread < best * (1 - 1e-12)) best = spread, s.unseen_window = m;
    }
    if (std::isfinite(best)) s.unseen_sigma = best;
  }
  // Commands no row saw: that local mean where it has seen commands on both sides,
  // else linear between the neighbouring seen ones.
  std::vector<double> prior(cmd.size(), std::numeric_limits<double>::quiet_NaN());
  for (long k = 0; k < static_cast<long>(cmd.size()); ++k)
    if (s.unseen[k]) prior[k] = localMean(k, s.unseen_window, true);
  size_t prev = cmd.size();
  for (size_t k = 0; k < cmd.size(); ++k) {
    if (std::isnan(cmd[k])) continue;
    if (prev == cmd.size()) {
      for (size_t q = 0; q < k; ++q) cmd[q] = cmd[k];
    } else {
      for (size_t q = prev + 1; q < k; ++q)
        cmd[q] = cmd[prev] + (cmd[k] - cmd[prev]) * double(q - prev) / double(k - prev);
    }
    prev = k;
  }
  for (size_t q = prev + 1; q < cmd.size(); ++q) cmd[q] = cmd[prev];
  for (size_t k = 0; k < cmd.size(); ++k)
    if (!std::isnan(prior[k])) cmd[k] = prior[k];
  for (size_t k = 0; k < cmd.size(); ++k) {
    s.knot.push_back(c.phase_s + static_cast<double>(k0 + static_cast<long>(k)) * T);
    s.value.push_back(cmd[k]);
  }
  return s;
}

void kernelIntegral(const KernelPieces& K, const TorqueSignal& sig, double t0, double d, double* value,
                    double* derivative) {
  double F = 0.0, dF = 0.0;
  const size_t np = K.ka.size();
  if (np == 0 || sig.knot.empty()) {
    *value = 0.0;
    if (derivative) *derivative = 0.0;
    return;
  }
  const double shift = t0 - d;  // absolute signal time = s + shift
  size_t j = sig.segment(K.a.front() + shift);  // knot index of the current sub-piece
  // Before the first knot the signal is flat up to that knot. Once a piece has ended on
  // it, it stays behind: lo = knot0 − shift, and lo + shift can round below knot0 again,
  // which re-took the same empty piece for ever (uneven_study.sh 20 0.01, seed 5 (a)).
  bool before = K.a.front() + shift < sig.knot[0];
  for (size_t p = 0; p < np; ++p) {
    const double a = K.a[p], b = K.a[p + 1];
    if (!(b > a)) continue;
    const double slopeK = (K.kb[p] - K.ka[p]) / (b - a);
    auto Kat = [&](double s) { return K.ka[p] + slopeK * (s - a); };
    double lo = a;
    while (true) {
      // Next knot strictly inside (lo, b] in local time.
      while (j + 1 < sig.knot.size() && sig.knot[j + 1] - shift <= lo) ++j;
      before = before && lo + shift < sig.knot[0];
      const size_t nx = before ? 0 : j + 1;
      const bool has_next = nx < sig.knot.size() && sig.knot[nx] - shift < b;
      const double hi = has_next ? sig.knot[nx] - shift : b;
      const double Kp = Kat(lo), Kq = Kat(hi), h = hi - lo;
      double tp, tq, slope = 0.0;
      if (sig.linear && !before && j + 1 < sig.knot.size()) {
        slope = (sig.value[j + 1] - sig.value[j]) / (sig.knot[j + 1] - sig.knot[j]);
        tp = sig.value[j] + slope * (lo + shift - sig.knot[j]);
        tq = sig.value[j] + slope * (hi + shift - sig.knot[j]);
      } else {
        tp = tq = sig.at(0.5 * (lo + hi) + shift);
      }
      F += h * (Kp * tp / 3 + Kp * tq / 6 + Kq * tp / 6 + Kq * tq / 3);
      if (derivative) {
        if (sig.linear) dF -= slope * h * 0.5 * (Kp + Kq);
        else if (has_next && !before) dF -= (sig.value[j + 1] - sig.value[j]) * Kq;  // the jump at hi
      }
      if (!has_next) break;
      lo = hi;
      if (before) before = false;  // the piece ended on the first knot (j stays 0)
      else ++j;
    }
  }
  *value = F;
  if (derivative) *derivative = dF;
}

}  // namespace biped::identify
