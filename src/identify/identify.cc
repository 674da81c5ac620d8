#include "biped/identify/identify.h"

#include <cmath>
#include <cstdio>

#include "biped/io/atomic_file.h"
#include "biped/io/error.h"
#include "biped/report/svg_plot.h"

namespace biped::identify {
namespace {

std::string g(double v, int prec = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

io::Json estimatesJson(const std::vector<ParameterEstimate>& es, const std::vector<double>& prior,
                       const ParameterSet& ps) {
  io::Json params = io::Json::object();
  for (size_t k = 0; k < es.size(); ++k) {
    const auto& e = es[k];
    size_t i = 0;
    while (i < ps.size() && ps.params()[i].path != e.path) ++i;
    io::Json p = io::Json::object();
    if (e.identifiable) {
      p.set("value", e.value);
      p.set("std_error", e.std_error);
      io::Json ci = io::Json::array();
      ci.push(e.lo);
      ci.push(e.hi);
      p.set("ci95", ci);
    } else {
      // No meaningless uncertainty: the value is the one written to the calibrated model
      // (the prior where the data cannot see the parameter), with no error bar.
      p.set("value", e.value);
      p.set("std_error", nullptr);
      p.set("ci95", nullptr);
    }
    p.set("identifiable", e.identifiable);
    p.set("prior", i < prior.size() ? prior[i] : std::nan(""));
    if (!e.note.empty()) p.set("note", e.note);
    params.set(e.path, p);
  }
  return params;
}

}  // namespace

IdentifyResult identify(const BipedModel& model, const std::vector<PreparedLog>& logs,
                        const IdentifyOptions& o) {
  if (o.method != "equation" && o.method != "output" && o.method != "both")
    throw InputError("--method '" + o.method + "': expected equation, output or both");
  if (logs.empty()) throw InputError("identify: no logs given");
  IdentifyResult r;
  r.prior = model;
  r.output_options = o.output;
  r.params = ParameterSet::parse(o.fit);
  r.prior_values = r.params.values(model);
  if (r.params.fitsTrunkMass())
    for (const auto& L : logs)
      if (!L.log.trunk_mass.empty())
        for (size_t i = 1; i < L.log.size(); ++i)
          if (L.log.trunk_mass[i] != L.log.trunk_mass[0])
            throw InputError(L.log.where(i) + ": column 'trunk_mass' varies; trunk.mass can only be "
                             "fitted on logs with a constant trunk mass");
  for (const auto& L : logs) {
    const auto& s = L.smooth;
    r.log_notes.push_back(L.log.source + ": " + std::to_string(L.log.size()) + " rows, " +
                          g(L.log.t.back() - L.log.t.front(), 4) + " s, noise theta " +
                          g(s.angle_noise[0], 3) + "/" + g(s.angle_noise[1], 3) + " rad" +
                          (L.log.hasVelocities() ? ", omega " + g(s.rate_noise[0], 3) + "/" +
                                                       g(s.rate_noise[1], 3) + " rad/s"
                                                 : ", no velocity columns") +
                          ", " + std::to_string(s.outliers) + " outlier rows, derivatives from " +
                          (s.rates_used ? "rates" : "angles") + ", torque " + timingName(L.log.timing));
  }
  // Fit; parameters the data cannot see or separate (structural) are then fixed at
  // the prior and the others refitted, so the calibrated model stays consistent.
  auto run = [&](const ParameterSet& ps) {
    std::vector<double> start = ps.values(model);
    r.has_equation = r.has_output = false;
    if (o.method != "output") {
      r.equation = fitEquationError(model, ps, logs, start, o.equation);
      r.has_equation = true;
      start = r.equation.values;
    }
    if (o.method != "equation") {
      r.output = fitOutputError(model, ps, logs, start, o.output);
      r.has_output = true;
    }
  };
  run(r.params);
  std::vector<ParameterEstimate> est = r.final().uncertainty.params;
  std::vector<std::string> keep;
  for (const auto& e : est)
    if (!e.structural) keep.push_back(e.path);
  std::vector<ParameterEstimate> fixed;
  for (const auto& e : est)
    if (e.structural) fixed.push_back(e);
  if (!fixed.empty() && !keep.empty()) {
    std::string list;
    for (const auto& k : keep) list += (list.empty() ? "" : ",") + k;
    std::string names;
    for (const auto& f : fixed) names += (names.empty() ? "" : ", ") + f.path;
    r.warnings.push_back("refitted without " + names + " (kept at the prior: not identifiable from these logs)");
    run(ParameterSet::parse(list));
    est = r.final().uncertainty.params;
  }
  // Merge back in the order of --fit.
  r.estimates.clear();
  std::vector<double> written = r.prior_values;
  for (size_t i = 0; i < r.params.size(); ++i) {
    const std::string& path = r.params.params()[i].path;
    ParameterEstimate e;
    bool found = false;
    for (const auto& x : fixed)
      if (x.path == path) e = x, found = true;
    if (!found)
      for (const auto& x : est)
        if (x.path == path) e = x, found = true;
    if (!found) continue;
    if (e.structural) {
      e.value = r.prior_values[i];
      e.note += "; kept the prior";
    }
    written[i] = e.value;
    r.estimates.push_back(e);
  }
  r.calibrated = model;
  r.params.apply(r.calibrated, written);
  const FitResult& f = r.final();
  for (const auto& w : f.uncertainty.warnings) r.warnings.push_back(w);
  for (const auto& x : fixed) r.warnings.push_back(x.path + " " + x.note);
  if (!f.converged) r.warnings.push_back(f.method + " error fit did not converge (see the Ceres summary)");
  return r;
}

io::Json IdentifyResult::toJson() const {
  const FitResult& f = final();
  io::Json j = io::Json::object();
  j.set("parameters", estimatesJson(estimates, prior_values, params));
  j.set("rms_residual", f.rms_residual);
  j.set("samples", static_cast<unsigned long>(f.samples));
  j.set("converged", f.converged);
  j.set("method", has_equation && has_output ? "both" : f.method);
  j.set("rms_residual_units", f.rms_units);
  j.set("residual_sigma2", f.uncertainty.sigma2);
  j.set("reciprocal_condition", f.uncertainty.reciprocal_condition);
  if (!f.uncertainty.correlation.empty()) {
    io::Json corr = io::Json::array();
    for (const auto& row : f.uncertainty.correlation) corr.push(io::Json::arrayOf(row));
    j.set("correlation", corr);
  }
  io::Json warn = io::Json::array();
  for (const auto& w : warnings) warn.push(w);
  j.set("warnings", warn);
  io::Json notes = io::Json::array();
  for (const auto& n : log_notes) notes.push(n);
  j.set("logs", notes);
  if (has_equation && has_output) {
    io::Json e = io::Json::object();
    e.set("parameters", estimatesJson(equation.uncertainty.params, prior_values, params));
    e.set("rms_residual", equation.rms_residual);
    e.set("rms_residual_units", equation.rms_units);
    e.set("samples", static_cast<unsigned long>(equation.samples));
    e.set("converged", equation.converged);
    e.set("seconds", equation.seconds);
    j.set("equation_error", e);
  }
  j.set("seconds", (has_equation ? equation.seconds : 0.0) + (has_output ? output.seconds : 0.0));
  return j;
}

std::string IdentifyResult::table() const {
  const FitResult& f = final();
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-18s %12s %11s  %-26s %10s\n", "parameter", "value", "std_error",
                "ci95", "prior");
  s += buf;
  for (size_t i = 0; i < estimates.size(); ++i) {
    const auto& e = estimates[i];
    if (e.identifiable) {
      std::snprintf(buf, sizeof buf, "%-18s %12.6g %11.3g  [%-11.6g, %11.6g] %10.4g\n", e.path.c_str(),
                    e.value, e.std_error, e.lo, e.hi, prior_values[i]);
    } else {
      std::snprintf(buf, sizeof buf, "%-18s %12.6g %11s  %-26s %10.4g\n", e.path.c_str(), e.value,
                    "-", e.structural ? "UNIDENTIFIABLE (prior)" : "UNRESOLVED (no interval)",
                    prior_values[i]);
    }
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "rms_residual %.4g %s, samples %zu, converged %s, method %s, %.3f s\n",
                f.rms_residual, f.rms_units.c_str(), f.samples, f.converged ? "true" : "false",
                has_equation && has_output ? "both (equation error, then output error)" : f.method.c_str(),
                (has_equation ? equation.seconds : 0.0) + (has_output ? output.seconds : 0.0));
  s += buf;
  return s;
}

std::vector<ValidationRow> validate(const std::vector<std::pair<std::string, BipedModel>>& models,
                                    const std::vector<PreparedLog>& logs) {
  std::vector<ValidationRow> rows;
  for (const auto& [name, m] : models) {
    ValidationRow row;
    row.model = name;
    const TorqueRmse f = torqueRmse(m, logs, false);
    const TorqueRmse raw = torqueRmse(m, logs, true);
    double ss = 0, ssr = 0;
    int joints = 0;
    for (int j = 0; j < 2; ++j) {
      row.rmse[j] = f.joint[j];
      row.raw_rmse[j] = raw.joint[j];
      if (std::isfinite(f.joint[j])) {
        ss += f.joint[j] * f.joint[j];
        ssr += raw.joint[j] * raw.joint[j];
        ++joints;
      }
    }
    row.rmse_both = joints ? std::sqrt(ss / joints) : 0.0;
    row.raw_rmse_both = joints ? std::sqrt(ssr / joints) : 0.0;
    row.samples = f.samples;
    rows.push_back(row);
  }
  return rows;
}

io::Json validationJson(const std::vector<ValidationRow>& rows, const std::vector<std::string>& logs) {
  io::Json v = io::Json::object();
  io::Json l = io::Json::array();
  for (const auto& s : logs) l.push(s);
  v.set("logs", l);
  io::Json ms = io::Json::object();
  for (const auto& r : rows) {
    io::Json m = io::Json::object();
    m.set("tau1_rmse", r.rmse[0]);
    m.set("tau2_rmse", r.rmse[1]);
    m.set("rmse", r.rmse_both);
    m.set("tau1_rmse_raw", r.raw_rmse[0]);
    m.set("tau2_rmse_raw", r.raw_rmse[1]);
    m.set("rmse_raw", r.raw_rmse_both);
    m.set("samples", static_cast<unsigned long>(r.samples));
    ms.set(r.model, m);
  }
  v.set("models", ms);
  return v;
}

std::string validationTable(const std::vector<ValidationRow>& rows) {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-34s %9s %9s %9s   %9s %9s %9s %8s\n", "held-out torque RMSE [N m]",
                "tau1", "tau2", "both", "tau1 raw", "tau2 raw", "both raw", "samples");
  s += buf;
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%-34s %9.4f %9.4f %9.4f   %9.4f %9.4f %9.4f %8zu\n", r.model.c_str(),
                  r.rmse[0], r.rmse[1], r.rmse_both, r.raw_rmse[0], r.raw_rmse[1], r.raw_rmse_both,
                  r.samples);
    s += buf;
  }
  return s;
}

void writeReport(const IdentifyResult& r, const std::vector<PreparedLog>& logs, const std::string& dir,
                 const io::Json& extra) {
  io::ensureDirectory(dir);
  io::Json j = r.toJson();
  if (extra.isObject())
    for (const auto& [k, v] : extra.items()) j.set(k, v);
  io::writeFileAtomic(io::joinPath(dir, "identify.json"), j.dump(2) + "\n");
  std::string summary;
  if (r.has_equation) summary += r.equation.summary;
  if (r.has_output) summary += r.output.summary;
  io::writeFileAtomic(io::joinPath(dir, "ceres_summary.txt"), summary);
  if (logs.empty()) return;
  const PreparedLog& L = logs.front();
  // The first 5 s of the first log: enough to see the fit, small enough to open.
  const double t_end = L.log.t.front() + 5.0;
  auto head = [&](std::vector<double>& t, std::vector<double>* ys[], int k) {
    size_t n = 0;
    while (n < t.size() && !(t[n] > t_end)) ++n;
    t.resize(n);
    for (int i = 0; i < k; ++i) ys[i]->resize(n);
  };
  TorquePrediction tp = predictTorques(r.calibrated, L);
  TorquePrediction t0 = predictTorques(r.prior, L);
  {
    std::vector<double>* a[4] = {&tp.measured[0], &tp.measured[1], &tp.predicted[0], &tp.predicted[1]};
    std::vector<double>* b[4] = {&t0.measured[0], &t0.measured[1], &t0.predicted[0], &t0.predicted[1]};
    head(tp.t, a, 4);
    head(t0.t, b, 4);
  }
  const char* names[2] = {"tau1 (ankle)", "tau2 (knee)"};
  report::SvgPlot fit("Measured vs predicted torque, first 5 s of " + L.log.source, "time [s]",
                      "torque [N m]");
  report::SvgPlot res("Torque residual (measured - predicted), first 5 s of " + L.log.source,
                      "time [s]", "residual [N m]");
  for (int j = 0; j < 2; ++j) {
    const bool known = j == 0 ? L.log.tau1_known : L.log.tau2_known;
    if (!known) continue;
    std::vector<double> e(tp.t.size()), e0(tp.t.size());
    for (size_t i = 0; i < tp.t.size(); ++i) {
      e[i] = tp.measured[j][i] - tp.predicted[j][i];
      e0[i] = t0.measured[j][i] - t0.predicted[j][i];
    }
    fit.add({std::string(names[j]) + " measured (filtered)", tp.t, tp.measured[j], ""});
    fit.add({std::string(names[j]) + " predicted, calibrated", tp.t, tp.predicted[j], "", false, true});
    res.add({std::string(names[j]) + ", calibrated model", tp.t, e, ""});
    res.add({std::string(names[j]) + ", prior model", tp.t, e0, "", false, true});
  }
  fit.write(io::joinPath(dir, "torque_fit.svg"));
  res.write(io::joinPath(dir, "torque_residuals.svg"));
  if (r.has_output) {
    AnglePrediction ap = predictAngles(r.calibrated, L, r.output_options, &r.output.segment_states);
    {
      size_t n = 0;  // NaN separators between segments count as inside the window
      while (n < ap.t.size() && !(ap.t[n] > t_end)) ++n;
      ap.t.resize(n);
      for (int j = 0; j < 2; ++j) {
        ap.measured[j].resize(n);
        ap.predicted[j].resize(n);
      }
    }
    report::SvgPlot a("Measured vs simulated angles (output-error segments), first 5 s of " +
                          L.log.source,
                      "time [s]", "angle [rad]");
    a.add({"theta1 measured", ap.t, ap.measured[0], "", true});
    a.add({"theta1 simulated", ap.t, ap.predicted[0], ""});
    a.add({"theta2 measured", ap.t, ap.measured[1], "", true});
    a.add({"theta2 simulated", ap.t, ap.predicted[1], ""});
    a.write(io::joinPath(dir, "angle_fit.svg"));
  }
}

}  // namespace biped::identify
