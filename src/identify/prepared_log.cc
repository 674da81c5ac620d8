#include "biped/identify/prepared_log.h"

#include <cmath>
#include <cstdio>

#include "biped/core/error.h"
#include "biped/model/mass_schedule.h"

namespace biped::identify {

PreparedLog prepareLog(MotionLog log, const BipedModel& model, const DifferentiatorOptions& d) {
  PreparedLog p;
  p.smooth = smoothLog(log, d);
  // Check the velocity columns against the angles' own derivative.
  if (log.hasVelocities()) {
    const SmoothedLog& a = p.smooth;
    const std::vector<double>* om[2] = {&log.omega1, &log.omega2};
    const std::string names[2] = {log.omega1_column, log.omega2_column};
    const std::string thn[2] = {log.theta1_column, log.theta2_column};
    for (int j = 0; j < 2; ++j) {
      // Least-squares factor between the velocity column and the angles' derivative.
      double sxy = 0, sxx = 0, syy = 0;
      for (size_t i = 0; i < log.size(); ++i) {
        if (!a.complete[i] || a.outlier[i]) continue;
        sxy += (*om[j])[i] * a.omega_from_angles[j][i];
        sxx += a.omega_from_angles[j][i] * a.omega_from_angles[j][i];
        syy += (*om[j])[i] * (*om[j])[i];
      }
      if (!(sxx > 0) || !(syy > 0)) continue;
      const double factor = sxy / sxx;
      const double corr = sxy / std::sqrt(sxx * syy);
      // Only judge where the motion is clearly above the noise.
      if (std::fabs(corr) < 0.5) continue;
      if (factor < 0.5 || factor > 2.0) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.3g", factor);
        throw InputError(log.where(0) + ": column '" + names[j] + "' (omega" +
                         std::to_string(j + 1) + ") is " + buf + " times the time derivative of '" +
                         thn[j] + "' (theta" + std::to_string(j + 1) +
                         "): the units, scale or sign in the column map disagree");
      }
    }
  }
  const std::vector<double>* cols[2] = {&log.tau1, &log.tau2};
  if (log.timing == TorqueTiming::kHeldSampled) {
    std::vector<const std::vector<double>*> known;
    if (log.tau1_known) known.push_back(&log.tau1);
    if (log.tau2_known) known.push_back(&log.tau2);
    p.clock = findHeldCommandClock(log.t, known, log.controller_rate_hz);
    for (int j = 0; j < 2; ++j) p.torque[j] = heldSampledSignal(log.t, *cols[j], p.clock);
  } else {
    for (int j = 0; j < 2; ++j) p.torque[j] = rowSignal(log.t, *cols[j], log.timing == TorqueTiming::kSample);
  }
  p.smooth_window_s = d.half_window_s;
  p.filter_s = d.filter_s;
  const size_t n = log.size();
  p.usable.resize(n);
  std::vector<uint8_t> rejected(n);
  for (size_t i = 0; i < n; ++i) {
    p.usable[i] = p.smooth.complete[i] && !p.smooth.outlier[i];
    rejected[i] = !p.usable[i];
  }
  const double reach = d.half_window_s + d.filter_s;
  const double tol = 1e-9 * (1.0 + reach);
  for (size_t i = 0; i < n; ++i) {
    if (!p.usable[i]) continue;
    PreparedLog::Output o;
    o.row = i;
    if (d.filter_s > 0) {
      if (log.t[i] - log.t.front() < reach - tol || log.t.back() - log.t[i] < reach - tol) continue;
      const LocalWeights lw = localPolynomialWeights(log.t, i, d.filter_s, d.filter_degree, &rejected);
      for (size_t j = lw.lo; j <= lw.hi; ++j)
        if (p.usable[j] && lw.w[0][j - lw.lo] != 0.0) o.weights.emplace_back(j, lw.w[0][j - lw.lo]);
    } else {
      o.weights.emplace_back(i, 1.0);
    }
    p.outputs.push_back(std::move(o));
  }
  p.trunk_mass = log.trunk_mass;
  if (p.trunk_mass.empty()) {
    const MassSchedule sched = MassSchedule::fromModel(model);
    p.trunk_mass.resize(log.size());
    for (size_t i = 0; i < log.size(); ++i)
      p.trunk_mass[i] = sched.massAt(log.t[i], p.smooth.theta[0][i], p.smooth.theta[1][i]);
  }
  p.log = std::move(log);
  p.kernel_delay[0] = model.ankle.delay;
  p.kernel_delay[1] = model.knee.delay;
  for (int j = 0; j < 2; ++j) kernelTorques(p, j, p.kernel_delay[j], p.tau[j]);
  return p;
}

void kernelTorques(const PreparedLog& L, int joint, double delay, std::vector<double>& value,
                   std::vector<double>* derivative) {
  const size_t n = L.log.size();
  value.assign(n, 0.0);
  if (derivative) derivative->assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    if (!L.smooth.complete[i]) continue;
    kernelIntegral(L.smooth.kernel[i], L.torque[joint], L.log.t[i], delay, &value[i],
                   derivative ? &(*derivative)[i] : nullptr);
  }
}

}  // namespace biped::identify
