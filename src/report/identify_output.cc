#include "report/identify_output.h"

#include <cmath>
#include <cstdio>

#include "biped/io/atomic_file.h"
#include "biped/report/svg_plot.h"

namespace biped::report {
namespace {

using identify::IdentifyResult;
using identify::ParameterEstimate;

io::Json estimatesJson(const std::vector<ParameterEstimate>& es, const std::vector<double>& prior,
                       const identify::ParameterSet& ps) {
  io::Json params = io::Json::object();
  for (const auto& e : es) {
    size_t i = 0;
    while (i < ps.size() && ps.params()[i].path != e.path) ++i;
    io::Json p = io::Json::object();
    p.set("value", e.value);
    if (e.identifiable) {
      p.set("std_error", e.std_error);
      io::Json ci = io::Json::array();
      ci.push(e.lo);
      ci.push(e.hi);
      p.set("ci95", ci);
    } else {
      // The data determine nothing about it: the value is the prior kept in the model.
      p.set("std_error", nullptr);
      p.set("ci95", nullptr);
    }
    p.set("identifiable", e.identifiable);
    p.set("weakly_determined", e.weakly_determined);
    p.set("at_bound", e.at_bound);
    p.set("trustworthy", e.trustworthy);
    if (e.prior_sigma > 0) {
      p.set("prior_sigma", e.prior_sigma);
      p.set("prior_dominated", e.prior_dominated);
    }
    p.set("prior", i < prior.size() ? prior[i] : std::nan(""));
    if (i < ps.size()) p.set("unit", ps.params()[i].unit);
    if (!e.note.empty()) p.set("note", e.note);
    params.set(e.path, p);
  }
  return params;
}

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

io::Json validationJson(const identify::Validation& v) {
  io::Json j = io::Json::object();
  j.set("done", v.done);
  j.set("passed", v.passed);
  j.set("max_lag_rows", v.max_lag);
  j.set("level", v.level);
  io::Json f = io::Json::array();
  for (const auto& s : v.findings) f.push(s);
  j.set("findings", f);
  io::Json tests = io::Json::array();
  for (const auto& t : v.tests) {
    io::Json x = io::Json::object();
    x.set("log", t.log);
    x.set("channel", t.channel);
    x.set("samples", static_cast<unsigned long>(t.samples));
    x.set("band99", t.band);
    x.set("autocorrelation", io::Json::arrayOf(t.r));
    x.set("portmanteau", t.statistic);
    x.set("limit", t.limit);
    x.set("worst_lag", t.worst_lag);
    x.set("white", t.passed);
    io::Json cross = io::Json::object();
    for (const auto& c : t.cross) {
      io::Json y = io::Json::object();
      y.set("lags", "-" + std::to_string(v.max_lag) + ".." + std::to_string(v.max_lag));
      y.set("correlation", io::Json::arrayOf(c.r));
      y.set("statistic", c.statistic);
      y.set("limit", c.limit);
      y.set("worst_lag", c.worst_lag);
      y.set("passed", c.passed);
      cross.set(c.input, y);
    }
    x.set("cross", cross);
    tests.push(x);
  }
  j.set("tests", tests);
  return j;
}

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

io::Json identifyJson(const IdentifyResult& r) {
  const auto& f = r.final();
  io::Json j = io::Json::object();
  j.set("parameters", estimatesJson(r.estimates, r.prior_values, r.params));
  j.set("rms_residual", f.rms_residual);
  j.set("samples", static_cast<unsigned long>(f.samples));
  j.set("converged", f.converged);
  j.set("method", r.has_equation && r.has_output ? "both" : f.method);
  j.set("rms_residual_units", f.rms_units);
  j.set("residual_sigma2", f.uncertainty.sigma2);
  j.set("reciprocal_condition", f.uncertainty.reciprocal_condition);
  j.set("covariance_estimator", f.uncertainty.sandwich ? "sandwich" : "white");
  j.set("covariance_inflation", f.uncertainty.inflation);
  io::Json cov = io::Json::object();
  io::Json names = io::Json::array();
  for (const auto& p : r.covariance_paths) names.push(p);
  cov.set("parameters", names);
  io::Json m = io::Json::array();
  for (const auto& row : r.covariance) m.push(io::Json::arrayOf(row));
  cov.set("matrix", m);
  j.set("covariance", cov);
  if (!f.uncertainty.correlation.empty()) {
    io::Json corr = io::Json::array();
    for (const auto& row : f.uncertainty.correlation) corr.push(io::Json::arrayOf(row));
    j.set("correlation", corr);
  }
  j.set("validation", validationJson(r.validation));
  if (!r.starts.empty()) {
    io::Json st = io::Json::array();
    for (const auto& s : r.starts) {
      io::Json x = io::Json::object();
      x.set("from", s.from);
      x.set("start", io::Json::arrayOf(s.start));
      x.set("values", io::Json::arrayOf(s.values));
      x.set("cost", s.cost);
      x.set("converged", s.converged);
      st.push(x);
    }
    j.set("output_error_starts", st);
  }
  io::Json warn = io::Json::array();
  for (const auto& w : r.warnings) warn.push(w);
  j.set("warnings", warn);
  io::Json notes = io::Json::array();
  for (const auto& n : r.log_notes) notes.push(n);
  j.set("logs", notes);
  if (r.has_equation && r.has_output) {
    io::Json e = io::Json::object();
    e.set("parameters", estimatesJson(r.equation.uncertainty.params, r.prior_values, r.params));
    e.set("rms_residual", r.equation.rms_residual);
    e.set("rms_residual_units", r.equation.rms_units);
    e.set("samples", static_cast<unsigned long>(r.equation.samples));
    e.set("converged", r.equation.converged);
    e.set("seconds", r.equation.seconds);
    j.set("equation_error", e);
  }
  double seconds = r.has_equation ? r.equation.seconds : 0.0;
  if (r.has_output) seconds = seconds + r.output.seconds;
  j.set("seconds", seconds);
  return j;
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

io::Json holdoutJson(const std::vector<identify::HoldoutScore>& rows, const std::vector<std::string>& logs) {
  io::Json v = io::Json::object();
  io::Json l = io::Json::array();
  for (const auto& s : logs) l.push(s);
  v.set("logs", l);
  auto score = [](const identify::TorqueScore& s) {
    io::Json m = io::Json::object();
    m.set("tau1_rmse", s.rmse[0]);
    m.set("tau2_rmse", s.rmse[1]);
    m.set("rmse", s.pooled);
    m.set("samples", static_cast<unsigned long>(s.samples));
    return m;
  };
  io::Json ms = io::Json::object();
  for (const auto& r : rows) {
    io::Json m = io::Json::object();
    m.set("biped", score(r.biped));
    m.set("dfki", score(r.dfki));
    ms.set(r.model, m);
  }
  v.set("models", ms);
  return v;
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

void writeIdentifyReport(const IdentifyResult& r, const std::vector<identify::PreparedLog>& logs,
                         const std::string& dir, const io::Json& extra) {
  io::ensureDirectory(dir);
  io::Json j = identifyJson(r);
  if (extra.isObject())
    for (const auto& [k, v] : extra.items()) j.set(k, v);
  io::writeFileAtomic(io::joinPath(dir, "identify.json"), j.dump(2) + "\n");
  std::string summary;
  if (r.has_equation) summary += r.equation.summary;
  if (r.has_output) summary += r.output.summary;
  io::writeFileAtomic(io::joinPath(dir, "ceres_summary.txt"), summary);
  if (logs.empty()) return;
  const identify::PreparedLog& L = logs.front();
  // The first 5 s of the first log: enough to see the fit, small enough to open.
  const double t_end = L.log.t.front() + 5.0;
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
  if (r.has_output) {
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
  const auto& v = r.validation;
  if (v.done) {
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
}

}  // namespace biped::report
