#pragma once
// Multiple shooting through the closed-form twin (internal to output error): the
// segments of the logs and the RK4 integration of one segment, templated on the
// scalar (double, or a Ceres Jet for the fit's derivatives).
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "biped/identify/fit_parameters.h"
#include "biped/identify/prepared_log.h"

namespace biped::identify::shooting {

// A command of a held_sampled log that no row saw, fitted as a nuisance parameter.
struct FreeCommand {
  int joint = 0;
  size_t knot = 0;   // in the joint's TorqueSignal
  size_t index = 0;  // into the problem's storage of free commands
};

// The measurements of one segment, rows first..last of a log.
struct Segment {
  const PreparedLog* log = nullptr;
  const TorqueSignal* torque[2] = {nullptr, nullptr};  // the log's, or a fit's (unseen commands filled)
  std::vector<FreeCommand> free;  // unseen commands acting within the segment
  size_t first = 0, last = 0;
  int channels = 2;           // 2 (angles) or 4 (angles and rates)
  double inv_sigma[4] = {1, 1, 1, 1};
  bool linked = false;        // continuity residual against the next segment's state
  bool owns_last = false;     // the log's final segment measures its last row too
  size_t rows() const { return last - first + 1; }
  size_t stop() const { return owns_last ? last + 1 : last; }  // measured rows: first..stop−1
  int residuals() const {
    return static_cast<int>(stop() - first) * channels + (linked ? 4 : 0);
  }
};

template <typename T>
void rhs(const ModelT<T>& mt, const T* x, const T& tau1, const T& tau2, T* dx) {
  T acc[2];
  dynamics::accelerations(mt.in, mt.ankle, mt.knee, x[0], x[1], x[2], x[3], tau1, tau2, acc);
  dx[0] = x[2];
  dx[1] = x[3];
  dx[2] = acc[0];
  dx[3] = acc[1];
}

inline double scalar(double v) { return v; }
template <typename J>
double scalar(const J& v) {
  return v.a;
}

// The torque of a joint at time t (scalar T) for its signal read `delay` late. A held
// signal is evaluated only inside intervals without a switch (at their midpoints), so
// it is a constant there; a linear one carries its slope into the delay's derivative.
template <typename T>
T torqueAt(const TorqueSignal& g, const T& t, const T& delay) {
  const T u = t - delay;
  const double ud = scalar(u);
  if (g.knot.empty()) return T(0.0);
  if (!g.linear || ud <= g.knot.front() || ud >= g.knot.back()) return T(g.at(ud));
  const size_t k = g.segment(ud);
  const double slope = (g.value[k + 1] - g.value[k]) / (g.knot[k + 1] - g.knot[k]);
  return T(g.value[k]) + T(slope) * (u - T(g.knot[k]));
}

// Integrates the segment from x0 with the model for parameters `par`, calling
// emit(row, x) at every row (the first with x0 itself). Each row interval is cut where
// a joint's delayed torque switches (or bends), and each piece integrated by RK4 with
// steps of at most hmax. Returns false on a non-finite state.
template <typename T, typename Emit>
bool simulate(const Segment& s, const BipedModel& model, const ParameterSet& ps, const T* x0,
              const T* par, const T* const* u, double hmax, Emit&& emit) {
  const MotionLog& L = s.log->log;
  const std::vector<double>& m2 = s.log->trunk_mass;
  ModelT<T> mt = modelWith<T>(model, ps, par, m2[s.first]);
  const bool fit_m2 = ps.fitsTrunkMass();
  T x[4] = {x0[0], x0[1], x0[2], x0[3]};
  emit(s.first, x);
  const double dd[2] = {scalar(mt.delay[0]), scalar(mt.delay[1])};
  std::vector<std::pair<double, T>> cuts;  // (value, time) of the switches inside an interval
  for (size_t k = s.first; k < s.last; ++k) {
    if (!fit_m2) mt.in.m2 = T(m2[k]);
    const double ta = L.t[k], tb = L.t[k + 1];
    cuts.clear();
    for (int j = 0; j < 2; ++j) {
      const TorqueSignal& g = *s.torque[j];
      if (g.knot.empty()) continue;
      for (size_t q = g.segment(ta - dd[j]); q < g.knot.size(); ++q) {
        const double c = g.knot[q] + dd[j];
        if (c >= tb) break;
        if (c <= ta) continue;
        const bool free = !g.unseen.empty() && (g.unseen[q] || (q > 0 && g.unseen[q - 1]));
        const bool bends = g.linear || free || (q > 0 && g.value[q] != g.value[q - 1]);
        if (bends) cuts.emplace_back(c, T(g.knot[q]) + mt.delay[j]);
      }
    }
    std::sort(cuts.begin(), cuts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    cuts.emplace_back(tb, T(tb));
    T a(ta);
    double ad = ta;
    for (const auto& [bd, b] : cuts) {
      if (!(bd > ad)) continue;
      const int n = std::max(1, static_cast<int>(std::ceil((bd - ad) / hmax - 1e-9)));
      const T h = (b - a) / T(double(n));
      // Held torques are constant on the piece: read them at its middle.
      const double mid = 0.5 * (ad + bd);
      T held[2] = {T(0.0), T(0.0)};
      for (int j = 0; j < 2; ++j) {
        const TorqueSignal& g = *s.torque[j];
        if (g.linear) continue;
        held[j] = T(g.at(mid - dd[j]));
        if (!u || s.free.empty()) continue;
        const size_t q = g.segment(mid - dd[j]);
        for (size_t f = 0; f < s.free.size(); ++f)
          if (s.free[f].joint == j && s.free[f].knot == q && mid - dd[j] >= g.knot[q]) held[j] = *u[f];
      }
      auto tau = [&](int j, const T& t) {
        return s.torque[j]->linear ? torqueAt(*s.torque[j], t, mt.delay[j]) : held[j];
      };
      for (int sub = 0; sub < n; ++sub) {
        const T t0 = a + T(double(sub)) * h, tm = t0 + T(0.5) * h, t1 = t0 + h;
        T k1[4], k2[4], k3[4], k4[4], y[4];
        rhs(mt, x, tau(0, t0), tau(1, t0), k1);
        for (int i = 0; i < 4; ++i) y[i] = x[i] + T(0.5) * h * k1[i];
        const T b1 = tau(0, tm), b2 = tau(1, tm);
        rhs(mt, y, b1, b2, k2);
        for (int i = 0; i < 4; ++i) y[i] = x[i] + T(0.5) * h * k2[i];
        rhs(mt, y, b1, b2, k3);
        for (int i = 0; i < 4; ++i) y[i] = x[i] + h * k3[i];
        rhs(mt, y, tau(0, t1), tau(1, t1), k4);
        for (int i = 0; i < 4; ++i) x[i] += h / T(6.0) * (k1[i] + T(2) * k2[i] + T(2) * k3[i] + k4[i]);
      }
      a = b;
      ad = bd;
    }
    using std::isfinite;
    for (int i = 0; i < 4; ++i)
      if (!isfinite(x[i])) return false;
    emit(k + 1, x);
  }
  return true;
}

// Segments of at most L seconds; consecutive segments of a log share their boundary row
// (the first row of the next), and are `linked` when continuity is enforced.
std::vector<Segment> makeSegments(const std::vector<PreparedLog>& logs, double L, bool link);

// The smoothed state of a log at a row: a segment's starting state.
std::array<double, 4> initialState(const PreparedLog& P, size_t row);

// Pointers to a segment's free commands in `u` (empty when it has none), and the
// pointer array simulate() takes (nullptr when empty).
std::vector<const double*> freeOf(const Segment& g, const std::vector<double>& u);
const double* const* ptr(const std::vector<const double*>& v);

// The logs' torque signals with the fitted unseen commands in place.
std::vector<std::vector<TorqueSignal>> filledSignals(const std::vector<PreparedLog>& logs,
                                                     const std::vector<Segment>& segs, const std::vector<double>& u);

}  // namespace biped::identify::shooting
