#include "biped/identify/output_error.h"
#include "identify/covariance.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "biped/io/error.h"

namespace biped::identify {
namespace {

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

// Forwards Ceres' iterations to a progress function.
class Progress final : public ceres::IterationCallback {
 public:
  explicit Progress(std::function<void(int, double)> f) : f_(std::move(f)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (f_) f_(s.iteration, s.cost);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::function<void(int, double)> f_;
};

// The joint parameters and the cost after every iteration of a solve (Ceres writes the
// state back each iteration: Solver::Options::update_state_every_iteration).
class Trail final : public ceres::IterationCallback {
 public:
  explicit Trail(const std::vector<double>* x) : x_(x) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    values_.push_back(*x_);
    costs_.push_back(s.cost);
    return ceres::SOLVER_CONTINUE;
  }
  void clear() {
    values_.clear();
    costs_.clear();
  }
  // Moves of the values and the cost over the last `n` iterations (fewer if not there).
  int creep(int n, std::vector<double>* dv, double* dcost) const {
    if (values_.size() < 2) return 0;
    const size_t last = values_.size() - 1, from = last >= static_cast<size_t>(n) ? last - n : 0;
    dv->assign(values_[last].size(), 0.0);
    for (size_t i = 0; i < dv->size(); ++i) (*dv)[i] = values_[last][i] - values_[from][i];
    *dcost = costs_[last] - costs_[from];
    return static_cast<int>(last - from);
  }

 private:
  const std::vector<double>* x_;
  std::vector<std::vector<double>> values_;
  std::vector<double> costs_;
};

struct SegmentResidual {
  const Segment* seg;
  const BipedModel* model;
  const ParameterSet* ps;
  double hmax, huber;
  double inv_proc[4];  // continuity weights (linked segments)

  // Measurement residuals of rows first..last (first..last−1 when linked: the last row
  // is the next segment's first).
  template <typename T>
  bool measure(const T* x0, const T* par, const T* const* u, T* r, T* x_end) const {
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
    return simulate(*seg, *model, *ps, x0, par, u, hmax, emit);
  }
  template <typename T>
  bool operator()(const T* x0, const T* par, T* r) const {
    T x_end[4];
    return measure(x0, par, static_cast<const T* const*>(nullptr), r, x_end);
  }
  // Linked: also the continuity defect against the next segment's initial state.
  template <typename T>
  bool operator()(const T* x0, const T* par, const T* x1, T* r) const {
    return linkedResiduals(x0, par, x1, static_cast<const T* const*>(nullptr), r);
  }
  template <typename T>
  bool linkedResiduals(const T* x0, const T* par, const T* x1, const T* const* u, T* r) const {
    T x_end[4];
    if (!measure(x0, par, u, r, x_end)) return false;
    T* d = r + (seg->stop() - seg->first) * static_cast<size_t>(seg->channels);
    for (int i = 0; i < 4; ++i) d[i] = (x_end[i] - x1[i]) * inv_proc[i];
    return true;
  }
  // With free (unseen) commands: blocks x0, par, [x1,] u_1 .. u_m (DynamicAutoDiff).
  template <typename T>
  bool operator()(T const* const* b, T* r) const {
    if (seg->linked) return linkedResiduals(b[0], b[1], b[2], b + 3, r);
    T x_end[4];
    return measure(b[0], b[1], b + 2, r, x_end);
  }
};

// The prior of an unseen command: near the mean of the seen commands around it
// (torque_signal.h), as wide as their leave-one-out spread.
struct CommandPrior {
  double mean, inv_sigma;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    r[0] = (u[0] - T(mean)) * inv_sigma;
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
      g.torque[0] = &P.torque[0];
      g.torque[1] = &P.torque[1];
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

// The unseen commands of held_sampled logs (joints whose command moves), one free
// parameter each, attached to every segment whose time they act in (at the starting
// delays); `start` gets their interpolated values, `sigma` their prior widths.
void attachFreeCommands(std::vector<Segment>& segs, const double delay[2], std::vector<double>& start,
                        std::vector<double>& sigma) {
  // A fitted delay moves the commands: attach them within a margin of where they act now
  // (one acting elsewhere is harmless: it has no effect on that segment).
  constexpr double kMargin = 0.02;
  for (auto& g : segs) {
    const double a = g.log->log.t[g.first] - kMargin, b = g.log->log.t[g.last] + kMargin;
    for (int j = 0; j < 2; ++j) {
      const TorqueSignal& sig = *g.torque[j];
      if (sig.linear || sig.unseen.empty() || !(sig.unseen_sigma > 0)) continue;
      for (size_t q = sig.segment(a - delay[j]); q < sig.knot.size() && sig.knot[q] + delay[j] < b; ++q) {
        if (!sig.unseen[q]) continue;
        // The same command can act in two segments: one parameter for both.
        size_t index = start.size();
        for (const auto& other : segs) {
          if (&other == &g) break;
          for (const auto& f : other.free)
            if (other.log == g.log && f.joint == j && f.knot == q) index = f.index;
        }
        if (index == start.size()) {
          start.push_back(sig.value[q]);
          sigma.push_back(sig.unseen_sigma);
        }
        g.free.push_back({j, q, index});
      }
    }
  }
}

// Pointers to a segment's free commands in `u` (empty when it has none).
std::vector<const double*> freeOf(const Segment& g, const std::vector<double>& u) {
  std::vector<const double*> out;
  for (const auto& f : g.free) out.push_back(&u[f.index]);
  return out;
}
const double* const* ptr(const std::vector<const double*>& v) { return v.empty() ? nullptr : v.data(); }

// The logs' torque signals with the fitted unseen commands in place.
std::vector<std::vector<TorqueSignal>> filledSignals(const std::vector<PreparedLog>& logs,
                                                     const std::vector<Segment>& segs, const std::vector<double>& u) {
  std::vector<std::vector<TorqueSignal>> out;
  for (const auto& L : logs) out.push_back({L.torque[0], L.torque[1]});
  for (const auto& g : segs)
    for (const auto& f : g.free) out[static_cast<size_t>(g.log - logs.data())][f.joint].value[f.knot] = u[f.index];
  return out;
}

}  // namespace

// Residuals of neighbouring segments are taken as correlated over this span, s (the
// sandwich's Bartlett lag: ceil(span / segment) segments).
constexpr double kCorrelatedS = 0.2;

FitResult fitOutputError(const BipedModel& model, const ParameterSet& ps,
                         const std::vector<PreparedLog>& logs, const std::vector<double>& initial,
                         const OutputErrorOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult res;
  res.method = "output";
  const size_t p = ps.size();
  std::vector<double> x = initial;
  x = ps.clamp(x);
  for (const auto& L : logs)
    if (!L.log.tau1_known || !L.log.tau2_known)
      throw InputError(L.log.source + ": output error needs both torques (a joint's torque is "
                       "'unknown' in the column map); use --method equation");

  const bool link = o.continuity_angle > 0 && o.continuity_rate > 0;
  std::vector<Segment> segs = makeSegments(logs, o.segment_s, link);
  if (segs.empty()) throw InputError("output error: logs too short for one segment");
  std::vector<std::array<double, 4>> states(segs.size());
  for (size_t k = 0; k < segs.size(); ++k) states[k] = initialState(*segs[k].log, segs[k].first);
  // Commands no row of a held_sampled log saw: free, each with its prior.
  std::vector<double> u, u_sigma;
  {
    const ModelT<double> start = modelWith<double>(model, ps, x.data(), model.trunk.mass);
    attachFreeCommands(segs, start.delay, u, u_sigma);
  }
  const std::vector<double> u_prior = u;
  ceres::Problem problem;
  ceres::ParameterBlockOrdering* ordering = new ceres::ParameterBlockOrdering;
  size_t active = 0;
  // Priors: the unseen commands' and the parameters' (--prior-sigma, centred on the
  // model's values); they enter the sandwich as priors, not as data.
  UncertaintyOptions uo;
  for (size_t i = 0; i < u.size(); ++i) {
    uo.prior_blocks.emplace_back(problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CommandPrior, 1, 1>(
                                                              new CommandPrior{u_prior[i], 1.0 / u_sigma[i]}),
                                                          nullptr, &u[i]),
                                 1.0);
    ordering->AddElementToGroup(&u[i], 1);
    ++active;
  }
  const std::vector<double> centre = ps.values(model);
  std::vector<double> prior_sigma;
  for (const auto& q : ps.params()) prior_sigma.push_back(q.prior_sigma);
  const double prior_weight = 1.0;
  for (const auto& b : addGaussianPriors(problem, x.data(), static_cast<int>(p), centre, prior_sigma, &prior_weight)) {
    uo.prior_blocks.push_back(b);
    ++active;
  }
  uo.ordered_blocks.resize(logs.size());
  for (size_t k = 0; k < segs.size(); ++k) {
    auto* f = new SegmentResidual{&segs[k], &model, &ps, o.max_substep_s, o.huber, {}};
    const double proc[4] = {o.continuity_angle, o.continuity_angle, o.continuity_rate, o.continuity_rate};
    for (int i = 0; i < 4; ++i) f->inv_proc[i] = link ? 1.0 / proc[i] : 0.0;
    ceres::ResidualBlockId id = nullptr;
    if (!segs[k].free.empty()) {
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentResidual, 10>(f);
      std::vector<double*> blocks = {states[k].data(), x.data()};
      cost->AddParameterBlock(4);
      cost->AddParameterBlock(static_cast<int>(p));
      if (segs[k].linked) {
        cost->AddParameterBlock(4);
        blocks.push_back(states[k + 1].data());
      }
      for (const auto& fc : segs[k].free) {
        cost->AddParameterBlock(1);
        blocks.push_back(&u[fc.index]);
      }
      cost->SetNumResiduals(segs[k].residuals());
      id = problem.AddResidualBlock(cost, nullptr, blocks);
      if (segs[k].linked) active += 4;
    } else if (segs[k].linked) {
      id = problem.AddResidualBlock(costFor(f, segs[k].residuals(), p, true), nullptr, states[k].data(), x.data(),
                                    states[k + 1].data());
      active += 4;
    } else {
      id = problem.AddResidualBlock(costFor(f, segs[k].residuals(), p, false), nullptr, states[k].data(), x.data());
    }
    uo.ordered_blocks[static_cast<size_t>(segs[k].log - logs.data())].push_back(id);
    ordering->AddElementToGroup(states[k].data(), link ? 1 : 0);
    for (size_t r = segs[k].first; r < segs[k].stop(); ++r)
      if (!segs[k].log->smooth.outlier[r]) active += static_cast<size_t>(segs[k].channels);
    res.samples += segs[k].stop() - segs[k].first;
  }
  ordering->AddElementToGroup(x.data(), 1);
  ps.setBounds(problem, x.data());
  if (o.fix_parameters) problem.SetParameterBlockConstant(x.data());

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
  Progress progress(o.progress);
  if (o.progress) so.callbacks.push_back(&progress);
  Trail trail(&x);
  so.update_state_every_iteration = true;  // for the trail; the iterates are the same
  so.callbacks.push_back(&trail);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.summary = "== output error (multiple shooting, " + std::to_string(segs.size()) +
                " segments), noise levels from the differentiator ==\n" + summary.FullReport() + "\n";
  std::vector<std::array<double, 4>> inv_sigma0(segs.size());
  for (size_t k = 0; k < segs.size(); ++k) std::copy_n(segs[k].inv_sigma, 4, inv_sigma0[k].begin());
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
      const auto uk = freeOf(segs[k], u);
      simulate(segs[k], model, ps, states[k].data(), x.data(), ptr(uk), o.max_substep_s,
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
    trail.clear();  // the last solve's trail is the one reported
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
  if (!res.converged) res.creep_iterations = trail.creep(10, &res.creep_values, &res.creep_cost);
  res.values = x;
  res.residuals = active;
  res.cost = summary.final_cost;
  for (const auto& st : states) res.segment_states.emplace_back(st.begin(), st.end());
  res.free_commands = u.size();
  if (!u.empty()) res.signals = filledSignals(logs, segs, u);

  std::vector<std::string> paths;
  std::vector<double> lower, upper;
  for (const auto& q : ps.params()) {
    paths.push_back(q.path);
    lower.push_back(q.lower);
    upper.push_back(q.upper);
  }
  if (!o.fix_parameters && o.uncertainty) {
    // Each segment a cluster, neighbours within `kCorrelatedS` correlated (the model's
    // misfit and the closed loop leave structure beyond one segment): the sandwich.
    // Without it (--oe-covariance plain) the white-residual σ²·(JᵀJ)⁻¹, unless priors on
    // the parameters need the posterior form (then clusters at lag 0).
    uo.sandwich = o.sandwich;
    uo.hac_lag = o.sandwich ? static_cast<int>(std::ceil(kCorrelatedS / o.segment_s - 1e-9)) : 0;
    if (!o.sandwich && !ps.hasPriors()) {
      uo.ordered_blocks.clear();
      uo.prior_blocks.clear();
    }
    res.uncertainty = computeUncertainty(problem, x.data(), paths, lower, upper, summary.final_cost, active,
                                         p + 4 * segs.size() + u.size(), uo);
    markPriors(res.uncertainty, prior_sigma);
  }

  // RMS angle error at the solution (rad), outliers left out; the common-weight cost.
  double ss = 0, common = 0;
  size_t n = 0;
  for (size_t k = 0; k < segs.size(); ++k) {
    const MotionLog& L = segs[k].log->log;
    const std::vector<double>* meas[4] = {&L.theta1, &L.theta2, &L.omega1, &L.omega2};
    const auto& out = segs[k].log->smooth.outlier;
    const size_t stop = segs[k].stop();
    const int ch = segs[k].channels;
    const auto uk = freeOf(segs[k], u);
    simulate(segs[k], model, ps, states[k].data(), x.data(), ptr(uk), o.max_substep_s,
             [&](size_t row, const double* s) {
               if (row >= stop || out[row]) return;
               const double e1 = L.theta1[row] - s[0], e2 = L.theta2[row] - s[1];
               ss += e1 * e1 + e2 * e2;
               n += 2;
               for (int c = 0; c < ch; ++c) {
                 const double e = ((*meas[c])[row] - s[c]) * inv_sigma0[k][c];
                 common += 0.5 * e * e;
               }
             });
  }
  res.common_cost = common;
  res.rms_residual = n ? std::sqrt(ss / n) : 0.0;
  res.rms_units = "rad";
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::vector<ResidualSeries> simulationResiduals(const BipedModel& model, const ParameterSet& ps,
                                                const std::vector<PreparedLog>& logs, const FitResult& fit,
                                                const OutputErrorOptions& o) {
  const bool link = o.continuity_angle > 0 && o.continuity_rate > 0;
  std::vector<Segment> segs = makeSegments(logs, o.segment_s, link);
  if (!fit.signals.empty())
    for (auto& g : segs)
      for (int j = 0; j < 2; ++j) g.torque[j] = &fit.signals[static_cast<size_t>(g.log - logs.data())][j];
  const double nan = std::nan("");
  std::vector<ResidualSeries> out(logs.size());
  const char* names[4] = {"theta1", "theta2", "omega1", "omega2"};
  for (size_t li = 0; li < logs.size(); ++li) {
    const PreparedLog& P = logs[li];
    ResidualSeries& r = out[li];
    r.log = P.log.source;
    const int ch = P.log.hasVelocities() ? 4 : 2;
    for (int c = 0; c < ch; ++c) {
      r.channels.push_back(names[c]);
      r.e.emplace_back(P.log.size(), nan);
    }
    const std::vector<double>* tau[2] = {&P.log.tau1, &P.log.tau2};
    for (int j = 0; j < 2; ++j) {
      const auto& col = *tau[j];
      const bool moves = std::any_of(col.begin(), col.end(), [&](double v) { return v != col.front(); });
      if ((j == 0 ? P.log.tau1_known : P.log.tau2_known) && moves) {
        r.inputs.push_back(j == 0 ? "tau1" : "tau2");
        r.u.push_back(col);
      }
    }
  }
  for (size_t k = 0; k < segs.size() && k < fit.segment_states.size(); ++k) {
    const Segment& g = segs[k];
    const size_t li = static_cast<size_t>(g.log - logs.data());
    const MotionLog& L = g.log->log;
    const std::vector<double>* meas[4] = {&L.theta1, &L.theta2, &L.omega1, &L.omega2};
    const auto& outl = g.log->smooth.outlier;
    const std::vector<double>& sig = li < fit.noise.size() ? fit.noise[li] : std::vector<double>{};
    const size_t stop = g.stop();
    simulate(g, model, ps, fit.segment_states[k].data(), fit.values.data(), ptr({}), o.max_substep_s,
             [&](size_t row, const double* st) {
               if (row >= stop || outl[row]) return;
               for (int c = 0; c < g.channels; ++c)
                 out[li].e[c][row] = ((*meas[c])[row] - st[c]) / (c < static_cast<int>(sig.size()) ? sig[c] : 1.0);
             });
  }
  return out;
}

AnglePrediction predictAngles(const BipedModel& model, const PreparedLog& log,
                              const OutputErrorOptions& o,
                              const std::vector<std::vector<double>>* segment_states,
                              const std::vector<TorqueSignal>* signals) {
  AnglePrediction ap;
  std::vector<PreparedLog> one;  // makeSegments wants a vector; copy is fine for plots
  one.push_back(log);
  if (signals && signals->size() == 2)
    for (int j = 0; j < 2; ++j) one[0].torque[j] = (*signals)[j];
  const std::vector<Segment> segs =
      makeSegments(one, o.segment_s, o.continuity_angle > 0 && o.continuity_rate > 0);
  const ParameterSet ps = ParameterSet::parse("ankle.damping");
  const double par[1] = {model.ankle.damping};
  for (size_t k = 0; k < segs.size(); ++k) {
    std::array<double, 4> x0 = initialState(one[0], segs[k].first);
    if (segment_states && k < segment_states->size())
      std::copy_n((*segment_states)[k].begin(), 4, x0.begin());
    simulate(segs[k], model, ps, x0.data(), par, ptr({}), o.max_substep_s, [&](size_t row, const double* s) {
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
