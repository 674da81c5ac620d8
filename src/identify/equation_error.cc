#include "biped/identify/equation_error.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>

#include "biped/io/error.h"

namespace biped::identify {
namespace {

constexpr int kMaxParams = 12;
using Jet = ceres::Jet<double, kMaxParams>;

// Model torques at one row minus the measured ones `tau` (kernel-filtered), for scalar T.
template <typename T>
void rawResidual(const BipedModel& model, const ParameterSet& ps, const PreparedLog& L, size_t i,
                 const T* par, const T tau[2], T e[2]) {
  const ModelT<T> mt = modelWith<T>(model, ps, par, L.trunk_mass[i]);
  const SmoothedLog& s = L.smooth;
  T tq[2];
  dynamics::motorTorques(mt.in, mt.ankle, mt.knee, T(s.theta[0][i]), T(s.theta[1][i]),
                         T(s.omega[0][i]), T(s.omega[1][i]), T(s.alpha[0][i]), T(s.alpha[1][i]), tq);
  for (int j = 0; j < 2; ++j) e[j] = tau[j] - tq[j];
}

// The per-row residuals of one log and their derivatives (Ceres Jets through
// motorTorques), recomputed only when the parameters change: every filtered residual
// block of the log reads them. A fitted delay moves the measured side: the kernel
// torques are recomputed for it, with their derivative in the delay.
class RawResiduals {
 public:
  RawResiduals(const BipedModel& m, const ParameterSet& ps, const PreparedLog& L)
      : model_(m), ps_(ps), L_(L), p_(ps.size()) {
    const size_t n = L.log.size();
    e_.assign(2 * n, 0.0);
    J_.assign(2 * n * p_, 0.0);
    delay_index_[0] = ps.indexOf(Target::kAnkleDelay);
    delay_index_[1] = ps.indexOf(Target::kKneeDelay);
    for (int j = 0; j < 2; ++j) {
      tau_[j] = L.tau[j];
      delay_[j] = L.kernel_delay[j];
      dtau_[j].assign(n, 0.0);
    }
  }
  void update(const double* par, bool jac) {
    if (!last_.empty() && std::memcmp(last_.data(), par, p_ * sizeof(double)) == 0 && (have_jac_ || !jac))
      return;
    last_.assign(par, par + p_);
    have_jac_ = jac;
    for (int j = 0; j < 2; ++j) {
      const int q = delay_index_[j];
      if (q >= 0 && (par[q] != delay_[j] || !have_dtau_[j])) {
        delay_[j] = par[q];
        kernelTorques(L_, j, delay_[j], tau_[j], &dtau_[j]);
        have_dtau_[j] = true;
      }
    }
    const size_t n = L_.log.size();
    if (jac) {
      Jet pj[kMaxParams];
      for (size_t q = 0; q < p_; ++q) pj[q] = Jet(par[q], static_cast<int>(q));
      for (size_t i = 0; i < n; ++i) {
        if (!L_.usable[i]) continue;
        Jet tau[2], e[2];
        for (int j = 0; j < 2; ++j) {
          tau[j] = Jet(tau_[j][i]);
          if (delay_index_[j] >= 0) tau[j].v[delay_index_[j]] = dtau_[j][i];
        }
        rawResidual(model_, ps_, L_, i, pj, tau, e);
        for (int j = 0; j < 2; ++j) {
          e_[2 * i + j] = e[j].a;
          for (size_t q = 0; q < p_; ++q) J_[(2 * i + j) * p_ + q] = e[j].v[static_cast<int>(q)];
        }
      }
    } else {
      for (size_t i = 0; i < n; ++i) {
        if (!L_.usable[i]) continue;
        const double tau[2] = {tau_[0][i], tau_[1][i]};
        double e[2];
        rawResidual(model_, ps_, L_, i, par, tau, e);
        e_[2 * i] = e[0];
        e_[2 * i + 1] = e[1];
      }
    }
  }
  double e(size_t row, int j) const { return e_[2 * row + j]; }
  const double* J(size_t row, int j) const { return &J_[(2 * row + j) * p_]; }

 private:
  const BipedModel& model_;
  const ParameterSet& ps_;
  const PreparedLog& L_;
  size_t p_;
  std::vector<double> last_;
  bool have_jac_ = false;
  std::vector<double> e_, J_;
  int delay_index_[2] = {-1, -1};
  double delay_[2] = {0, 0};
  bool have_dtau_[2] = {false, false};
  std::vector<double> tau_[2], dtau_[2];
};

// One output row: the filtered residual of each equation with a known torque, scaled
// by that equation's residual spread.
class FilteredCost final : public ceres::CostFunction {
 public:
  FilteredCost(RawResiduals* raw, const PreparedLog::Output* out, const bool use[2],
               const double inv_sigma[2], size_t p)
      : raw_(raw), out_(out), p_(p) {
    for (int j = 0; j < 2; ++j)
      if (use[j]) {
        eq_.push_back(j);
        inv_sigma_.push_back(inv_sigma[j]);
      }
    set_num_residuals(static_cast<int>(eq_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(p));
  }
  bool Evaluate(double const* const* par, double* r, double** jac) const override {
    const bool want = jac && jac[0];
    raw_->update(par[0], want);
    for (size_t k = 0; k < eq_.size(); ++k) {
      double acc = 0.0;
      for (const auto& [row, w] : out_->weights) acc += w * raw_->e(row, eq_[k]);
      r[k] = acc * inv_sigma_[k];
      if (want) {
        double* g = jac[0] + k * p_;
        std::fill(g, g + p_, 0.0);
        for (const auto& [row, w] : out_->weights) {
          const double* Jr = raw_->J(row, eq_[k]);
          for (size_t q = 0; q < p_; ++q) g[q] += w * Jr[q];
        }
        for (size_t q = 0; q < p_; ++q) g[q] *= inv_sigma_[k];
      }
    }
    return true;
  }

 private:
  RawResiduals* raw_;
  const PreparedLog::Output* out_;
  size_t p_;
  std::vector<int> eq_;
  std::vector<double> inv_sigma_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  return v[m];
}

}  // namespace

FitResult fitEquationError(const BipedModel& model, const ParameterSet& ps,
                           const std::vector<PreparedLog>& logs, const std::vector<double>& initial,
                           const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult res;
  res.method = "equation";
  const size_t p = ps.size();
  if (p > static_cast<size_t>(kMaxParams)) throw InputError("--fit: at most 12 parameters");
  std::vector<double> x = initial;
  x = ps.clamp(x);

  // Which equations carry data, and a first scale per equation (the torque's RMS).
  bool use[2] = {false, false};
  double scale[2] = {0, 0};
  size_t count[2] = {0, 0};
  for (const auto& L : logs) {
    const bool known[2] = {L.log.tau1_known, L.log.tau2_known};
    for (const auto& o : L.outputs)
      for (int j = 0; j < 2; ++j)
        if (known[j]) {
          use[j] = true;
          scale[j] += L.tau[j][o.row] * L.tau[j][o.row];
          ++count[j];
        }
  }
  for (int j = 0; j < 2; ++j) scale[j] = count[j] ? std::sqrt(scale[j] / count[j]) : 1.0;
  for (int j = 0; j < 2; ++j)
    if (!(scale[j] > 1e-9)) scale[j] = 1.0;  // a passive joint: torque identically 0

  double sigma[2] = {scale[0], scale[1]};
  std::vector<std::unique_ptr<RawResiduals>> raws;
  auto build = [&](bool robust, ceres::Problem& problem,
                   std::vector<std::vector<ceres::ResidualBlockId>>& ordered, size_t& nres) {
    ordered.clear();
    raws.clear();
    nres = 0;
    res.samples = 0;
    problem.AddParameterBlock(x.data(), static_cast<int>(p));
    ps.setBounds(problem, x.data());
    const double inv[2] = {1.0 / sigma[0], 1.0 / sigma[1]};
    for (const auto& L : logs) {
      ordered.emplace_back();
      raws.push_back(std::make_unique<RawResiduals>(model, ps, L));
      const bool known[2] = {L.log.tau1_known && use[0], L.log.tau2_known && use[1]};
      if (!known[0] && !known[1]) continue;
      for (const auto& o : L.outputs) {
        auto* cost = new FilteredCost(raws.back().get(), &o, known, inv, p);
        ceres::LossFunction* loss = robust ? new ceres::HuberLoss(options.huber) : nullptr;
        ordered.back().push_back(problem.AddResidualBlock(cost, loss, x.data()));
        nres += static_cast<size_t>(cost->num_residuals());
        ++res.samples;
      }
    }
    if (nres <= p)
      throw InputError("equation error: " + std::to_string(nres) + " residuals for " +
                       std::to_string(p) + " parameters (logs too short for the differentiator and filter windows?)");
  };
  auto solve = [&](bool robust, ceres::Problem& problem) {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = options.max_iterations;
    so.num_threads = 1;
    so.function_tolerance = 1e-10;
    so.parameter_tolerance = 1e-10;
    so.gradient_tolerance = 1e-12;
    so.minimizer_progress_to_stdout = options.verbose;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.summary += std::string("== equation error, ") + (robust ? "Huber" : "least squares") +
                   " stage ==\n" + summary.FullReport() + "\n";
    return summary;
  };

  // Stage 1: least squares with the torque scales; stage 2: each equation scaled by its
  // robust residual spread, Huber loss.
  {
    ceres::Problem problem;
    std::vector<std::vector<ceres::ResidualBlockId>> ordered;
    size_t nres = 0;
    build(false, problem, ordered, nres);
    solve(false, problem);
    BipedModel m = model;
    ps.apply(m, x);
    std::vector<double> r[2];
    for (const auto& L : logs) {
      const TorquePrediction tp = predictTorques(m, L);
      const bool known[2] = {L.log.tau1_known, L.log.tau2_known};
      for (int j = 0; j < 2; ++j)
        if (known[j])
          for (size_t i = 0; i < tp.t.size(); ++i)
            r[j].push_back(std::fabs(tp.measured[j][i] - tp.predicted[j][i]));
    }
    for (int j = 0; j < 2; ++j)
      if (use[j]) sigma[j] = std::max(1.4826 * median(r[j]), 1e-9 * scale[j]);
  }
  ceres::Problem problem;
  std::vector<std::vector<ceres::ResidualBlockId>> ordered;
  size_t nres = 0;
  build(true, problem, ordered, nres);
  const ceres::Solver::Summary summary = solve(true, problem);
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.cost = summary.final_cost;
  res.values = x;
  res.residuals = nres;

  // Neighbouring residuals share most of their differentiator and filter windows.
  UncertaintyOptions uo;
  uo.ordered_blocks = ordered;
  {
    std::vector<double> dts;
    for (const auto& L : logs)
      for (size_t i = 1; i < L.log.size(); ++i) dts.push_back(L.log.t[i] - L.log.t[i - 1]);
    const double dt = median(dts);
    const double H = logs.empty() ? 0.0 : logs.front().smooth_window_s + logs.front().filter_s;
    uo.hac_lag = dt > 0 ? static_cast<int>(std::ceil(2.0 * H / dt)) : 0;
  }
  std::vector<std::string> paths;
  std::vector<double> lower, upper;
  for (const auto& q : ps.params()) {
    paths.push_back(q.path);
    lower.push_back(q.lower);
    upper.push_back(q.upper);
  }
  res.uncertainty = computeUncertainty(problem, x.data(), paths, lower, upper, summary.final_cost, nres, p, uo);

  BipedModel fitted = model;
  ps.apply(fitted, x);
  double ss = 0;
  size_t n = 0;
  for (const auto& L : logs) {
    const TorquePrediction tp = predictTorques(fitted, L);
    const bool known[2] = {L.log.tau1_known, L.log.tau2_known};
    for (int j = 0; j < 2; ++j)
      if (known[j])
        for (size_t i = 0; i < tp.t.size(); ++i) {
          const double e = tp.measured[j][i] - tp.predicted[j][i];
          ss += e * e;
          ++n;
        }
  }
  res.rms_residual = n ? std::sqrt(ss / n) : 0.0;
  res.rms_units = "N m";
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

TorquePrediction predictTorques(const BipedModel& model, const PreparedLog& L) {
  TorquePrediction tp;
  const size_t n = L.log.size();
  // The measured side for the model's delays (the prepared one where they agree).
  std::vector<double> shifted[2];
  const std::vector<double>* tau[2] = {&L.tau[0], &L.tau[1]};
  const double delay[2] = {model.ankle.delay, model.knee.delay};
  for (int j = 0; j < 2; ++j)
    if (delay[j] != L.kernel_delay[j]) {
      kernelTorques(L, j, delay[j], shifted[j]);
      tau[j] = &shifted[j];
    }
  std::vector<double> pred(2 * n, 0.0);
  const auto ankle = dynamics::jointOf<double>(model.ankle);
  const auto knee = dynamics::jointOf<double>(model.knee);
  const SmoothedLog& s = L.smooth;
  for (size_t i = 0; i < n; ++i) {
    if (!L.usable[i]) continue;
    const auto in = dynamics::inertialOf<double>(model, L.trunk_mass[i]);
    dynamics::motorTorques(in, ankle, knee, s.theta[0][i], s.theta[1][i], s.omega[0][i], s.omega[1][i],
                           s.alpha[0][i], s.alpha[1][i], &pred[2 * i]);
  }
  for (const auto& o : L.outputs) {
    tp.t.push_back(L.log.t[o.row]);
    for (int j = 0; j < 2; ++j) {
      double m = 0, p = 0;
      for (const auto& [row, w] : o.weights) {
        m += w * (*tau[j])[row];
        p += w * pred[2 * row + j];
      }
      tp.measured[j].push_back(m);
      tp.predicted[j].push_back(p);
    }
  }
  return tp;
}

TorqueRmse torqueRmse(const BipedModel& model, const std::vector<PreparedLog>& logs, bool raw) {
  TorqueRmse out;
  double ss[2] = {0, 0};
  size_t n[2] = {0, 0};
  for (const auto& L : logs) {
    const TorquePrediction tp = predictTorques(model, L);
    const bool known[2] = {L.log.tau1_known, L.log.tau2_known};
    const std::vector<double>* rawtau[2] = {&L.log.tau1, &L.log.tau2};
    for (size_t k = 0; k < L.outputs.size(); ++k) {
      const size_t i = L.outputs[k].row;
      for (int j = 0; j < 2; ++j) {
        if (!known[j]) continue;
        const double meas = raw ? (*rawtau[j])[i] : tp.measured[j][k];
        const double e = meas - tp.predicted[j][k];
        ss[j] += e * e;
        ++n[j];
      }
    }
    out.samples += tp.t.size();
  }
  for (int j = 0; j < 2; ++j) out.joint[j] = n[j] ? std::sqrt(ss[j] / n[j]) : std::nan("");
  return out;
}

}  // namespace biped::identify
