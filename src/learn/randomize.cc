// Domain randomization of the training plant (learn/randomize.h): the spec's reader
// and writer, the identification's uncertainty, and the draw of one episode.
#include "biped/learn/randomize.h"
#include "learn/randomize_yaml.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/io/json.h"
#include "biped/identify/result.h"
#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/model/mass_schedule.h"
#include "biped/plant/plant.h"

namespace biped::learn {

using io::formatDouble;

double Curriculum::factor(double progress) const {
  if (!(over > 0)) return 1.0;
  const double p = std::clamp(progress / over, 0.0, 1.0);
  return start + (1.0 - start) * p;
}

bool RandomizeSpec::active() const {
  return !fields.empty() || uncertainty.active() || sensor_theta.active() || sensor_omega.active() ||
         torque_noise.active() || delay.active() || lag.active() || push.probability > 0;
}

double physicalLowerBound(const std::string& field) {
  const auto dot = field.find('.');
  const std::string leaf = dot == std::string::npos ? field : field.substr(dot + 1);
  if (leaf == "mass" || leaf == "length" || field == "gravity" || field == "control_dt" ||
      leaf == "coulomb_velocity" || field.rfind("phase.trunk_mass", 0) == 0)
    return 1e-6;
  return 0.0;  // springs, dampers, friction, armature, inertia, com, delay, torque limit
}

namespace {

// Scales a link as a whole when its length or com is scaled (the benchmark's rule).
void applyField(BipedModel& m, const FieldRange& f, double v, double& trunk_scale) {
  if (f.field == "trunk.mass" && f.scale) {
    trunk_scale *= v;
    return;
  }
  double* p = findField(m, f.field);
  if (!f.scale) {
    *p = std::max(v, physicalLowerBound(f.field));
    return;
  }
  *p = std::max(*p * v, physicalLowerBound(f.field));
  auto link = [&](LinkParams& l, const std::string& name) {
    if (f.field == name + ".length") l.com *= v;
    if (f.field == name + ".com") l.length *= v;
  };
  link(m.shank, "shank");
  link(m.trunk, "trunk");
}

// A value in `iv` narrowed toward `nominal` by `c` (the curriculum factor).
double drawIn(const Interval& iv, double nominal, double c, Rng& rng) {
  const double lo = nominal + c * (iv.lo - nominal), hi = nominal + c * (iv.hi - nominal);
  return rng.uniform(lo, hi);
}

Interval readInterval(io::FieldReader& r, const std::string& key, double lo_bound, Interval base = {}) {
  if (!r.has(key)) return base;
  const std::vector<double> v = r.numbers(key);
  if (v.size() != 2) r.fail(key, "expected [lo, hi]");
  if (!(v[0] <= v[1])) r.fail(key, "expected lo <= hi");
  if (v[0] < lo_bound) r.fail(key, "must be >= " + formatDouble(lo_bound));
  return {v[0], v[1]};
}

std::string interval(const Interval& iv) { return "[" + formatDouble(iv.lo) + ", " + formatDouble(iv.hi) + "]"; }

}  // namespace

bool Uncertainty::factorize() {
  // Cholesky without pivoting; a (numerically) zero pivot of a positive semi-definite
  // matrix has a zero column below it, so its column of F is zero: a perfectly
  // correlated or fixed parameter still draws.
  const size_t n = parameters.size();
  factor.assign(n * n, 0.0);
  for (size_t j = 0; j < n; ++j) {
    double d = covariance[j][j];
    for (size_t k = 0; k < j; ++k) d -= factor[j * n + k] * factor[j * n + k];
    const double scale = std::max(1e-300, std::fabs(covariance[j][j]));
    if (d <= 1e-12 * scale) continue;
    const double r = std::sqrt(d);
    factor[j * n + j] = r;
    for (size_t i = j + 1; i < n; ++i) {
      double v = covariance[i][j];
      for (size_t k = 0; k < j; ++k) v -= factor[i * n + k] * factor[j * n + k];
      factor[i * n + j] = v / r;
    }
  }
  // Check F Fᵀ = Σ (a matrix with a negative direction leaves a residual).
  double worst = 0.0, big = 1e-300;
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < n; ++k) {
      double v = 0.0;
      for (size_t m = 0; m <= std::min(i, k); ++m) v += factor[i * n + m] * factor[k * n + m];
      worst = std::max(worst, std::fabs(v - covariance[i][k]));
      big = std::max(big, std::fabs(covariance[i][k]));
    }
  return worst <= 1e-6 * big;
}

namespace {

// Σ of an identification over its parameters, and which of them have an error bar:
// the covariance block where the file has one, else the correlation (in the
// parameters' order) times the standard errors, else the standard errors alone. A
// parameter without a standard error (unresolved) is held at its value.
Eigen::MatrixXd covarianceOf(const identify::Result& r, std::vector<bool>& known) {
  const size_t n = r.parameters.size();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  known.assign(n, false);
  if (r.has_covariance) {
    std::vector<size_t> at;
    for (const auto& name : r.covariance_parameters) {
      size_t i = 0;
      while (i < n && r.parameters[i].path != name) ++i;
      at.push_back(i);  // the reader checked every name is a parameter
      known[i] = true;
    }
    for (size_t i = 0; i < at.size(); ++i)
      for (size_t k = 0; k < at.size(); ++k) C(at[i], at[k]) = r.covariance[i][k];
    return C;
  }
  auto se = [&](size_t i) { return r.parameters[i].std_error; };
  for (size_t i = 0; i < n; ++i) {
    known[i] = std::isfinite(se(i));
    if (r.correlation.empty()) {
      if (known[i]) C(i, i) = se(i) * se(i);
      continue;
    }
    for (size_t k = 0; k < n; ++k)
      if (std::isfinite(se(i)) && std::isfinite(se(k))) C(i, k) = r.correlation[i][k] * se(i) * se(k);
  }
  return C;
}

}  // namespace

Uncertainty uncertaintyOf(const identify::Result& r, const BipedModel& model, double scale) {
  if (!(scale >= 0) || !std::isfinite(scale))
    throw InputError("uncertainty scale must be a finite number >= 0, got " + io::formatDouble(scale));
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(r.source + ": key '" + key + "': " + what);
  };
  BipedModel probe = model;
  for (const auto& p : r.parameters)
    if (!findField(probe, p.path))
      fail("parameters." + p.path, "not a field of the model (expected e.g. ankle.stiffness)");
  std::vector<bool> known;
  const Eigen::MatrixXd C = covarianceOf(r, known);
  const std::string key = r.has_covariance ? "covariance.matrix" : "correlation";
  if (!C.allFinite()) fail(key, "not finite");
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1e-300, C.cwiseAbs().maxCoeff()))
    fail(key, "not symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
  const size_t n = r.parameters.size();
  if (n > 0 && es.eigenvalues().minCoeff() < -1e-9 * std::max(1e-300, es.eigenvalues().cwiseAbs().maxCoeff()))
    fail(key, "not positive semi-definite");
  Uncertainty u;
  u.source = r.source;
  u.scale = scale;
  std::vector<size_t> keep;
  for (size_t i = 0; i < n; ++i) {
    if (known[i]) keep.push_back(i);
    if (!known[i] || !(C(i, i) >= 0)) u.held.push_back(r.parameters[i].path);
  }
  for (size_t i : keep) {
    u.parameters.push_back(r.parameters[i].path);
    u.mean.push_back(r.parameters[i].value);
  }
  u.covariance.assign(keep.size(), std::vector<double>(keep.size()));
  for (size_t a = 0; a < keep.size(); ++a)
    for (size_t b = 0; b < keep.size(); ++b) u.covariance[a][b] = C(keep[a], keep[b]);
  if (u.parameters.size() > 64) fail("parameters", "more than 64 parameters");
  if (!u.factorize()) fail(key, "not positive semi-definite");
  return u;
}

Uncertainty readUncertainty(const std::string& path, const BipedModel& model, double scale) {
  if (!(scale >= 0) || !std::isfinite(scale))
    throw InputError("uncertainty scale must be a finite number >= 0, got " + io::formatDouble(scale));
  return uncertaintyOf(identify::readResult(path), model, scale);
}

EpisodeDraw drawEpisode(const RandomizeSpec& s, const BipedModel& nominal, Rng& rng, double progress) {
  EpisodeDraw d;
  d.plant_model = nominal;
  const double c = s.curriculum.factor(progress);
  d.model_varied = !s.fields.empty() || s.uncertainty.active();
  // Always the same number of variates per section, so enabling one section never
  // shifts the draws of another.
  for (const auto& f : s.fields) {
    const double nominal_value = f.scale ? 1.0 : fieldValue(nominal, f.field);
    applyField(d.plant_model, f, drawIn(f.range, nominal_value, c, rng), d.trunk_scale);
  }
  const Uncertainty& u = s.uncertainty;
  if (u.active()) {
    // value + K c F z, z standard normal (F: the factor of Σ), clipped at the bounds.
    const size_t n = u.parameters.size();
    constexpr size_t kMax = 64;
    double z[kMax];
    for (size_t i = 0; i < n && i < kMax; ++i) z[i] = rng.normal();
    for (size_t i = 0; i < n && i < kMax; ++i) {
      double dx = 0.0;
      for (size_t k = 0; k <= i; ++k) dx += u.factor[i * n + k] * z[k];
      const double v = std::max(u.mean[i] + u.scale * c * dx, physicalLowerBound(u.parameters[i]));
      *findField(d.plant_model, u.parameters[i]) = v;
    }
  }
  const double st = drawIn(s.sensor_theta, 0.0, c, rng), so = drawIn(s.sensor_omega, 0.0, c, rng);
  d.sensor_sigma = {st, st, so, so};
  d.torque_sigma = drawIn(s.torque_noise, 0.0, c, rng);
  d.delay = drawIn(s.delay, 0.0, c, rng);
  d.lag = drawIn(s.lag, 0.0, c, rng);
  const double pu = rng.uniform(), pt = rng.uniform(), pj = rng.uniform(), ps = rng.uniform();
  if (s.push.probability > 0 && pu < s.push.probability) {
    d.push = true;
    d.push_time = s.push.window.lo + pt * (s.push.window.hi - s.push.window.lo);
    d.push_duration = s.push.duration;
    const double J = c * (s.push.impulse.lo + pj * (s.push.impulse.hi - s.push.impulse.lo));
    d.push_force = (ps < 0.5 ? -1.0 : 1.0) * J / s.push.duration;
  }
  return d;
}

double unbalanceableActuationShare(const RandomizeSpec& s, const BipedModel& model, double dt,
                                   const std::vector<double>& masses) {
  if (!s.delay.active() && !s.lag.active()) return 0.0;
  struct Loop {
    LinearModel lin;
    Eigen::Matrix<double, 2, 4> K;
  };
  std::vector<Loop> loops;
  for (double mass : masses)
    loops.push_back({designLinearization(model, mass), LqrController::design(model, mass, dt).gain()});
  constexpr int kGrid = 16;
  int bad = 0;
  for (int i = 0; i < kGrid; ++i)
    for (int k = 0; k < kGrid; ++k) {
      ActuationParams p;
      const double d = s.delay.lo + (i + 0.5) / kGrid * (s.delay.hi - s.delay.lo);
      p.delay = {d, d};
      p.lag = s.lag.lo + (k + 0.5) / kGrid * (s.lag.hi - s.lag.lo);
      for (const Loop& l : loops)
        if (closedLoopRadius(l.lin, l.K, dt, p) >= 1.0) {
          ++bad;
          break;
        }
    }
  return static_cast<double>(bad) / (kGrid * kGrid);
}

namespace {

// randomize.model: field: {scale: [lo, hi]} or {value: [lo, hi]} per model field.
std::vector<FieldRange> readModelRanges(io::FieldReader& r) {
  std::vector<FieldRange> fields;
  BipedModel probe;
  YAML::Node m = r.raw("model");
  if (!m.IsMap()) r.fail("model", "expected a map: field: {scale: [lo, hi]} or {value: [lo, hi]}");
  io::FieldReader mr(m, r.source(), r.path("model"));
  for (auto it = m.begin(); it != m.end(); ++it) {
    const std::string field = it->first.as<std::string>();
    if (!findField(probe, field)) mr.fail(field, "not a model field (expected e.g. ankle.damping)");
    io::FieldReader fr = mr.child(field);
    FieldRange f;
    f.field = field;
    const bool has_scale = fr.has("scale"), has_value = fr.has("value");
    if (has_scale == has_value) fr.fail("scale", "give exactly one of scale: [lo, hi] or value: [lo, hi]");
    f.scale = has_scale;
    f.range = readInterval(fr, has_scale ? "scale" : "value", has_scale ? 0.0 : physicalLowerBound(field));
    if (f.scale && !(f.range.lo > 0)) fr.fail("scale", "scales must be > 0");
    fr.finish();
    fields.push_back(f);
  }
  return fields;
}

// randomize.uncertainty as config.yaml records it: source, scale, parameters, mean,
// covariance (factorized here), held.
Uncertainty readUncertaintyYaml(io::FieldReader& u) {
  BipedModel probe;
  Uncertainty x;
  x.source = u.string("source", std::string());
  x.scale = u.number("scale", 1.0, 0.0);
  YAML::Node names = u.raw("parameters");
  if (!names.IsSequence()) u.fail("parameters", "expected a list of model fields");
  for (const auto& nm : names) {
    const std::string f = nm.as<std::string>();
    if (!findField(probe, f)) u.fail("parameters", "'" + f + "' is not a model field");
    x.parameters.push_back(f);
  }
  x.mean = u.numbers("mean");
  if (x.mean.size() != x.parameters.size()) u.fail("mean", "one value per parameter");
  YAML::Node cov = u.raw("covariance");
  const size_t n = x.parameters.size();
  if (!cov.IsSequence() || cov.size() != n) u.fail("covariance", "expected one row per parameter");
  x.covariance.assign(n, std::vector<double>(n));
  try {
    for (size_t i = 0; i < n; ++i) {
      if (!cov[i].IsSequence() || cov[i].size() != n) u.fail("covariance", "expected square rows");
      for (size_t k = 0; k < n; ++k) x.covariance[i][k] = cov[i][k].as<double>();
    }
  } catch (const YAML::Exception&) {
    u.fail("covariance", "expected numbers");
  }
  if (u.has("held")) {
    for (const auto& h : u.raw("held")) x.held.push_back(h.as<std::string>());
  }
  if (n > 64) u.fail("parameters", "more than 64 parameters");
  if (!x.factorize()) u.fail("covariance", "not positive semi-definite");
  return x;
}

}  // namespace

RandomizeSpec readRandomize(io::FieldReader r, const RandomizeSpec& base) {
  RandomizeSpec s = base;
  if (r.has("model")) s.fields = readModelRanges(r);
  {
    io::FieldReader n = r.child("sensor_noise", true);
    s.sensor_theta = readInterval(n, "theta", 0.0, base.sensor_theta);
    s.sensor_omega = readInterval(n, "omega", 0.0, base.sensor_omega);
    n.finish();
  }
  s.torque_noise = readInterval(r, "torque_noise", 0.0, base.torque_noise);
  s.delay = readInterval(r, "delay", 0.0, base.delay);
  s.lag = readInterval(r, "lag", 0.0, base.lag);
  {
    io::FieldReader p = r.child("push", true);
    s.push.probability = p.number("probability", base.push.probability, 0.0, 1.0);
    s.push.impulse = readInterval(p, "impulse", 0.0, base.push.impulse);
    s.push.duration = p.positive("duration", base.push.duration);
    s.push.window = readInterval(p, "window", 0.0, base.push.window);
    p.finish();
  }
  {
    io::FieldReader c = r.child("curriculum", true);
    s.curriculum.start = c.number("start", base.curriculum.start, 0.0, 1.0);
    s.curriculum.over = c.number("over", base.curriculum.over, 0.0, 1.0);
    c.finish();
  }
  {
    io::FieldReader u = r.child("uncertainty", true);
    if (u.has("parameters")) s.uncertainty = readUncertaintyYaml(u);
    u.finish();
  }
  r.finish();
  return s;
}

std::string randomizeToYaml(const RandomizeSpec& s, const std::string& in) {
  std::ostringstream o;
  auto f = [](double v) { return formatDouble(v); };
  if (!s.fields.empty()) {
    o << in << "model:               # plant-only, per episode: scale (x nominal) or value\n";
    for (const auto& x : s.fields)
      o << in << "  " << x.field << ": {" << (x.scale ? "scale" : "value") << ": " << interval(x.range) << "}\n";
  }
  o << in << "sensor_noise: {theta: " << interval(s.sensor_theta) << ", omega: " << interval(s.sensor_omega)
    << "}   # sigma rad, rad/s, drawn per episode\n";
  o << in << "torque_noise: " << interval(s.torque_noise) << "   # N m, sigma on the applied torque\n";
  o << in << "delay: " << interval(s.delay) << "          # s, actuation delay\n";
  o << in << "lag: " << interval(s.lag) << "            # s, first-order lag time constant\n";
  o << in << "push: {probability: " << f(s.push.probability) << ", impulse: " << interval(s.push.impulse)
    << ", duration: " << f(s.push.duration) << ", window: " << interval(s.push.window) << "}   # N s, s\n";
  o << in << "curriculum: {start: " << f(s.curriculum.start) << ", over: " << f(s.curriculum.over)
    << "}   # ranges widen from start x to full over this fraction of the episodes\n";
  if (s.uncertainty.active()) {
    const Uncertainty& u = s.uncertainty;
    o << in << "uncertainty:          # the identification's values and covariance (scale K)\n";
    std::string src;
    for (char ch : u.source) src += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
    o << in << "  source: \"" << src << "\"\n";
    o << in << "  scale: " << f(u.scale) << "\n";
    o << in << "  parameters: [";
    for (size_t i = 0; i < u.parameters.size(); ++i) o << (i ? ", " : "") << u.parameters[i];
    o << "]\n" << in << "  mean: [";
    for (size_t i = 0; i < u.mean.size(); ++i) o << (i ? ", " : "") << f(u.mean[i]);
    o << "]\n" << in << "  covariance:\n";
    for (const auto& row : u.covariance) {
      o << in << "    - [";
      for (size_t k = 0; k < row.size(); ++k) o << (k ? ", " : "") << f(row[k]);
      o << "]\n";
    }
    if (!u.held.empty()) {
      o << in << "  held: [";
      for (size_t i = 0; i < u.held.size(); ++i) o << (i ? ", " : "") << u.held[i];
      o << "]   # no error bar in the identification: kept at the calibrated value\n";
    }
  }
  return o.str();
}

}  // namespace biped::learn
