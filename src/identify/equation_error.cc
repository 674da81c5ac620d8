#include "biped/identify/equation_error.h"
#include "identify/covariance.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>

#include "biped/core/error.h"
#include "identify/bounded_solve.h"

namespace biped::identify {
namespace {

constexpr int kMaxParams = 12;

// Model torques at one row minus the measured ones `tau` (kernel-filtered), for scalar
// T, with the model's parameters `mt` (the row's trunk mass set here unless fitted).
template <typename T>
void rawResidual(ModelT<T>& mt, bool fit_m2, const PreparedLog& L, size_t i, const T tau[2], T e[2]) {
  if (!fit_m2) mt.in.m2 = T(L.trunk_mass[i]);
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
  RawResiduals(const BipedModel& m, const ParameterSet& ps, const PreparedLog& L, bool demean)
      : model_(m), ps_(ps), L_(L), p_(ps.size()), demean_(demean) {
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
    if (!jac) {
      ModelT<double> mt = modelWith<double>(model_, ps_, par, L_.trunk_mass.front());
      const bool fit_m2 = ps_.fitsTrunkMass();
      for (size_t i = 0; i < L_.log.size(); ++i) {
        if (!L_.usable[i]) continue;
        const double tau[2] = {tau_[0][i], tau_[1][i]};
        rawResidual(mt, fit_m2, L_, i, tau, &e_[2 * i]);
      }
    } else {
      switch (p_) {  // Jets of exactly the parameters' dimension
        case 1: jacobian<1>(par); break;
        case 2: jacobian<2>(par); break;
        case 3: jacobian<3>(par); break;
        case 4: jacobian<4>(par); break;
        case 5: jacobian<5>(par); break;
        case 6: jacobian<6>(par); break;
        case 7: jacobian<7>(par); break;
        case 8: jacobian<8>(par); break;
        case 9: jacobian<9>(par); break;
        case 10: jacobian<10>(par); break;
        case 11: jacobian<11>(par); break;
        default: jacobian<12>(par); break;
      }
    }
    if (demean_) removeMeans(jac);
  }
  // FitOptions::log_offsets: each equation's mean over the usable rows taken out of its
  // residuals (and Jacobian). The filter's weights sum to one, so a filtered residual
  // loses the same mean: the log's own constant offset, fitted and eliminated.
  void removeMeans(bool jac) {
    size_t n = 0;
    double mean[2] = {0, 0};
    std::vector<double> dmean(2 * p_, 0.0);
    for (size_t i = 0; i < L_.log.size(); ++i) {
      if (!L_.usable[i]) continue;
      ++n;
      for (int j = 0; j < 2; ++j) {
        mean[j] += e_[2 * i + j];
        if (jac)
          for (size_t q = 0; q < p_; ++q) dmean[j * p_ + q] += J_[(2 * i + j) * p_ + q];
      }
    }
    if (n == 0) return;
    for (int j = 0; j < 2; ++j) {
      mean[j] /= static_cast<double>(n);
      for (size_t q = 0; q < p_; ++q) dmean[j * p_ + q] /= static_cast<double>(n);
    }
    for (size_t i = 0; i < L_.log.size(); ++i) {
      if (!L_.usable[i]) continue;
      for (int j = 0; j < 2; ++j) {
        e_[2 * i + j] -= mean[j];
        if (jac)
          for (size_t q = 0; q < p_; ++q) J_[(2 * i + j) * p_ + q] -= dmean[j * p_ + q];
      }
    }
  }
  template <int N>
  void jacobian(const double* par) {
    using J = ceres::Jet<double, N>;
    J pj[N];
    for (size_t q = 0; q < p_; ++q) pj[q] = J(par[q], static_cast<int>(q));
    ModelT<J> mt = modelWith<J>(model_, ps_, pj, L_.trunk_mass.front());
    const bool fit_m2 = ps_.fitsTrunkMass();
    for (size_t i = 0; i < L_.log.size(); ++i) {
      if (!L_.usable[i]) continue;
      J tau[2], e[2];
      for (int j = 0; j < 2; ++j) {
        tau[j] = J(tau_[j][i]);
        if (delay_index_[j] >= 0) tau[j].v[delay_index_[j]] = dtau_[j][i];
      }
      rawResidual(mt, fit_m2, L_, i, tau, e);
      for (int j = 0; j < 2; ++j) {
        e_[2 * i + j] = e[j].a;
        for (size_t q = 0; q < p_; ++q) J_[(2 * i + j) * p_ + q] = e[j].v[static_cast<int>(q)];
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
  bool demean_;
  std::vector<double> last_;
  bool have_jac_ = false;
  std::vector<double> e_, J_;
  int delay_index_[2] = {-1, -1};
  double delay_[2] = {0, 0};
  bool have_dtau_[2] = {false, false};
  std::vector<double> tau_[2], dtau_[2];
};

// A run of consecutive output rows in one residual block (thousands of one-row blocks
// cost more in Ceres' bookkeeping than in arithmetic): the filtered residual of each
// equation with a known torque, scaled by that equation's residual spread, and for the
// robust stage passed through the square-root Huber transform per residual (its square
// is Huber's cost, so the minimum is the same as with a per-row HuberLoss).
class FilteredCost final : public ceres::CostFunction {
 public:
  FilteredCost(RawResiduals* raw, std::vector<const PreparedLog::Output*> outs, const bool use[2],
               const double inv_sigma[2], size_t p, double huber)
      : raw_(raw), outs_(std::move(outs)), p_(p), huber_(huber) {
    for (int j = 0; j < 2; ++j)
      if (use[j]) {
        eq_.push_back(j);
        inv_sigma_.push_back(inv_sigma[j]);
      }
    set_num_residuals(static_cast<int>(eq_.size() * outs_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(p));
  }
  bool Evaluate(double const* const* par, double* r, double** jac) const override {
    const bool want = jac && jac[0];
    raw_->update(par[0], want);
    size_t k = 0;
    double g[2][kMaxParams];
    for (const auto* out : outs_) {
      // Both equations in one pass over the filter's weights.
      double acc[2] = {0, 0};
      if (want) std::fill(&g[0][0], &g[0][0] + 2 * kMaxParams, 0.0);
      for (const auto& [row, w] : out->weights) {
        acc[0] += w * raw_->e(row, 0);
        acc[1] += w * raw_->e(row, 1);
        if (want) {
          const double* J0 = raw_->J(row, 0);
          const double* J1 = raw_->J(row, 1);
          for (size_t q = 0; q < p_; ++q) {
            g[0][q] += w * J0[q];
            g[1][q] += w * J1[q];
          }
        }
      }
      for (size_t e = 0; e < eq_.size(); ++e, ++k) {
        const double v = acc[eq_[e]] * inv_sigma_[e];
        double scale = 1.0;  // d r / d v
        if (huber_ > 0 && std::fabs(v) > huber_) {
          r[k] = (v < 0 ? -1.0 : 1.0) * std::sqrt(2 * huber_ * std::fabs(v) - huber_ * huber_);
          scale = huber_ / std::fabs(r[k]);
        } else {
          r[k] = v;
        }
        if (want)
          for (size_t q = 0; q < p_; ++q) jac[0][k * p_ + q] = g[eq_[e]][q] * inv_sigma_[e] * scale;
      }
    }
    return true;
  }

 private:
  RawResiduals* raw_;
  std::vector<const PreparedLog::Output*> outs_;
  size_t p_;
  double huber_;  // 0: plain least squares
  std::vector<int> eq_;
  std::vector<double> inv_sigma_;
};

constexpr size_t kRowsPerBlock = 32;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  return v[m];
}

}  // namespace

namespace {

// One equation-error fit: its problem's storage and its stages.
class EquationFit {
 public:
  EquationFit(const BipedModel& model, const ParameterSet& ps, const std::vector<PreparedLog>& logs,
              const std::vector<double>& initial, const FitOptions& options, FitResult& res)
      : model_(model), ps_(ps), logs_(logs), options_(options), res_(res), p_(ps.size()), x_(ps.clamp(initial)) {
    torqueScales();
    // Gaussian priors (--prior-sigma) centred on the model's values; their weight is
    // raised later to the sandwich's inflation, so data whose residuals correlate do not
    // outweigh the prior by the count of their residuals alone.
    centre_ = ps.values(model);
    for (const auto& q : ps.params()) prior_sigma_.push_back(q.prior_sigma);
  }

  // Stage 1: least squares with the torque scales; stage 2: each equation scaled by its
  // robust residual spread, Huber loss; then the covariance.
  void run() {
    {
      ceres::Problem problem;
      build(false, problem);
      solve(false, problem);
      robustScales();
    }
    ceres::Problem problem;
    build(true, problem);
    ceres::Solver::Summary summary = solve(true, problem);
    uncertainty(problem, summary);
    markPriors(res_.uncertainty, prior_sigma_);
    res_.converged = summary.termination_type == ceres::CONVERGENCE;
    res_.cost = summary.final_cost;
    res_.values = x_;
    res_.residuals = nres_;
    rmsResidual();
  }

 private:
  const BipedModel& model_;
  const ParameterSet& ps_;
  const std::vector<PreparedLog>& logs_;
  const FitOptions& options_;
  FitResult& res_;
  const size_t p_;
  std::vector<double> x_;
  bool use_[2] = {false, false};  // which equations carry data
  double scale_[2] = {0, 0};      // a first scale per equation: the torque's RMS
  double sigma_[2] = {0, 0};
  std::vector<std::unique_ptr<RawResiduals>> raws_;
  std::vector<double> centre_, prior_sigma_;
  double prior_weight_ = 1.0;  // read by the prior blocks at every evaluation
  std::vector<std::pair<ceres::ResidualBlockId, double>> prior_blocks_;
  std::vector<std::vector<ceres::ResidualBlockId>> ordered_;
  size_t nres_ = 0;

  void torqueScales() {
    size_t count[2] = {0, 0};
    for (const auto& L : logs_) {
      const bool known[2] = {L.log.tau1_known, L.log.tau2_known};
      for (const auto& o : L.outputs)
        for (int j = 0; j < 2; ++j)
          if (known[j]) {
            use_[j] = true;
            scale_[j] += L.tau[j][o.row] * L.tau[j][o.row];
            ++count[j];
          }
    }
    if (pooled()) {  // one RMS over both equations' torques
      scale_[0] = scale_[1] = scale_[0] + scale_[1];
      count[0] = count[1] = count[0] + count[1];
    }
    for (int j = 0; j < 2; ++j) scale_[j] = count[j] ? std::sqrt(scale_[j] / count[j]) : 1.0;
    for (int j = 0; j < 2; ++j)
      if (!(scale_[j] > 1e-9)) scale_[j] = 1.0;  // a passive joint: torque identically 0
    sigma_[0] = scale_[0];
    sigma_[1] = scale_[1];
  }

  void build(bool robust, ceres::Problem& problem) {
    ordered_.clear();
    raws_.clear();
    nres_ = 0;
    res_.samples = 0;
    problem.AddParameterBlock(x_.data(), static_cast<int>(p_));
    ps_.setBounds(problem, x_.data());
    const double inv[2] = {1.0 / sigma_[0], 1.0 / sigma_[1]};
    for (const auto& L : logs_) {
      ordered_.emplace_back();
      raws_.push_back(std::make_unique<RawResiduals>(model_, ps_, L, options_.log_offsets));
      const bool known[2] = {L.log.tau1_known && use_[0], L.log.tau2_known && use_[1]};
      if (!known[0] && !known[1]) continue;
      for (size_t b = 0; b < L.outputs.size(); b += kRowsPerBlock) {
        std::vector<const PreparedLog::Output*> outs;
        for (size_t k = b; k < std::min(L.outputs.size(), b + kRowsPerBlock); ++k) outs.push_back(&L.outputs[k]);
        auto* cost = new FilteredCost(raws_.back().get(), outs, known, inv, p_, robust ? options_.huber : 0.0);
        ordered_.back().push_back(problem.AddResidualBlock(cost, nullptr, x_.data()));
        nres_ += static_cast<size_t>(cost->num_residuals());
        res_.samples += outs.size();
      }
    }
    prior_blocks_ =
        addGaussianPriors(problem, x_.data(), static_cast<int>(p_), centre_, prior_sigma_, &prior_weight_);
    nres_ += prior_blocks_.size();
    if (nres_ <= p_)
      throw InputError("equation error: " + std::to_string(nres_) + " residuals for " + std::to_string(p_) +
                       " parameters (logs too short for the differentiator and filter windows?)");
  }

  ceres::Solver::Summary solve(bool robust, ceres::Problem& problem) {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = options_.max_iterations;
    so.num_threads = 1;
    so.function_tolerance = 1e-10;
    so.parameter_tolerance = 1e-10;
    so.gradient_tolerance = 1e-12;
    so.minimizer_progress_to_stdout = options_.verbose;
    BoundedSolve b = solveBounded(problem, x_.data(), ps_, so,
                                  std::string("== equation error, ") + (robust ? "Huber" : "least squares") + " stage");
    res_.summary += b.report;
    return b.summary;
  }

  // Each equation's scale: the robust spread of its residuals at the first fit.
  void robustScales() {
    BipedModel m = model_;
    ps_.apply(m, x_);
    std::vector<double> r[2];
    for (const auto& L : logs_) {
      const TorquePrediction tp = predictTorques(m, L);
      const bool known[2] = {L.log.tau1_known, L.log.tau2_known};
      for (int j = 0; j < 2; ++j) {
        if (!known[j] || tp.t.empty()) continue;
        double offset = 0;  // the log's own offset, when the fit leaves it out
        if (options_.log_offsets) {
          for (size_t i = 0; i < tp.t.size(); ++i) offset += tp.measured[j][i] - tp.predicted[j][i];
          offset /= static_cast<double>(tp.t.size());
        }
        for (size_t i = 0; i < tp.t.size(); ++i)
          r[j].push_back(std::fabs(tp.measured[j][i] - tp.predicted[j][i] - offset));
      }
    }
    if (pooled()) {  // one spread over both equations' residuals (their scales are one too)
      r[0].insert(r[0].end(), r[1].begin(), r[1].end());
      sigma_[0] = sigma_[1] = std::max(1.4826 * median(r[0]), 1e-9 * scale_[0]);
      return;
    }
    for (int j = 0; j < 2; ++j)
      if (use_[j]) sigma_[j] = std::max(1.4826 * median(r[j]), 1e-9 * scale_[j]);
  }
  // One scale for both equations (FitOptions::pooled_weights), where both carry data.
  bool pooled() const { return options_.pooled_weights && use_[0] && use_[1]; }

  // Neighbouring residuals share most of their differentiator and filter windows: the
  // lag of the sandwich in residual blocks of kRowsPerBlock rows.
  int hacLag() const {
    std::vector<double> dts;
    for (const auto& L : logs_)
      for (size_t i = 1; i < L.log.size(); ++i) dts.push_back(L.log.t[i] - L.log.t[i - 1]);
    const double dt = median(dts);
    const double H = logs_.empty() ? 0.0 : logs_.front().smooth_window_s + logs_.front().filter_s;
    return dt > 0 ? static_cast<int>(std::ceil(2.0 * H / dt / kRowsPerBlock)) : 0;
  }

  void uncertainty(ceres::Problem& problem, ceres::Solver::Summary& summary) {
    UncertaintyOptions uo;
    uo.ordered_blocks = ordered_;
    uo.hac_lag = hacLag();
    std::vector<std::string> paths;
    std::vector<double> lower, upper;
    for (const auto& q : ps_.params()) {
      paths.push_back(q.path);
      lower.push_back(q.lower);
      upper.push_back(q.upper);
    }
    uo.prior_blocks = prior_blocks_;
    res_.uncertainty = computeUncertainty(problem, x_.data(), paths, lower, upper, summary.final_cost, nres_, p_, uo);
    if (!prior_blocks_.empty() && res_.uncertainty.sandwich && res_.uncertainty.inflation > 1.0) {
      // The magnitude adjustment (uncertainty.h): the prior weighted by the inflation,
      // solved again, and its residuals' variance in the sandwich that weight.
      prior_weight_ = std::min(res_.uncertainty.inflation, 1e4);
      for (auto& b : uo.prior_blocks) b.second = prior_weight_;
      summary = solve(true, problem);
      res_.uncertainty =
          computeUncertainty(problem, x_.data(), paths, lower, upper, summary.final_cost, nres_, p_, uo);
    }
  }

  void rmsResidual() {
    BipedModel fitted = model_;
    ps_.apply(fitted, x_);
    double ss = 0;
    size_t n = 0;
    for (const auto& L : logs_) {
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
    res_.rms_residual = n ? std::sqrt(ss / n) : 0.0;
    res_.rms_units = "N m";
  }
};

}  // namespace

FitResult fitEquationError(const BipedModel& model, const ParameterSet& ps,
                           const std::vector<PreparedLog>& logs, const std::vector<double>& initial,
                           const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult res;
  res.method = "equation";
  if (ps.size() > static_cast<size_t>(kMaxParams)) throw InputError("IdentifyOptions::fit: at most 12 parameters");
  EquationFit(model, ps, logs, initial, options, res).run();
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
