#include "biped/identify/fit_parameters.h"

#include <algorithm>
#include <cmath>

#include "biped/io/csv.h"
#include "biped/core/error.h"

namespace biped::identify {
namespace {

struct Entry {
  const char* path;
  Target target;
  double lower, upper;  // upper 0: none
  const char* unit;
};

// Lower bounds: a passive joint cannot have negative stiffness, damping, friction or
// rotor inertia; links need positive mass and a centre of mass on the link's side. A
// delay is bounded on both sides (±kMaxDelay): it may come out negative. A torque gain
// is kept within [0.1, 10]: a motor an order of magnitude off its data sheet is a wrong
// column map, not a torque constant. The friction's smoothing width v_f stays within
// [0.001, 10] rad/s: below, the tanh is a step no log resolves; above, it is viscous
// damping by another name.
const std::vector<Entry>& table() {
  static const std::vector<Entry> t = {
      {"ankle.stiffness", Target::kAnkleStiffness, 0.0, 0.0, "N m/rad"},
      {"ankle.damping", Target::kAnkleDamping, 0.0, 0.0, "N m s/rad"},
      {"ankle.coulomb", Target::kAnkleCoulomb, 0.0, 0.0, "N m"},
      {"ankle.armature", Target::kAnkleArmature, 0.0, 0.0, "kg m^2"},
      {"ankle.delay", Target::kAnkleDelay, -kMaxDelay, kMaxDelay, "s"},
      {"knee.stiffness", Target::kKneeStiffness, 0.0, 0.0, "N m/rad"},
      {"knee.damping", Target::kKneeDamping, 0.0, 0.0, "N m s/rad"},
      {"knee.coulomb", Target::kKneeCoulomb, 0.0, 0.0, "N m"},
      {"knee.armature", Target::kKneeArmature, 0.0, 0.0, "kg m^2"},
      {"knee.delay", Target::kKneeDelay, -kMaxDelay, kMaxDelay, "s"},
      {"shank.mass", Target::kShankMass, 1e-6, 0.0, "kg"},
      {"shank.com", Target::kShankCom, 0.0, 0.0, "m"},
      {"shank.inertia", Target::kShankInertia, 0.0, 0.0, "kg m^2"},
      {"trunk.mass", Target::kTrunkMass, 1e-6, 0.0, "kg"},
      {"trunk.com", Target::kTrunkCom, 0.0, 0.0, "m"},
      {"trunk.inertia", Target::kTrunkInertia, 0.0, 0.0, "kg m^2"},
      {"ankle.torque_gain", Target::kAnkleTorqueGain, 0.1, 10.0, "1"},
      {"knee.torque_gain", Target::kKneeTorqueGain, 0.1, 10.0, "1"},
      {"ankle.coulomb_velocity", Target::kAnkleCoulombVelocity, 1e-3, 10.0, "rad/s"},
      {"knee.coulomb_velocity", Target::kKneeCoulombVelocity, 1e-3, 10.0, "rad/s"},
  };
  return t;
}

}  // namespace

const std::vector<std::string>& ParameterSet::fittablePaths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> p;
    for (const auto& e : table()) p.push_back(e.path);
    return p;
  }();
  return paths;
}

const std::string& pathOf(Target t) {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> p(table().size());
    for (const auto& e : table()) p[static_cast<size_t>(e.target)] = e.path;
    return p;
  }();
  return paths[static_cast<size_t>(t)];
}

std::optional<Target> targetOf(const std::string& path) {
  for (const auto& e : table())
    if (path == e.path) return e.target;
  return std::nullopt;
}

ParameterSet ParameterSet::of(const std::vector<Target>& fit) {
  ParameterSet ps;
  for (Target t : fit) {
    auto it = std::find_if(table().begin(), table().end(), [&](const Entry& e) { return t == e.target; });
    if (it == table().end()) throw InputError("IdentifyOptions::fit: not a fittable parameter");
    for (const auto& p : ps.params_)
      if (p.target == t) throw InputError("IdentifyOptions::fit: " + std::string(it->path) + " listed twice");
    ps.params_.push_back({it->path, it->target, it->lower, it->upper, it->unit});
  }
  if (ps.params_.empty()) throw InputError("IdentifyOptions::fit: no parameters given");
  if (ps.params_.size() > 12) throw InputError("IdentifyOptions::fit: at most 12 parameters at once");
  return ps;
}

bool ParameterSet::fitsTrunkMass() const { return has(Target::kTrunkMass); }

bool ParameterSet::has(Target t) const {
  return std::any_of(params_.begin(), params_.end(), [&](const FitParameter& p) { return p.target == t; });
}

int ParameterSet::indexOf(Target t) const {
  for (size_t i = 0; i < params_.size(); ++i)
    if (params_[i].target == t) return static_cast<int>(i);
  return -1;
}

std::vector<double> ParameterSet::clamp(std::vector<double> v) const {
  for (size_t i = 0; i < params_.size() && i < v.size(); ++i) {
    // A delay of exactly 0 puts every switch of a held torque on a row, where the
    // fits' derivatives in the delay vanish: start a hair (0.1 ms) off it.
    const bool delay = params_[i].target == Target::kAnkleDelay || params_[i].target == Target::kKneeDelay;
    if (delay && std::fabs(v[i]) < 1e-9) v[i] = 1e-4;
    v[i] = std::max(v[i], params_[i].lower);
    if (params_[i].hasUpper()) v[i] = std::min(v[i], params_[i].upper);
  }
  return v;
}

std::vector<double> ParameterSet::values(const BipedModel& m) const {
  std::vector<double> v;
  for (const auto& p : params_) v.push_back(fieldValue(m, p.path));
  return v;
}

void ParameterSet::apply(BipedModel& m, const std::vector<double>& v) const {
  for (size_t i = 0; i < params_.size(); ++i) *findField(m, params_[i].path) = v[i];
}

bool isLinkTerm(Target t) {
  return t == Target::kShankMass || t == Target::kShankCom || t == Target::kShankInertia ||
         t == Target::kTrunkMass || t == Target::kTrunkCom || t == Target::kTrunkInertia;
}

bool PriorSigma::names(Target t) const { return links ? isLinkTerm(t) : t == target; }

void ParameterSet::setPriors(const std::vector<PriorSigma>& priors, const BipedModel& m) {
  for (auto& p : params_) p.prior_sigma = 0.0;
  for (const PriorSigma& q : priors) {
    const std::string entry = (q.links ? std::string("links") : pathOf(q.target)) + "=" + io::formatDouble(q.rel);
    if (!(q.rel > 0) || !std::isfinite(q.rel))
      throw InputError("IdentifyOptions::prior_sigma '" + entry + "': the relative sigma must be a number > 0");
    for (auto& p : params_) {
      if (!q.names(p.target)) continue;
      const double v = fieldValue(m, p.path);
      if (!(std::fabs(v) > 0))
        throw InputError("IdentifyOptions::prior_sigma '" + entry + "': the model's " + p.path +
                         " is 0, so a sigma relative to it is 0; leave it without a prior");
      p.prior_sigma = q.rel * std::fabs(v);
    }
  }
}

bool ParameterSet::hasPriors() const {
  return std::any_of(params_.begin(), params_.end(), [](const FitParameter& p) { return p.prior_sigma > 0; });
}

ParameterSet ParameterSet::without(const std::vector<int>& drop) const {
  ParameterSet out;
  for (size_t i = 0; i < params_.size(); ++i)
    if (std::find(drop.begin(), drop.end(), static_cast<int>(i)) == drop.end()) out.params_.push_back(params_[i]);
  return out;
}

std::vector<int> ParameterSet::delayIndices() const {
  std::vector<int> d;
  for (size_t i = 0; i < params_.size(); ++i)
    if (params_[i].target == Target::kAnkleDelay || params_[i].target == Target::kKneeDelay)
      d.push_back(static_cast<int>(i));
  return d;
}

}  // namespace biped::identify
