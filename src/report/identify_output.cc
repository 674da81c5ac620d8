#include "report/identify_output.h"

#include <cmath>
#include <cstdio>

#include "biped/io/atomic_file.h"
#include "biped/report/svg_plot.h"

namespace biped::report {
namespace {

using identify::IdentifyResult;
using identify::ParameterEstimate;

std::string flagsOf(const ParameterEstimate& e) {
  std::string f;
  auto add = [&](const char* w) { f += (f.empty() ? "" : ",") + std::string(w); };
  if (e.weakly_determined) add("weak");
  if (e.at_bound) add("at-bound");
  if (e.prior_dominated) add("prior-dominated");
  if (!e.trustworthy) add("untrusted");
  return f;
}

}  // namespace

std::string validationSummary(const identify::Validation& v) {
  if (!v.done) return "validation: not done (no output-error residuals for these logs)\n";
  std::string s;
  char buf[320];
  std::snprintf(buf, sizeof buf, "validation (residual tests, lags 1..%d rows, family-wise 1 %%): %s\n", v.max_lag,
                v.passed ? "passed" : "FAILED");
  s += buf;
  for (const auto& t : v.tests) {
    std::snprintf(buf, sizeof buf, "  %-7s whiteness %8.4g / %-8.4g %s", t.channel.c_str(), t.statistic, t.limit,
                  t.passed ? "ok" : "FAIL");
    s += buf;
    for (const auto& c : t.cross) {
      std::snprintf(buf, sizeof buf, "   x %s %8.4g / %-8.4g %s", c.input.c_str(), c.statistic, c.limit,
                    c.passed ? "ok" : "FAIL");
      s += buf;
    }
    s += "   (" + t.log + ")\n";
  }
  return s;
}

std::string identifyTable(const IdentifyResult& r) {
  const auto& f = r.final();
  std::string s;
  char buf[320];
  std::snprintf(buf, sizeof buf, "%-18s %12s %11s  %-27s %10s  %s\n", "parameter", "value", "std_error", "ci95",
                "prior", "flags");
  s += buf;
  for (size_t i = 0; i < r.estimates.size(); ++i) {
    const auto& e = r.estimates[i];
    const double prior = i < r.prior_values.size() ? r.prior_values[i] : std::nan("");
    if (e.identifiable) {
      std::snprintf(buf, sizeof buf, "%-18s %12.6g %11.3g  [%-11.6g, %11.6g]  %10.4g  %s\n", e.path.c_str(), e.value,
                    e.std_error, e.lo, e.hi, prior, flagsOf(e).c_str());
    } else {
      std::snprintf(buf, sizeof buf, "%-18s %12.6g %11s  %-27s %10.4g  %s\n", e.path.c_str(), e.value, "-",
                    "UNIDENTIFIABLE (prior)", prior, flagsOf(e).c_str());
    }
    s += buf;
  }
  double seconds = (r.has_equation ? r.equation.seconds : 0.0) + (r.has_output ? r.output.seconds : 0.0);
  std::snprintf(buf, sizeof buf, "rms_residual %.4g %s, samples %zu, converged %s, method %s, %.3f s\n",
                f.rms_residual, f.rms_units.c_str(), f.samples, f.converged ? "true" : "false",
                r.has_equation && r.has_output ? "both (equation error, then output error)" : f.method.c_str(),
                seconds);
  s += buf;
  return s;
}

std::string holdoutTable(const std::vector<identify::HoldoutScore>& rows) {
  std::string s;
  char buf[320];
  std::snprintf(buf, sizeof buf, "%-44s %9s %9s %9s   %9s %9s %9s\n", "held-out torque RMSE [N m]", "biped 1",
                "biped 2", "biped", "dfki 1", "dfki 2", "dfki");
  s += buf;
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%-44s %9.4f %9.4f %9.4f   %9.4f %9.4f %9.4f\n", r.model.c_str(), r.biped.rmse[0],
                  r.biped.rmse[1], r.biped.pooled, r.dfki.rmse[0], r.dfki.rmse[1], r.dfki.pooled);
    s += buf;
  }
  return s;
}

namespace {

// The first 5 s of the first log: enough to see the fit, small enough to open.
constexpr double kPlotSpanS = 5.0;

// Measured against predicted torque, and the residuals of both models.
void writeTorquePlots(const IdentifyResult& r, const identify::PreparedLog& L, const std::string& dir) {
  const double t_end = L.log.t.front() + kPlotSpanS;
  auto head = [&](std::vector<double>& t, std::vector<double>* ys[], int k) {
    size_t n = 0;
    while (n < t.size() && !(t[n] > t_end)) ++n;
    t.resize(n);
    for (int i = 0; i < k; ++i) ys[i]->resize(n);
  };
  identify::TorquePrediction tp = identify::predictTorques(r.calibrated, L);
  identify::TorquePrediction t0 = identify::predictTorques(r.prior, L);
  {
    std::vector<double>* a[4] = {&tp.measured[0], &tp.measured[1], &tp.predicted[0], &tp.predicted[1]};
    std::vector<double>* b[4] = {&t0.measured[0], &t0.measured[1], &t0.predicted[0], &t0.predicted[1]};
    head(tp.t, a, 4);
    head(t0.t, b, 4);
  }
  const char* names[2] = {"tau1 (ankle)", "tau2 (knee)"};
  SvgPlot fit("Measured vs predicted torque, first 5 s of " + L.log.source, "time [s]", "torque [N m]");
  SvgPlot res("Torque residual (measured - predicted), first 5 s of " + L.log.source, "time [s]", "residual [N m]");
  for (int jn = 0; jn < 2; ++jn) {
    const bool known = jn == 0 ? L.log.tau1_known : L.log.tau2_known;
    if (!known) continue;
    std::vector<double> e(tp.t.size()), e0(tp.t.size());
    for (size_t i = 0; i < tp.t.size(); ++i) {
      e[i] = tp.measured[jn][i] - tp.predicted[jn][i];
      e0[i] = t0.measured[jn][i] - t0.predicted[jn][i];
    }
    fit.add({std::string(names[jn]) + " measured (filtered)", tp.t, tp.measured[jn], ""});
    fit.add({std::string(names[jn]) + " predicted, calibrated", tp.t, tp.predicted[jn], "", false, true});
    res.add({std::string(names[jn]) + ", calibrated model", tp.t, e, ""});
    res.add({std::string(names[jn]) + ", prior model", tp.t, e0, "", false, true});
  }
  fit.write(io::joinPath(dir, "torque_fit.svg"));
  res.write(io::joinPath(dir, "torque_residuals.svg"));
}

// Measured against simulated angles along the output-error segments.
void writeAnglePlot(const IdentifyResult& r, const identify::PreparedLog& L, const std::string& dir) {
  const double t_end = L.log.t.front() + kPlotSpanS;
  identify::AnglePrediction ap =
      identify::predictAngles(r.calibrated, L, r.output_options, &r.output.segment_states,
                              r.output.signals.empty() ? nullptr : &r.output.signals.front());
  size_t n = 0;  // NaN separators between segments count as inside the window
  while (n < ap.t.size() && !(ap.t[n] > t_end)) ++n;
  ap.t.resize(n);
  for (int jn = 0; jn < 2; ++jn) {
    ap.measured[jn].resize(n);
    ap.predicted[jn].resize(n);
  }
  SvgPlot a("Measured vs simulated angles (output-error segments), first 5 s of " + L.log.source, "time [s]",
            "angle [rad]");
  a.add({"theta1 measured", ap.t, ap.measured[0], "", true});
  a.add({"theta1 simulated", ap.t, ap.predicted[0], ""});
  a.add({"theta2 measured", ap.t, ap.measured[1], "", true});
  a.add({"theta2 simulated", ap.t, ap.predicted[1], ""});
  a.write(io::joinPath(dir, "angle_fit.svg"));
}

// Residual tests: autocorrelation of each channel and cross-correlation with each
// input, with the 99 % band, for the first log.
void writeValidationPlot(const identify::Validation& v, const identify::PreparedLog& L, const std::string& dir) {
  std::vector<SvgPlot> plots;
  for (const auto& t : v.tests) {
    if (t.log != L.log.source) continue;
    SvgPlot p("Residual " + t.channel + ": autocorrelation and cross-correlation with the inputs", "lag [rows]",
              "correlation");
    std::vector<double> lags, cl;
    for (int k = 0; k <= v.max_lag; ++k) lags.push_back(k);
    p.add({"autocorrelation r_e(k)", lags, t.r, "", true});
    for (const auto& c : t.cross) {
      std::vector<double> xl;
      for (int k = -v.max_lag; k <= v.max_lag; ++k) xl.push_back(k);
      p.add({"r_e," + c.input + "(k) (input k rows earlier)", xl, c.r, "", true});
    }
    p.hline(t.band, "99 %").hline(-t.band);
    p.subtitle(std::string(t.passed ? "white" : "NOT white") + "; lags k > 0 of the cross-correlation are tested");
    plots.push_back(p);
  }
  if (!plots.empty())
    writeStack(io::joinPath(dir, "validation.svg"), plots,
               std::string("Model validation, ") + L.log.source + ": " + (v.passed ? "passed" : "FAILED"));
}

}  // namespace

void writeIdentifyReport(const IdentifyResult& r, const identify::Result& result,
                         const std::vector<identify::PreparedLog>& logs, const std::string& dir) {
  io::ensureDirectory(dir);
  identify::writeResult(io::joinPath(dir, "identify.json"), result);
  std::string summary;
  if (r.has_equation) summary += r.equation.summary;
  if (r.has_output) summary += r.output.summary;
  io::writeFileAtomic(io::joinPath(dir, "ceres_summary.txt"), summary);
  if (logs.empty()) return;
  const identify::PreparedLog& L = logs.front();
  writeTorquePlots(r, L, dir);
  if (r.has_output) writeAnglePlot(r, L, dir);
  if (r.validation.done) writeValidationPlot(r.validation, L, dir);
}

}  // namespace biped::report
