#include "biped/model/biped_model.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"

namespace biped {

double BipedModel::initialTrunkMass() const {
  switch (phase.schedule) {
    case ScheduleKind::kConstant: return trunk.mass;
    case ScheduleKind::kTime:
      return phase.start_in_single ? phase.trunk_mass_single_support
                                   : phase.trunk_mass_double_support;
    case ScheduleKind::kState: return phase.trunk_mass_single_support;
  }
  return trunk.mass;
}

void BipedModel::validate(const std::string& source) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(source + ": key '" + key + "': " + what);
  };
  forEachField(*this, [&](const std::string& p, double v) {
    if (!std::isfinite(v)) fail(p, "must be finite");
  });
  if (gravity < 0) fail("gravity", "must be >= 0 m/s^2");
  if (!(control_dt > 0)) fail("control_dt", "must be > 0 s");
  auto link = [&](const std::string& n, const LinkParams& l) {
    if (!(l.length > 0)) fail(n + ".length", "must be > 0 m");
    if (l.mass < 0) fail(n + ".mass", "must be >= 0 kg");
    if (l.com < 0) fail(n + ".com", "must be >= 0 m");
    if (l.inertia < 0) fail(n + ".inertia", "must be >= 0 kg m^2");
  };
  link("shank", shank);
  link("trunk", trunk);
  if (!(trunk.mass > 0)) fail("trunk.mass", "must be > 0 kg");
  auto joint = [&](const std::string& n, const JointParams& j) {
    if (j.stiffness < 0) fail(n + ".stiffness", "must be >= 0 N m/rad");
    if (j.damping < 0) fail(n + ".damping", "must be >= 0 N m s/rad");
    if (j.coulomb < 0) fail(n + ".coulomb", "must be >= 0 N m");
    if (!(j.coulomb_velocity > 0)) fail(n + ".coulomb_velocity", "must be > 0 rad/s");
    if (j.armature < 0) fail(n + ".armature", "must be >= 0 kg m^2");
    if (j.torque_limit < 0) fail(n + ".torque_limit", "must be >= 0 N m");
    if (!(j.torque_gain > 0)) fail(n + ".torque_gain", "must be > 0");
    if (std::fabs(j.delay) > 1.0) fail(n + ".delay", "must be within [-1, 1] s");
  };
  joint("ankle", ankle);
  joint("knee", knee);
  if (!(phase.trunk_mass_double_support > 0)) fail("phase.trunk_mass_double_support", "must be > 0 kg");
  if (!(phase.trunk_mass_single_support > 0)) fail("phase.trunk_mass_single_support", "must be > 0 kg");
  if (!(phase.step_length > 0)) fail("phase.step_length", "must be > 0 m");
  double last_end = -1e300;
  bool in_single = phase.start_in_single;
  for (size_t i = 0; i < phase.transitions.size(); ++i) {
    const PhaseTransition& t = phase.transitions[i];
    const std::string k = "phase.transitions[" + std::to_string(i) + "]";
    if (!(t.start >= 0) || !(t.duration >= 0)) fail(k, "start and duration must be >= 0 s");
    if (t.start < last_end) fail(k, "transition starts before the previous one ends");
    if (t.to_single == in_single) fail(k, "phases must alternate");
    in_single = t.to_single;
    last_end = t.start + t.duration;
  }
  if (phase.schedule == ScheduleKind::kTime && phase.transitions.empty())
    fail("phase.transitions", "a time schedule needs at least one transition");
}

namespace {
template <typename M, typename F>
void visit(M& m, F&& fn) {
  fn("gravity", m.gravity);
  fn("control_dt", m.control_dt);
  auto link = [&](const std::string& name, auto& l) {
    fn(name + ".length", l.length);
    fn(name + ".mass", l.mass);
    fn(name + ".com", l.com);
    fn(name + ".inertia", l.inertia);
  };
  auto joint = [&](const std::string& name, auto& j) {
    fn(name + ".stiffness", j.stiffness);
    fn(name + ".damping", j.damping);
    fn(name + ".coulomb", j.coulomb);
    fn(name + ".coulomb_velocity", j.coulomb_velocity);
    fn(name + ".armature", j.armature);
    fn(name + ".torque_limit", j.torque_limit);
    fn(name + ".torque_gain", j.torque_gain);
    fn(name + ".delay", j.delay);
  };
  link("shank", m.shank);
  link("trunk", m.trunk);
  joint("ankle", m.ankle);
  joint("knee", m.knee);
  fn("phase.trunk_mass_double_support", m.phase.trunk_mass_double_support);
  fn("phase.trunk_mass_single_support", m.phase.trunk_mass_single_support);
  fn("phase.step_length", m.phase.step_length);
}
}  // namespace

void forEachField(BipedModel& m, const std::function<void(const std::string&, double&)>& fn) {
  visit(m, fn);
}
void forEachField(const BipedModel& m,
                  const std::function<void(const std::string&, double)>& fn) {
  visit(m, [&](const std::string& p, const double& v) { fn(p, v); });
}

double* findField(BipedModel& m, const std::string& path) {
  double* out = nullptr;
  forEachField(m, [&](const std::string& p, double& v) {
    if (p == path) out = &v;
  });
  return out;
}

double fieldValue(const BipedModel& m, const std::string& path) {
  BipedModel copy = m;
  double* v = findField(copy, path);
  if (!v) throw std::invalid_argument("no model field '" + path + "'");
  return *v;
}

std::vector<std::string> differingFields(const BipedModel& a, const BipedModel& b) {
  std::vector<std::string> out;
  forEachField(a, [&](const std::string& p, double va) {
    double vb = fieldValue(b, p);
    if (std::fabs(va - vb) > 1e-12 * std::max({1.0, std::fabs(va), std::fabs(vb)}))
      out.push_back(p);
  });
  return out;
}

uint64_t modelHash(const BipedModel& m) {
  const std::string text = modelToYaml(m);
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string modelHashHex(const BipedModel& m) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(modelHash(m)));
  return buf;
}

}  // namespace biped
