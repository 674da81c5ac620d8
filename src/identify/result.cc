// identify.json (identify/result.h): the run's result as data, its one writer and its
// one reader.
#include "biped/identify/result.h"

#include <algorithm>

#include "biped/io/atomic_file.h"
#include "biped/core/error.h"

namespace biped::identify {
namespace {

std::vector<ResultParameter> parametersOf(const std::vector<ParameterEstimate>& es, const std::vector<double>& prior,
                                          const ParameterSet& ps) {
  std::vector<ResultParameter> out;
  for (const auto& e : es) {
    size_t i = 0;
    while (i < ps.size() && ps.params()[i].path != e.path) ++i;
    ResultParameter p;
    p.path = e.path;
    p.value = e.value;
    p.identifiable = e.identifiable;
    if (e.identifiable) p.std_error = e.std_error, p.lo = e.lo, p.hi = e.hi;
    p.weakly_determined = e.weakly_determined;
    p.at_bound = e.at_bound;
    p.trustworthy = e.trustworthy;
    p.prior_sigma = e.prior_sigma;
    p.prior_dominated = e.prior_dominated;
    if (i < prior.size()) p.prior = prior[i];
    if (i < ps.size()) p.unit = ps.params()[i].unit;
    p.note = e.note;
    out.push_back(p);
  }
  return out;
}

io::Json parametersJson(const std::vector<ResultParameter>& ps) {
  io::Json params = io::Json::object();
  for (const auto& e : ps) {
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
    p.set("prior", e.prior);
    if (!e.unit.empty()) p.set("unit", e.unit);
    if (!e.note.empty()) p.set("note", e.note);
    params.set(e.path, p);
  }
  return params;
}

io::Json strings(const std::vector<std::string>& v) {
  io::Json a = io::Json::array();
  for (const auto& s : v) a.push(s);
  return a;
}

io::Json matrix(const std::vector<std::vector<double>>& rows) {
  io::Json m = io::Json::array();
  for (const auto& row : rows) m.push(io::Json::arrayOf(row));
  return m;
}

io::Json startsJson(const std::vector<OutputStart>& starts) {
  io::Json st = io::Json::array();
  for (const auto& s : starts) {
    io::Json x = io::Json::object();
    x.set("from", s.from);
    x.set("start", io::Json::arrayOf(s.start));
    x.set("values", io::Json::arrayOf(s.values));
    x.set("cost", s.cost);
    x.set("converged", s.converged);
    st.push(x);
  }
  return st;
}

io::Json equationJson(const ResultEquationFit& f) {
  io::Json e = io::Json::object();
  e.set("parameters", parametersJson(f.parameters));
  e.set("rms_residual", f.rms_residual);
  e.set("rms_residual_units", f.rms_units);
  e.set("samples", static_cast<unsigned long>(f.samples));
  e.set("converged", f.converged);
  e.set("seconds", f.seconds);
  return e;
}

io::Json settingsJson(const ResultSettings& s) {
  io::Json trials = io::Json::array();
  for (const auto& t : s.trials) {
    io::Json x = io::Json::object();
    x.set("window", t.window);
    x.set("filter", t.filter);
    x.set("fit", t.fit);
    x.set("log_offsets", t.log_offsets);
    x.set("pooled_weights", t.pooled_weights);
    x.set("prior_sigma", t.prior_sigma);
    x.set("score", t.score);
    trials.push(x);
  }
  io::Json j = io::Json::object();
  j.set("mode", "auto");
  j.set("score", s.score);
  j.set("window", s.window);
  j.set("filter", s.filter);
  j.set("fit", s.fit);
  j.set("log_offsets", s.log_offsets);
  j.set("pooled_weights", s.pooled_weights);
  j.set("prior_sigma", s.prior_sigma);
  j.set("trials", trials);
  return j;
}

io::Json holdoutJson(const ResultHoldout& h) {
  io::Json v = io::Json::object();
  v.set("logs", strings(h.logs));
  auto score = [](const TorqueScore& s) {
    io::Json m = io::Json::object();
    m.set("tau1_rmse", s.rmse[0]);
    m.set("tau2_rmse", s.rmse[1]);
    m.set("rmse", s.pooled);
    m.set("samples", static_cast<unsigned long>(s.samples));
    return m;
  };
  io::Json ms = io::Json::object();
  for (const auto& r : h.models) {
    io::Json m = io::Json::object();
    m.set("biped", score(r.biped));
    m.set("dfki", score(r.dfki));
    ms.set(r.model, m);
  }
  v.set("models", ms);
  return v;
}

io::Json consistencyJson(const LogConsistency& c) {
  io::Json ps = io::Json::object();
  for (const auto& s : c.params) {
    io::Json x = io::Json::object();
    x.set("values", io::Json::arrayOf(s.values));
    x.set("std_errors", io::Json::arrayOf(s.std_errors));
    x.set("used", io::Json::arrayOf(s.used));
    x.set("q", s.q);
    x.set("dof", s.dof);
    x.set("q_limit", s.q_limit);
    x.set("consistent", s.consistent);
    x.set("between_sd", s.between_sd);
    x.set("new_log_ci95", io::Json::arrayOf(std::vector<double>{s.new_log_lo, s.new_log_hi}));
    ps.set(s.path, x);
  }
  io::Json j = io::Json::object();
  j.set("method", "equation");
  j.set("level", c.level);
  j.set("logs", strings(c.logs));
  j.set("parameters", ps);
  if (!c.notes.empty()) j.set("notes", strings(c.notes));
  return j;
}

io::Json residualTestJson(const ResidualTest& t, int max_lag) {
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
    y.set("lags", "-" + std::to_string(max_lag) + ".." + std::to_string(max_lag));
    y.set("correlation", io::Json::arrayOf(c.r));
    y.set("statistic", c.statistic);
    y.set("limit", c.limit);
    y.set("worst_lag", c.worst_lag);
    y.set("passed", c.passed);
    cross.set(c.input, y);
  }
  x.set("cross", cross);
  return x;
}

// The reader's checks: each failure names the file and the key.
struct Reader {
  const std::string& path;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(path + ": key '" + key + "': " + what);
  }
  double number(const io::Json& j, const std::string& key, double otherwise = 0.0) const {
    if (!j.has(key)) return otherwise;
    if (!j[key].isNumber()) fail(key, "expected a number");
    return j[key].number();
  }
  bool flag(const io::Json& j, const std::string& key, bool otherwise) const {
    if (!j.has(key)) return otherwise;
    if (j[key].type() != io::Json::Type::kBool) fail(key, "expected true or false");
    return j[key].boolean();
  }
  std::string text(const io::Json& j, const std::string& key) const {
    if (!j.has(key)) return "";
    if (j[key].type() != io::Json::Type::kString) fail(key, "expected a string");
    return j[key].string();
  }
  std::vector<std::string> texts(const io::Json& j, const std::string& key) const {
    std::vector<std::string> out;
    if (!j.has(key)) return out;
    if (!j[key].isArray()) fail(key, "expected a list of strings");
    for (size_t i = 0; i < j[key].size(); ++i) {
      if (j[key][i].type() != io::Json::Type::kString) fail(key, "expected a list of strings");
      out.push_back(j[key][i].string());
    }
    return out;
  }
  // A matrix of `rows` rows of `cols` numbers each.
  std::vector<std::vector<double>> numbers(const io::Json& m, const std::string& key, size_t rows, size_t cols,
                                           const std::string& shape) const {
    if (!m.isArray() || m.size() != rows) fail(key, shape);
    std::vector<std::vector<double>> out(rows, std::vector<double>(cols));
    for (size_t i = 0; i < rows; ++i) {
      if (!m[i].isArray() || m[i].size() != cols)
        fail(key, "row " + std::to_string(i) + ": expected " + std::to_string(cols) + " numbers");
      for (size_t k = 0; k < cols; ++k) {
        if (!m[i][k].isNumber()) fail(key, "row " + std::to_string(i) + ": expected numbers");
        out[i][k] = m[i][k].number();
      }
    }
    return out;
  }

  ResultParameter parameter(const std::string& name, const io::Json& p) const {
    const std::string key = "parameters." + name;
    if (!p.isObject() || !p.has("value") || !p["value"].isNumber()) fail(key + ".value", "expected a number");
    ResultParameter e;
    e.path = name;
    e.value = p["value"].number();
    e.identifiable = p.has("std_error") && p["std_error"].isNumber();
    if (e.identifiable) {
      e.std_error = p["std_error"].number();
      if (!(e.std_error >= 0)) fail(key + ".std_error", "must be >= 0");
    }
    if (p.has("ci95") && !p["ci95"].isNull()) {
      const io::Json& ci = p["ci95"];
      if (!ci.isArray() || ci.size() != 2 || !ci[0].isNumber() || !ci[1].isNumber())
        fail(key + ".ci95", "expected [lo, hi]");
      e.lo = ci[0].number(), e.hi = ci[1].number();
    }
    e.weakly_determined = flag(p, "weakly_determined", false);
    e.at_bound = flag(p, "at_bound", false);
    e.trustworthy = flag(p, "trustworthy", true);
    e.prior_sigma = number(p, "prior_sigma");
    e.prior_dominated = flag(p, "prior_dominated", false);
    if (p.has("prior") && !p["prior"].isNull()) e.prior = number(p, "prior");
    e.unit = text(p, "unit");
    e.note = text(p, "note");
    return e;
  }

  void covariance(const io::Json& c, Result& r) const {
    if (!c.isObject() || !c.has("parameters") || !c.has("matrix"))
      fail("covariance", "expected {\"parameters\": [...], \"matrix\": [[...]]}");
    const io::Json& cp = c["parameters"];
    if (!cp.isArray()) fail("covariance.parameters", "expected a list of parameter names");
    for (size_t i = 0; i < cp.size(); ++i) {
      if (cp[i].type() != io::Json::Type::kString) fail("covariance.parameters", "expected a list of parameter names");
      const std::string& name = cp[i].string();
      if (std::none_of(r.parameters.begin(), r.parameters.end(), [&](const ResultParameter& p) { return p.path == name; }))
        fail("covariance.parameters", "'" + name + "' is not under \"parameters\"");
      r.covariance_parameters.push_back(name);
    }
    const size_t m = cp.size();
    r.covariance = numbers(c["matrix"], "covariance.matrix", m, m,
                           "expected a square matrix with one row per covariance.parameters entry");
  }

  void validation(const io::Json& v, Validation& out) const {
    if (!v.isObject()) fail("validation", "expected an object");
    out.done = flag(v, "done", false);
    out.passed = flag(v, "passed", true);
    out.max_lag = static_cast<int>(number(v, "max_lag_rows"));
    out.level = number(v, "level", out.level);
    out.findings = texts(v, "findings");
  }
};

}  // namespace

Result resultOf(const IdentifyResult& r) {
  const auto& f = r.final();
  Result out;
  out.parameters = parametersOf(r.estimates, r.prior_values, r.params);
  out.rms_residual = f.rms_residual;
  out.samples = f.samples;
  out.converged = f.converged;
  out.method = r.has_equation && r.has_output ? "both" : f.method;
  out.rms_residual_units = f.rms_units;
  out.residual_sigma2 = f.uncertainty.sigma2;
  out.reciprocal_condition = f.uncertainty.reciprocal_condition;
  out.covariance_estimator = f.uncertainty.sandwich ? "sandwich" : "white";
  out.covariance_inflation = f.uncertainty.inflation;
  out.covariance_parameters = r.covariance_paths;
  out.covariance = r.covariance;
  out.correlation = f.uncertainty.correlation;
  out.validation = r.validation;
  out.starts = r.starts;
  out.warnings = r.warnings;
  out.logs = r.log_notes;
  out.between_logs = r.consistency;
  out.has_equation_error = r.has_equation && r.has_output;
  if (out.has_equation_error) {
    ResultEquationFit& e = out.equation_error;
    e.parameters = parametersOf(r.equation.uncertainty.params, r.prior_values, r.params);
    e.rms_residual = r.equation.rms_residual;
    e.rms_units = r.equation.rms_units;
    e.samples = r.equation.samples;
    e.converged = r.equation.converged;
    e.seconds = r.equation.seconds;
  }
  out.seconds = r.has_equation ? r.equation.seconds : 0.0;
  if (r.has_output) out.seconds = out.seconds + r.output.seconds;
  return out;
}

io::Json validationJson(const Validation& v) {
  io::Json j = io::Json::object();
  j.set("done", v.done);
  j.set("passed", v.passed);
  j.set("max_lag_rows", v.max_lag);
  j.set("level", v.level);
  j.set("findings", strings(v.findings));
  io::Json tests = io::Json::array();
  for (const auto& t : v.tests) tests.push(residualTestJson(t, v.max_lag));
  j.set("tests", tests);
  return j;
}

io::Json toJson(const Result& r) {
  io::Json j = io::Json::object();
  j.set("parameters", parametersJson(r.parameters));
  j.set("rms_residual", r.rms_residual);
  j.set("samples", static_cast<unsigned long>(r.samples));
  j.set("converged", r.converged);
  j.set("method", r.method);
  j.set("rms_residual_units", r.rms_residual_units);
  j.set("residual_sigma2", r.residual_sigma2);
  j.set("reciprocal_condition", r.reciprocal_condition);
  j.set("covariance_estimator", r.covariance_estimator);
  j.set("covariance_inflation", r.covariance_inflation);
  if (r.has_covariance) {
    io::Json cov = io::Json::object();
    cov.set("parameters", strings(r.covariance_parameters));
    cov.set("matrix", matrix(r.covariance));
    j.set("covariance", cov);
  }
  if (!r.correlation.empty()) j.set("correlation", matrix(r.correlation));
  j.set("validation", validationJson(r.validation));
  if (!r.starts.empty()) j.set("output_error_starts", startsJson(r.starts));
  j.set("warnings", strings(r.warnings));
  j.set("logs", strings(r.logs));
  if (r.has_equation_error) j.set("equation_error", equationJson(r.equation_error));
  j.set("seconds", r.seconds);
  if (r.has_settings) j.set("settings", settingsJson(r.settings));
  if (r.has_holdout) j.set("holdout", holdoutJson(r.holdout));
  if (r.between_logs.done) j.set("between_logs", consistencyJson(r.between_logs));
  return j;
}

void writeResult(const std::string& path, const Result& r) { io::writeFileAtomic(path, toJson(r).dump(2) + "\n"); }

Result readResult(const std::string& path) {
  const io::Json j = io::Json::parse(io::readFile(path), path);
  const Reader in{path};
  if (!j.isObject() || !j.has("parameters") || !j["parameters"].isObject())
    in.fail("parameters", "missing (expected identify.json written by biped identify)");
  Result r;
  r.source = path;
  for (const auto& [name, p] : j["parameters"].items()) r.parameters.push_back(in.parameter(name, p));
  r.rms_residual = in.number(j, "rms_residual");
  r.samples = static_cast<size_t>(in.number(j, "samples"));
  r.converged = in.flag(j, "converged", false);
  r.method = in.text(j, "method");
  r.rms_residual_units = in.text(j, "rms_residual_units");
  r.residual_sigma2 = in.number(j, "residual_sigma2");
  r.reciprocal_condition = in.number(j, "reciprocal_condition");
  r.covariance_estimator = in.text(j, "covariance_estimator");
  r.covariance_inflation = in.number(j, "covariance_inflation", 1.0);
  r.has_covariance = j.has("covariance");
  if (r.has_covariance) in.covariance(j["covariance"], r);
  if (j.has("correlation")) {
    const size_t n = r.parameters.size();
    r.correlation = in.numbers(j["correlation"], "correlation", n, n,
                               "expected " + std::to_string(n) + " rows (one per parameter, in their order)");
  }
  if (j.has("validation")) in.validation(j["validation"], r.validation);
  r.warnings = in.texts(j, "warnings");
  r.logs = in.texts(j, "logs");
  r.seconds = in.number(j, "seconds");
  return r;
}

}  // namespace biped::identify
