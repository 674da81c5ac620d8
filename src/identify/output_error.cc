#include "biped/identify/output_error.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "biped/io/error.h"

namespace biped::identify {
namespace {

// The measurements of one segment, rows first..last of a log.
struct Segment {
  const PreparedLog* log = nullptr;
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

// Integrates the segment from x0 with the model for parameters `par`, calling
// emit(row, x) at every row (the first with x0 itself). Returns false on a non-finite
// state.
template <typename T, typename Emit>
bool simulate(const Segment& s, const BipedModel& model, const ParameterSet& ps, const T* x0,
              const T* par, double hmax, Emit&& emit) {
  const MotionLog& L = s.log->log;
  const std::vector<double>& m2 = s.log->trunk_mass;
  ModelT<T> mt = modelWith<T>(model, ps, par, m2[s.first]);
  const bool fit_m2 = ps.fitsTrunkMass();
  T x[4] = {x0[0], x0[1], x0[2], x0[3]};
  emit(s.first, x);
  const bool zoh = L.timing == TorqueTiming::kZoh;
  for (size_t k = s.first; k < s.last; ++k) {
    if (!fit_m2) mt.in.m2 = T(m2[k]);
    const double dt = L.t[k + 1] - L.t[k];
    const int n = std::max(1, static_cast<int>(std::ceil(dt / hmax - 1e-9)));
    const double h = dt / n;
    auto tau = [&](double frac, int j) {
      const std::vector<double>& c = j == 0 ? L.tau1 : L.tau2;
      return zoh ? c[k] : c[k] + (c[k + 1] - c[k]) * frac;
    };
    for (int sub = 0; sub < n; ++sub) {
      const double f0 = double(sub) / n, fm = (sub + 0.5) / n, f1 = double(sub + 1) / n;
      const T a1(tau(f0, 0)), a2(tau(f0, 1)), b1(tau(fm, 0)), b2(tau(fm, 1)), c1(tau(f1, 0)),
          c2(tau(f1, 1));
      T k1[4], k2[4], k3[4], k4[4], y[4];
      rhs(mt, x, a1, a2, k1);
      for (int i = 0; i < 4; ++i) y[i] = x[i] + T(0.5 * h) * k1[i];
      rhs(mt, y, b1, b2, k2);
      for (int i = 0; i < 4; ++i) y[i] = x[i] + T(0.5 * h) * k2[i];
      rhs(mt, y, b1, b2, k3);
      for (int i = 0; i < 4; ++i) y[i] = x[i] + T(h) * k3[i];
      rhs(mt, y, c1, c2, k4);
      for (int i = 0; i < 4; ++i) x[i] += T(h / 6.0) * (k1[i] + T(2) * k2[i] + T(2) * k3[i] + k4[i]);
    }
    using std::isfinite;
    for (int i = 0; i < 4; ++i)
      if (!isfinite(x[i])) return false;
    emit(k + 1, x);
  }
  return true;
}

struct SegmentResidual {
  const Segment* seg;
  const BipedModel* model;
  const ParameterSet* ps;
  double hmax, huber;
  double inv_proc[4];  // continuity weights (linked segments)

  // Measurement residuals of rows first..last (first..last−1 when linked: the last row
  // is the next segment's first).
  template <typename T>
  bool measure(const T* x0, const T* par, T* r, T* x_end) const {
    const MotionLog& L = seg->log->log;
    const std::vector<double>* meas[4] = {&L.theta1, &L.theta2, &L.omega1, &L.omega2};
    const std::vector<uint8_t>& out = seg->log->smooth.outlier;
    const size_t stop = seg->stop();
    size_t k = 0;
    auto emit = [&](size_t row, const T* x) {
      if (row >= stop) {
        for (int i = 0; i < 4; ++i) x_end[i] = x[i];
        return;
      }
      for (int c = 0; c < seg->channels; ++c, ++k) {
        if (out[row]) {
          r[k] = T(0.0);
          continue;
        }
        const T e = (T((*meas[c])[row]) - x[c]) * seg->inv_sigma[c];
        // Square-root Huber: quadratic within ±huber, linear cost beyond.
        using std::abs;
        using std::sqrt;
        const T a = abs(e);
        r[k] = a <= T(huber) ? e : (e < T(0) ? T(-1) : T(1)) * sqrt(T(2 * huber) * a - T(huber * huber));
      }
    };
    return simulate(*seg, *model, *ps, x0, par, hmax, emit);
  }
  template <typename T>
  bool operator()(const T* x0, const T* par, T* r) const {
    T x_end[4];
    return measure(x0, par, r, x_end);
  }
  // Linked: also the continuity defect against the next segment's initial state.
  template <typename T>
  bool operator()(const T* x0, const T* par, const T* x1, T* r) const {
    T x_end[4];
    if (!measure(x0, par, r, x_end)) return false;
    T* d = r + (seg->stop() - seg->first) * static_cast<size_t>(seg->channels);
    for (int i = 0; i < 4; ++i) d[i] = (x_end[i] - x1[i]) * inv_proc[i];
    return true;
  }
};

template <int P>
ceres::CostFunction* makeCost(SegmentResidual* f, int residuals, bool linked) {
  if (linked) return new ceres::AutoDiffCostFunction<SegmentResidual, ceres::DYNAMIC, 4, P, 4>(f, residuals);
  return new ceres::AutoDiffCostFunction<SegmentResidual, ceres::DYNAMIC, 4, P>(f, residuals);
}

ceres::CostFunction* costFor(SegmentResidual* f, int residuals, size_t p, bool linked) {
  switch (p) {
    case 1: return makeCost<1>(f, residuals, linked);
    case 2: return makeCost<2>(f, residuals, linked);
    case 3: return makeCost<3>(f, residuals, linked);
    case 4: return makeCost<4>(f, residuals, linked);
    case 5: return makeCost<5>(f, residuals, linked);
    case 6: return makeCost<6>(f, residuals, linked);
    case 7: return makeCost<7>(f, residuals, linked);
    case 8: return makeCost<8>(f, residuals, linked);
    case 9: return makeCost<9>(f, residuals, linked);
    case 10: return makeCost<10>(f, residuals, linked);
    case 11: return makeCost<11>(f, residuals, linked);
    case 12: return makeCost<12>(f, residuals, linked);
  }
  throw InputError("output error: at most 12 fitted parameters");
}

// Segments of at most L seconds; consecutive segments of a log share their boundary row
// (the first row of the next), and are `linked` when continuity is enforced.
std::vector<Segment> makeSegments(const std::vector<PreparedLog>& logs, double L, bool link) {
  std::vector<Segment> segs;
  for (const auto& P : logs) {
    const MotionLog& log = P.log;
    const int channels = log.hasVelocities() ? 4 : 2;
    const double sig[4] = {P.smooth.angle_noise[0], P.smooth.angle_noise[1],
                           P.smooth.rate_noise[0], P.smooth.rate_noise[1]};
    const size_t n = log.size();
    const size_t begin = segs.size();
    size_t s = 0;
    while (s + 1 < n) {
      size_t e = s;
      while (e + 1 < n && log.t[e + 1] - log.t[s] <= L + 1e-9) ++e;
      Segment g;
      g.log = &P;
      g.first = s;
      g.last = e;
      g.channels = channels;
      g.linked = true;
      for (int c = 0; c < channels; ++c) g.inv_sigma[c] = 1.0 / std::max(sig[c], 1e-12);
      segs.push_back(g);
      s = e;
    }
    if (segs.size() == begin) continue;
    // The last segment of a log ends on its last row; a short tail joins the one before.
    if (segs.size() - begin > 1 && segs.back().rows() * channels < 16) {
      segs.pop_back();
      segs.back().last = n - 1;
    }
    segs.back().linked = false;
    segs.back().owns_last = true;
    if (!link)
      for (size_t k = begin; k < segs.size(); ++k) segs[k].linked = false;
  }
  return segs;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  return v[m];
}

std::array<double, 4> initialState(const PreparedLog& P, size_t row) {
  const SmoothedLog& s = P.smooth;
  return {s.theta[0][row], s.theta[1][row], s.omega[0][row], s.omega[1][row]};
}

}  // namespace

FitResult fitOutputError(const BipedModel& model, const ParameterSet& ps,
                         const std::vector<PreparedLog>& logs, const std::vector<double>& initial,
                         const OutputErrorOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult res;
  res.method = "output";
  const size_t p = ps.size();
  std::vector<double> x = initial;
  for (size_t i = 0; i < p; ++i) x[i] = std::max(x[i], ps.params()[i].lower);
  for (const auto& L : logs)
    if (!L.log.tau1_known || !L.log.tau2_known)
      throw InputError(L.log.source + ": output error needs both torques (a joint's torque is "
                       "'unknown' in the column map); use --method equation");

  const bool link = o.continuity_angle > 0 && o.continuity_rate > 0;
  std::vector<Segment> segs = makeSegments(logs, o.segment_s, link);
  if (segs.empty()) throw InputError("output error: logs too short for one segment");
  std::vector<std::array<double, 4>> states(segs.size());
  for (size_t k = 0; k < segs.size(); ++k) states[k] = initialState(*segs[k].log, segs[k].first);
  ceres::Problem problem;
  ceres::ParameterBlockOrdering* ordering = new ceres::ParameterBlockOrdering;
  size_t active = 0;
  for (size_t k = 0; k < segs.size(); ++k) {
    auto* f = new SegmentResidual{&segs[k], &model, &ps, o.max_substep_s, o.huber, {}};
    const double proc[4] = {o.continuity_angle, o.continuity_angle, o.continuity_rate, o.continuity_rate};
    for (int i = 0; i < 4; ++i) f->inv_proc[i] = link ? 1.0 / proc[i] : 0.0;
    ceres::CostFunction* cost = costFor(f, segs[k].residuals(), p, segs[k].linked);
    if (segs[k].linked) {
      problem.AddResidualBlock(cost, nullptr, states[k].data(), x.data(), states[k + 1].data());
      active += 4;
    } else {
      problem.AddResidualBlock(cost, nullptr, states[k].data(), x.data());
    }
    ordering->AddElementToGroup(states[k].data(), link ? 1 : 0);
    for (size_t r = segs[k].first; r < segs[k].stop(); ++r)
      if (!segs[k].log->smooth.outlier[r]) active += static_cast<size_t>(segs[k].channels);
    res.samples += segs[k].stop() - segs[k].first;
  }
  ordering->AddElementToGroup(x.data(), link ? 1 : 1);
  for (size_t i = 0; i < p; ++i) problem.SetParameterLowerBound(x.data(), static_cast<int>(i), ps.params()[i].lower);

  ceres::Solver::Options so;
  if (link) {
    // Linked segment states are not an independent set: no Schur elimination.
    delete ordering;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  } else {
    so.linear_solver_type = ceres::DENSE_SCHUR;
    so.linear_solver_ordering.reset(ordering);
  }
  so.max_num_iterations = o.max_iterations;
  so.num_threads = 1;
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  so.minimizer_progress_to_stdout = o.verbose;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.summary = "== output error (multiple shooting, " + std::to_string(segs.size()) +
                " segments), noise levels from the differentiator ==\n" + summary.FullReport() + "\n";
  // The differentiator's residuals overstate the rate noise where the true rate is
  // rough (a torque that jumps every row): re-weight every log's channels by the
  // robust spread of their own output-error residuals, and solve again.
  for (int pass = 0; pass < o.reweight_passes; ++pass) {
    std::vector<std::vector<std::vector<double>>> err(logs.size(), std::vector<std::vector<double>>(4));
    for (size_t k = 0; k < segs.size(); ++k) {
      const MotionLog& L = segs[k].log->log;
      const size_t li = static_cast<size_t>(segs[k].log - logs.data());
      const std::vector<double>* meas[4] = {&L.theta1, &L.theta2, &L.omega1, &L.omega2};
      const auto& out = segs[k].log->smooth.outlier;
      const size_t stop = segs[k].stop();
      const int ch = segs[k].channels;
      simulate(segs[k], model, ps, states[k].data(), x.data(), o.max_substep_s,
               [&](size_t row, const double* st) {
                 if (row >= stop || out[row]) return;
                 for (int c = 0; c < ch; ++c) err[li][c].push_back(std::fabs((*meas[c])[row] - st[c]));
               });
    }
    for (auto& seg : segs) {
      const size_t li = static_cast<size_t>(seg.log - logs.data());
      for (int c = 0; c < seg.channels; ++c)
        if (!err[li][c].empty()) seg.inv_sigma[c] = 1.0 / std::max(1.4826 * median(err[li][c]), 1e-12);
    }
    ceres::Solve(so, &problem, &summary);
    res.summary += "== output error, re-weighted by its own residuals (pass " + std::to_string(pass + 1) +
                   ") ==\n" + summary.FullReport() + "\n";
  }
  for (size_t li = 0; li < logs.size(); ++li)
    for (const auto& seg : segs)
      if (seg.log == &logs[li]) {
        std::vector<double> sig;
        for (int c = 0; c < seg.channels; ++c) sig.push_back(1.0 / seg.inv_sigma[c]);
        res.noise.push_back(sig);
        break;
      }
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.values = x;
  res.residuals = active;
  for (const auto& st : states) res.segment_states.emplace_back(st.begin(), st.end());

  std::vector<std::string> paths;
  std::vector<double> lower;
  for (const auto& q : ps.params()) {
    paths.push_back(q.path);
    lower.push_back(q.lower);
  }
  res.uncertainty = computeUncertainty(problem, x.data(), paths, lower, summary.final_cost, active,
                                       p + 4 * segs.size());

  // RMS angle error at the solution (rad), outliers left out.
  double ss = 0;
  size_t n = 0;
  for (size_t k = 0; k < segs.size(); ++k) {
    const MotionLog& L = segs[k].log->log;
    const auto& out = segs[k].log->smooth.outlier;
    const size_t stop = segs[k].stop();
    simulate(segs[k], model, ps, states[k].data(), x.data(), o.max_substep_s,
             [&](size_t row, const double* s) {
               if (row >= stop || out[row]) return;
               const double e1 = L.theta1[row] - s[0], e2 = L.theta2[row] - s[1];
               ss += e1 * e1 + e2 * e2;
               n += 2;
             });
  }
  res.rms_residual = n ? std::sqrt(ss / n) : 0.0;
  res.rms_units = "rad";
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

AnglePrediction predictAngles(const BipedModel& model, const PreparedLog& log,
                              const OutputErrorOptions& o,
                              const std::vector<std::vector<double>>* segment_states) {
  AnglePrediction ap;
  std::vector<PreparedLog> one;  // makeSegments wants a vector; copy is fine for plots
  one.push_back(log);
  const std::vector<Segment> segs =
      makeSegments(one, o.segment_s, o.continuity_angle > 0 && o.continuity_rate > 0);
  const ParameterSet ps = ParameterSet::parse("ankle.damping");
  const double par[1] = {model.ankle.damping};
  for (size_t k = 0; k < segs.size(); ++k) {
    std::array<double, 4> x0 = initialState(one[0], segs[k].first);
    if (segment_states && k < segment_states->size())
      std::copy_n((*segment_states)[k].begin(), 4, x0.begin());
    simulate(segs[k], model, ps, x0.data(), par, o.max_substep_s, [&](size_t row, const double* s) {
      ap.t.push_back(one[0].log.t[row]);
      ap.measured[0].push_back(one[0].log.theta1[row]);
      ap.measured[1].push_back(one[0].log.theta2[row]);
      ap.predicted[0].push_back(s[0]);
      ap.predicted[1].push_back(s[1]);
    });
    ap.t.push_back(std::nan(""));
    for (int j = 0; j < 2; ++j) {
      ap.measured[j].push_back(std::nan(""));
      ap.predicted[j].push_back(std::nan(""));
    }
  }
  return ap;
}

}  // namespace biped::identify
