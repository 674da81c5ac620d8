#include "biped/model/model_yaml.h"

#include <yaml-cpp/yaml.h>

#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "model/phase_yaml.h"

namespace biped {

using io::FieldReader;

namespace {

LinkParams readLink(FieldReader r) {
  LinkParams l;
  l.length = r.positive("length");
  l.mass = r.number("mass");
  if (!(l.mass >= 0)) r.fail("mass", "expected a mass >= 0 kg, got " + io::formatDouble(l.mass));
  l.com = r.number("com", l.length, 0.0);
  l.inertia = r.number("inertia", 0.0, 0.0);
  r.finish();
  return l;
}

JointParams readJoint(FieldReader r) {
  JointParams j;
  j.stiffness = r.number("stiffness", 0.0, 0.0);
  j.damping = r.number("damping", 0.0, 0.0);
  j.coulomb = r.number("coulomb", 0.0, 0.0);
  j.coulomb_velocity = r.positive("coulomb_velocity", 0.01);
  j.armature = r.number("armature", 0.0, 0.0);
  j.torque_limit = r.number("torque_limit", 0.0, 0.0);
  j.torque_gain = r.positive("torque_gain", 1.0);
  j.delay = r.number("delay", 0.0, -1.0, 1.0);
  r.finish();
  return j;
}

}  // namespace

bool isModelPath(const std::string& path) {
  static const char* keys[] = {"gravity", "control_dt", "shank", "trunk", "ankle", "knee", "phase"};
  const std::string first = path.substr(0, path.find('.'));
  for (const char* k : keys)
    if (first == k) return true;
  return false;
}

RampProfile parseProfile(const std::string& s) {
  if (s == "linear") return RampProfile::kLinear;
  if (s == "minimum_jerk") return RampProfile::kMinimumJerk;
  return RampProfile::kSmoothstep;
}

std::vector<PhaseTransition> readTransitions(std::vector<io::FieldReader>& list, bool start_in_single) {
  std::vector<PhaseTransition> out;
  double last_end = -1e300;
  bool in_single = start_in_single;
  for (auto& t : list) {
    PhaseTransition tr;
    tr.start = t.number("start", std::nullopt, 0.0);
    tr.duration = t.number("duration", 0.5, 0.0);
    tr.to_single = t.choice("to", {"single", "double"}) == "single";
    t.finish();
    if (tr.start < last_end) t.fail("start", "transition starts before the previous one ends");
    if (tr.to_single == in_single)
      t.fail("to", std::string("the leg is already in ") + (in_single ? "single" : "double") +
                       " support here (phases must alternate)");
    in_single = tr.to_single;
    last_end = tr.start + tr.duration;
    out.push_back(tr);
  }
  return out;
}

const char* profileName(RampProfile p) {
  switch (p) {
    case RampProfile::kLinear: return "linear";
    case RampProfile::kSmoothstep: return "smoothstep";
    case RampProfile::kMinimumJerk: return "minimum_jerk";
  }
  return "smoothstep";
}

const char* scheduleName(ScheduleKind k) {
  switch (k) {
    case ScheduleKind::kConstant: return "constant";
    case ScheduleKind::kTime: return "time";
    case ScheduleKind::kState: return "state";
  }
  return "constant";
}

static BipedModel modelFromYaml(const YAML::Node& root, const std::string& source) {
  FieldReader r(root, source);
  BipedModel m;
  m.gravity = r.number("gravity", 9.81, 0.0);
  m.control_dt = r.positive("control_dt", 0.02);
  m.shank = readLink(r.child("shank"));
  m.trunk = readLink(r.child("trunk"));
  if (!(m.trunk.mass > 0)) r.fail("trunk", "trunk.mass must be > 0 kg");
  m.ankle = readJoint(r.child("ankle"));
  m.knee = readJoint(r.child("knee", true));

  FieldReader p = r.child("phase", true);
  m.phase.trunk_mass_double_support = p.positive("trunk_mass_double_support", m.trunk.mass);
  m.phase.trunk_mass_single_support = p.positive("trunk_mass_single_support", m.trunk.mass);
  const std::string kind = p.choice("schedule", {"constant", "time", "state"}, "constant");
  m.phase.schedule = kind == "time"    ? ScheduleKind::kTime
                     : kind == "state" ? ScheduleKind::kState
                                       : ScheduleKind::kConstant;
  m.phase.profile =
      parseProfile(p.choice("profile", {"linear", "smoothstep", "minimum_jerk"}, "smoothstep"));
  m.phase.start_in_single = p.choice("start", {"double", "single"}, "double") == "single";
  m.phase.step_length = p.positive("step_length", 0.3);
  std::vector<FieldReader> list = p.children("transitions", true);
  m.phase.transitions = readTransitions(list, m.phase.start_in_single);
  if (m.phase.schedule == ScheduleKind::kTime && m.phase.transitions.empty())
    p.fail("transitions", "a time schedule needs at least one transition");
  p.finish();
  r.finish();
  m.validate(source);  // what the reader does not check field by field
  return m;
}

BipedModel parseModel(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides) {
  return modelFromYaml(io::parseYaml(text, source, overrides), source);
}

BipedModel loadModel(const std::string& path, const std::vector<std::string>& overrides) {
  return modelFromYaml(io::loadYaml(path, overrides), path);
}

std::string modelToYaml(const BipedModel& m, const std::string& header_comment) {
  using io::formatDouble;
  std::ostringstream o;
  o << io::yamlComment(header_comment);
  auto f = [](double v) { return formatDouble(v); };
  o << "gravity: " << f(m.gravity) << "        # m/s^2\n";
  o << "control_dt: " << f(m.control_dt) << "     # s, default control period\n";
  auto link = [&](const char* name, const char* what, const LinkParams& l) {
    o << name << ":                 # " << what << "\n";
    o << "  length: " << f(l.length) << "     # m\n";
    o << "  mass: " << f(l.mass) << "       # kg\n";
    o << "  com: " << f(l.com) << "        # m from the lower joint\n";
    o << "  inertia: " << f(l.inertia) << "    # kg m^2 about the centre of mass\n";
  };
  auto joint = [&](const char* name, const char* what, const JointParams& j) {
    o << name << ":                 # " << what << "\n";
    o << "  stiffness: " << f(j.stiffness) << "   # N m/rad\n";
    o << "  damping: " << f(j.damping) << "     # N m s/rad\n";
    o << "  coulomb: " << f(j.coulomb) << "     # N m\n";
    o << "  coulomb_velocity: " << f(j.coulomb_velocity) << "  # rad/s, tanh smoothing\n";
    o << "  armature: " << f(j.armature) << "    # kg m^2\n";
    o << "  torque_limit: " << f(j.torque_limit) << "  # N m, 0 = unactuated\n";
    // Written only when set, so a model without delay keeps the text (and the hash) it
    // has without the key: policies trained on it still match.
    if (j.delay != 0) o << "  delay: " << f(j.delay) << "   # s, command to torque\n";
    if (j.torque_gain != 1) o << "  torque_gain: " << f(j.torque_gain) << "   # N m acting per N m commanded\n";
  };
  link("shank", "link 1, ankle to knee", m.shank);
  link("trunk", "link 2, knee to the body mass", m.trunk);
  joint("ankle", "joint 1, angle theta1", m.ankle);
  joint("knee", "joint 2, relative angle theta2 - theta1", m.knee);
  o << "phase:\n";
  o << "  trunk_mass_double_support: " << f(m.phase.trunk_mass_double_support) << "  # kg\n";
  o << "  trunk_mass_single_support: " << f(m.phase.trunk_mass_single_support) << "  # kg\n";
  o << "  schedule: " << scheduleName(m.phase.schedule) << "   # constant | time | state\n";
  o << "  profile: " << profileName(m.phase.profile) << "   # linear | smoothstep | minimum_jerk\n";
  o << "  start: " << (m.phase.start_in_single ? "single" : "double") << "\n";
  o << "  step_length: " << f(m.phase.step_length) << "   # m, state schedule\n";
  if (!m.phase.transitions.empty()) {
    o << "  transitions:\n";
    for (auto& t : m.phase.transitions)
      o << "    - {start: " << f(t.start) << ", duration: " << f(t.duration)
        << ", to: " << (t.to_single ? "single" : "double") << "}\n";
  }
  return o.str();
}

void writeModel(const std::string& path, const BipedModel& m, const std::string& header_comment) {
  io::writeFileAtomic(path, modelToYaml(m, header_comment));
}

}  // namespace biped
