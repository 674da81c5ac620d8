#include "biped/identify/log_consistency.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "biped/identify/validation.h"
#include "biped/io/format.h"

namespace biped::identify {
namespace {

std::string fmt(double v) { return io::formatGeneral(v, 3); }

// Cochran's Q of the used logs, its χ² limit, and the DerSimonian–Laird between-log
// spread; then the new-log interval around the joint fit's value.
void test(ParameterSpread& s, const ParameterEstimate& joint, double level) {
  double sw = 0, swx = 0, sw2 = 0;
  int n = 0;
  for (size_t i = 0; i < s.values.size(); ++i) {
    if (!s.used[i]) continue;
    const double w = 1.0 / (s.std_errors[i] * s.std_errors[i]);
    sw += w, swx += w * s.values[i], sw2 += w * w, ++n;
  }
  s.new_log_lo = joint.lo, s.new_log_hi = joint.hi;
  if (n < 2) return;
  const double mean = swx / sw;  // inverse-variance weighted
  for (size_t i = 0; i < s.values.size(); ++i)
    if (s.used[i]) s.q += (s.values[i] - mean) * (s.values[i] - mean) / (s.std_errors[i] * s.std_errors[i]);
  s.dof = n - 1;
  s.q_limit = chiSquareQuantile(1.0 - level, s.dof);
  s.consistent = s.q <= s.q_limit;
  const double tau2 = std::max(0.0, (s.q - s.dof) / (sw - sw2 / sw));
  s.between_sd = std::sqrt(tau2);
  const double half = 1.96 * std::sqrt(joint.std_error * joint.std_error + tau2);
  s.new_log_lo = joint.value - half, s.new_log_hi = joint.value + half;
}

}  // namespace

LogConsistency logConsistency(const BipedModel& model, const ParameterSet& ps,
                              const std::vector<PreparedLog>& logs, const std::vector<double>& start,
                              const std::vector<ParameterEstimate>& joint, const FitOptions& options) {
  LogConsistency c;
  if (logs.size() < 2) return c;
  c.done = true;
  // A log that cannot be fitted alone (too few rows for the window, say) sits out.
  std::vector<FitResult> alone(logs.size());
  std::vector<bool> fitted(logs.size(), false);
  for (size_t i = 0; i < logs.size(); ++i) {
    c.logs.push_back(logs[i].log.source);
    try {
      alone[i] = fitEquationError(model, ps, {logs[i]}, start, options);
      fitted[i] = alone[i].uncertainty.params.size() == ps.size();
    } catch (const std::exception& e) {
      c.notes.push_back(logs[i].log.source + ": not fitted alone (" + e.what() + ")");
    }
  }
  for (const ParameterEstimate& e : joint) {
    const int k = ps.indexOf(*targetOf(e.path));
    if (k < 0 || !e.identifiable) continue;
    ParameterSpread s;
    s.path = e.path;
    for (size_t i = 0; i < logs.size(); ++i) {
      const ParameterEstimate x = fitted[i] ? alone[i].uncertainty.params[static_cast<size_t>(k)] : ParameterEstimate{};
      const bool known = fitted[i] && x.identifiable;
      s.values.push_back(known ? x.value : std::nan(""));
      s.std_errors.push_back(known ? x.std_error : std::nan(""));
      s.used.push_back(known && !x.at_bound && x.std_error > 0 && std::isfinite(x.std_error));
    }
    test(s, e, c.level);
    c.params.push_back(std::move(s));
  }
  return c;
}

std::string consistencyWarning(const LogConsistency& c) {
  std::string list;
  for (const auto& s : c.params) {
    if (s.consistent) continue;
    list += (list.empty() ? "" : "; ") + s.path + " (Q " + fmt(s.q) + " > " + fmt(s.q_limit) + " on " +
            std::to_string(s.dof) + " dof, between-log spread " + fmt(s.between_sd) + ")";
  }
  if (list.empty()) return "";
  return "the logs disagree beyond their standard errors on " + list +
         ": these intervals hold for these logs, not for a new run (identify.json between_logs: new_log_ci95)";
}

}  // namespace biped::identify
