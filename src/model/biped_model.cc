#include "biped/model/biped_model.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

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
