#include "biped/identify/output_error.h"
#include "identify/covariance.h"
#include "identify/shooting.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "biped/core/error.h"

namespace biped::identify {
namespace {

using namespace shooting;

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


double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  return v[m];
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

// A multiple-shooting problem's storage (it outlives the ceres::Problem's use of it):
// the segments, their initial states, the unseen commands and their priors, and what
// the covariance needs to know of the blocks.
struct Shooting {
  std::vector<Segment> segs;
  std::vector<std::array<double, 4>> states;
  std::vector<double> u, u_sigma;  // free commands and their prior widths
  std::vector<double> prior_sigma;  // of the parameters (--prior-sigma), 0: none
  double prior_weight = 1.0;       // read by the parameters' prior blocks at every evaluation
  UncertaintyOptions uo;
  size_t active = 0;   // residuals carrying data or a prior
  size_t samples = 0;  // measured rows
  bool link = false;
};

// The priors: the unseen commands' and the parameters' (--prior-sigma, centred on the
// model's values); they enter the sandwich as priors, not as data.
void addPriors(ceres::Problem& problem, ceres::ParameterBlockOrdering* ordering, Shooting& sh,
               const BipedModel& model, const ParameterSet& ps, std::vector<double>& x) {
  const std::vector<double> u_prior = sh.u;
  for (size_t i = 0; i < sh.u.size(); ++i) {
    sh.uo.prior_blocks.emplace_back(
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CommandPrior, 1, 1>(
                                     new CommandPrior{u_prior[i], 1.0 / sh.u_sigma[i]}),
                                 nullptr, &sh.u[i]),
        1.0);
    ordering->AddElementToGroup(&sh.u[i], 1);
    ++sh.active;
  }
  const std::vector<double> centre = ps.values(model);
  for (const auto& q : ps.params()) sh.prior_sigma.push_back(q.prior_sigma);
  for (const auto& b : addGaussianPriors(problem, x.data(), static_cast<int>(ps.size()), centre, sh.prior_sigma,
                                         &sh.prior_weight)) {
    sh.uo.prior_blocks.push_back(b);
    ++sh.active;
  }
}

// One residual block per segment: its measurements (and the continuity defect when
// linked), over its state, the parameters, the next state and its free commands.
void addSegments(ceres::Problem& problem, ceres::ParameterBlockOrdering* ordering, Shooting& sh,
                 const BipedModel& model, const ParameterSet& ps, std::vector<double>& x,
                 const std::vector<PreparedLog>& logs, const OutputErrorOptions& o) {
  const size_t p = ps.size();
  auto& segs = sh.segs;
  sh.uo.ordered_blocks.resize(logs.size());
  for (size_t k = 0; k < segs.size(); ++k) {
    auto* f = new SegmentResidual{&segs[k], &model, &ps, o.max_substep_s, o.huber, {}};
    const double proc[4] = {o.continuity_angle, o.continuity_angle, o.continuity_rate, o.continuity_rate};
    for (int i = 0; i < 4; ++i) f->inv_proc[i] = sh.link ? 1.0 / proc[i] : 0.0;
    ceres::ResidualBlockId id = nullptr;
    if (!segs[k].free.empty()) {
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentResidual, 10>(f);
      std::vector<double*> blocks = {sh.states[k].data(), x.data()};
      cost->AddParameterBlock(4);
      cost->AddParameterBlock(static_cast<int>(p));
      if (segs[k].linked) {
        cost->AddParameterBlock(4);
        blocks.push_back(sh.states[k + 1].data());
      }
      for (const auto& fc : segs[k].free) {
        cost->AddParameterBlock(1);
        blocks.push_back(&sh.u[fc.index]);
      }
      cost->SetNumResiduals(segs[k].residuals());
      id = problem.AddResidualBlock(cost, nullptr, blocks);
      if (segs[k].linked) sh.active += 4;
    } else if (segs[k].linked) {
      id = problem.AddResidualBlock(costFor(f, segs[k].residuals(), p, true), nullptr, sh.states[k].data(),
                                    x.data(), sh.states[k + 1].data());
      sh.active += 4;
    } else {
      id = problem.AddResidualBlock(costFor(f, segs[k].residuals(), p, false), nullptr, sh.states[k].data(),
                                    x.data());
    }
    sh.uo.ordered_blocks[static_cast<size_t>(segs[k].log - logs.data())].push_back(id);
    ordering->AddElementToGroup(sh.states[k].data(), sh.link ? 1 : 0);
    for (size_t r = segs[k].first; r < segs[k].stop(); ++r)
      if (!segs[k].log->smooth.outlier[r]) sh.active += static_cast<size_t>(segs[k].channels);
    sh.samples += segs[k].stop() - segs[k].first;
  }
}

ceres::Solver::Options solverOptions(const OutputErrorOptions& o, bool link, ceres::ParameterBlockOrdering* ordering) {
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
  return so;
}

// Simulates every segment at the parameters `x` and calls f(segment, row, state,
// measured channels) at each of its rows that the fit scores (before the segment's end,
// outliers left out).
template <class F>
void forEachFittedRow(const Shooting& sh, const BipedModel& model, const ParameterSet& ps,
                      const std::vector<double>& x, const OutputErrorOptions& o, F&& f) {
  for (size_t k = 0; k < sh.segs.size(); ++k) {
    const Segment& seg = sh.segs[k];
    const MotionLog& L = seg.log->log;
    const double* const meas[4] = {L.theta1.data(), L.theta2.data(), L.omega1.data(), L.omega2.data()};
    const auto& out = seg.log->smooth.outlier;
    const size_t stop = seg.stop();
    const auto uk = freeOf(seg, sh.u);
    simulate(seg, model, ps, sh.states[k].data(), x.data(), ptr(uk), o.max_substep_s,
             [&](size_t row, const double* st) {
               if (row < stop && !out[row]) f(k, row, st, meas);
             });
  }
}

// The differentiator's residuals overstate the rate noise where the true rate is
// rough (a torque that jumps every row): every log's channels re-weighted by the
// robust spread of their own output-error residuals.
void reweight(Shooting& sh, const BipedModel& model, const ParameterSet& ps, const std::vector<double>& x,
              const std::vector<PreparedLog>& logs, const OutputErrorOptions& o) {
  auto& segs = sh.segs;
  std::vector<std::vector<std::vector<double>>> err(logs.size(), std::vector<std::vector<double>>(4));
  forEachFittedRow(sh, model, ps, x, o, [&](size_t k, size_t row, const double* st, const double* const meas[4]) {
    const size_t li = static_cast<size_t>(segs[k].log - logs.data());
    for (int c = 0; c < segs[k].channels; ++c) err[li][c].push_back(std::fabs(meas[c][row] - st[c]));
  });
  for (auto& seg : segs) {
    const size_t li = static_cast<size_t>(seg.log - logs.data());
    for (int c = 0; c < seg.channels; ++c)
      if (!err[li][c].empty()) seg.inv_sigma[c] = 1.0 / std::max(1.4826 * median(err[li][c]), 1e-12);
  }
}

// Residuals of neighbouring segments are taken as correlated over this span, s (the
// sandwich's Bartlett lag: ceil(span / segment) segments).
constexpr double kCorrelatedS = 0.2;

// The covariance of the parameters at the solution.
Uncertainty fitUncertainty(ceres::Problem& problem, Shooting& sh, const ParameterSet& ps, std::vector<double>& x,
                           double cost, const OutputErrorOptions& o) {
  std::vector<std::string> paths;
  std::vector<double> lower, upper;
  for (const auto& q : ps.params()) {
    paths.push_back(q.path);
    lower.push_back(q.lower);
    upper.push_back(q.upper);
  }
  // Each segment a cluster, neighbours within `kCorrelatedS` correlated (the model's
  // misfit and the closed loop leave structure beyond one segment): the sandwich.
  // Without it (--oe-covariance plain) the white-residual σ²·(JᵀJ)⁻¹, unless priors on
  // the parameters need the posterior form (then clusters at lag 0).
  auto& uo = sh.uo;
  uo.sandwich = o.sandwich;
  uo.hac_lag = o.sandwich ? static_cast<int>(std::ceil(kCorrelatedS / o.segment_s - 1e-9)) : 0;
  if (!o.sandwich && !ps.hasPriors()) {
    uo.ordered_blocks.clear();
    uo.prior_blocks.clear();
  }
  Uncertainty u = computeUncertainty(problem, x.data(), paths, lower, upper, cost, sh.active,
                                     ps.size() + 4 * sh.segs.size() + sh.u.size(), uo);
  markPriors(u, sh.prior_sigma);
  return u;
}

// RMS angle error at the solution (rad), outliers left out, and the cost at the first
// solve's weights (FitResult::common_cost).
void scoreSolution(const Shooting& sh, const BipedModel& model, const ParameterSet& ps, const std::vector<double>& x,
                   const std::vector<std::array<double, 4>>& inv_sigma0, const OutputErrorOptions& o,
                   FitResult& res) {
  double ss = 0, common = 0;
  size_t n = 0;
  forEachFittedRow(sh, model, ps, x, o, [&](size_t k, size_t row, const double* st, const double* const meas[4]) {
    const double e1 = meas[0][row] - st[0], e2 = meas[1][row] - st[1];
    ss += e1 * e1 + e2 * e2;
    n += 2;
    for (int c = 0; c < sh.segs[k].channels; ++c) {
      const double e = (meas[c][row] - st[c]) * inv_sigma0[k][c];
      common += 0.5 * e * e;
    }
  });
  res.common_cost = common;
  res.rms_residual = n ? std::sqrt(ss / n) : 0.0;
  res.rms_units = "rad";
}

}  // namespace

FitResult fitOutputError(const BipedModel& model, const ParameterSet& ps,
                         const std::vector<PreparedLog>& logs, const std::vector<double>& initial,
                         const OutputErrorOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult res;
  res.method = "output";
  std::vector<double> x = initial;
  x = ps.clamp(x);
  for (const auto& L : logs)
    if (!L.log.tau1_known || !L.log.tau2_known)
      throw InputError(L.log.source + ": output error needs both torques (a joint's torque is "
                       "'unknown' in the column map); fit by equation error only (IdentifyOptions::method)");

  Shooting sh;
  sh.link = o.continuity_angle > 0 && o.continuity_rate > 0;
  sh.segs = makeSegments(logs, o.segment_s, sh.link);
  auto& segs = sh.segs;
  if (segs.empty()) throw InputError("output error: logs too short for one segment");
  sh.states.resize(segs.size());
  for (size_t k = 0; k < segs.size(); ++k) sh.states[k] = initialState(*segs[k].log, segs[k].first);
  // Commands no row of a held_sampled log saw: free, each with its prior.
  {
    const ModelT<double> start = modelWith<double>(model, ps, x.data(), model.trunk.mass);
    attachFreeCommands(segs, start.delay, sh.u, sh.u_sigma);
  }
  ceres::Problem problem;
  ceres::ParameterBlockOrdering* ordering = new ceres::ParameterBlockOrdering;
  addPriors(problem, ordering, sh, model, ps, x);
  addSegments(problem, ordering, sh, model, ps, x, logs, o);
  res.samples = sh.samples;
  ordering->AddElementToGroup(x.data(), 1);
  ps.setBounds(problem, x.data());
  if (o.fix_parameters) problem.SetParameterBlockConstant(x.data());

  ceres::Solver::Options so = solverOptions(o, sh.link, ordering);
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
  // Re-weighted by the fit's own residuals, and solved again.
  for (int pass = 0; pass < o.reweight_passes; ++pass) {
    reweight(sh, model, ps, x, logs, o);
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
  res.residuals = sh.active;
  res.cost = summary.final_cost;
  for (const auto& st : sh.states) res.segment_states.emplace_back(st.begin(), st.end());
  res.free_commands = sh.u.size();
  if (!sh.u.empty()) res.signals = filledSignals(logs, segs, sh.u);
  if (!o.fix_parameters && o.uncertainty) res.uncertainty = fitUncertainty(problem, sh, ps, x, summary.final_cost, o);
  scoreSolution(sh, model, ps, x, inv_sigma0, o, res);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace biped::identify
