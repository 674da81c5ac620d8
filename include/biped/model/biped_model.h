#pragma once
// The biped stance-leg model: two links on pin joints, foot fixed at O. Plain data,
// immutable once loaded; plants, learners and the identification read it, never
// globals. Frames and conventions (docs/formats.md): θ1 is the absolute angle of the shank
// (ankle → knee) from the upward vertical, θ2 that of the trunk (knee → body mass),
// both positive toward +x; the knee joint angle is θ2 − θ1.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace biped {

struct LinkParams {
  double length = 0.2;   // m, joint to joint (or to the body mass for the trunk)
  double mass = 0.5;     // kg
  double com = 0.2;      // m, centre of mass from the link's lower joint
  double inertia = 0.0;  // kg m^2 about the centre of mass
};

// Passive and actuated terms of one joint, acting on its relative angle q and rate q̇:
// τ_joint = g τ_motor − k q − c q̇ − f tanh(q̇ / v_f), plus armature a added to the
// joint's own inertia (½ a q̇² of kinetic energy). τ_motor is the torque as commanded
// and logged; g, the torque gain, is what the joint gets per N m of it (a motor's
// torque constant off its data sheet).
struct JointParams {
  double stiffness = 0.0;         // N m/rad
  double damping = 0.0;           // N m s/rad
  double coulomb = 0.0;           // N m
  double coulomb_velocity = 0.01; // rad/s, tanh smoothing width of the Coulomb term
  double armature = 0.0;          // kg m^2
  double torque_limit = 0.0;      // N m; 0 = unactuated (on τ_motor, before the gain)
  double torque_gain = 1.0;       // N m acting per N m commanded or logged, > 0
  // s, actuation delay: the torque acting at t is the command at t − delay. Plants
  // simulate delay >= 0 (plant/actuator.h); identification may report a negative one.
  double delay = 0.0;
};

// How the trunk mass carried by the stance leg changes (paper §III: 4 kg in double
// support, 8.5 kg in single support).
enum class ScheduleKind {
  kConstant,  // trunk.mass throughout
  kTime,      // phase transitions at given times
  kState,     // share of body weight from the body's horizontal position (lever rule)
};
enum class RampProfile { kLinear, kSmoothstep, kMinimumJerk };

struct PhaseTransition {
  double start = 0.0;     // s
  double duration = 0.5;  // s
  bool to_single = true;  // double → single support (true) or back (false)
};

struct PhaseParams {
  double trunk_mass_double_support = 4.0;  // kg
  double trunk_mass_single_support = 8.5;  // kg
  ScheduleKind schedule = ScheduleKind::kConstant;
  RampProfile profile = RampProfile::kSmoothstep;
  bool start_in_single = false;  // time schedule: support phase at t = 0
  std::vector<PhaseTransition> transitions;
  double step_length = 0.3;  // m, state schedule: other foot at x = −step_length
};

struct BipedModel {
  double gravity = 9.81;  // m/s^2
  LinkParams shank;       // link 1
  LinkParams trunk;       // link 2
  JointParams ankle;      // joint 1 (ground → shank)
  JointParams knee;       // joint 2 (shank → trunk)
  PhaseParams phase;
  double control_dt = 0.02;  // s, the default control period

  // The mass of the trunk at t = 0 under the schedule (trunk.mass when constant).
  double initialTrunkMass() const;
  // Throws InputError "SOURCE: key 'ankle.damping': ..." on the first field out of its
  // physical range (what the model file refuses), so models built or changed in code
  // (mismatch, randomization, identification) meet the same rules as files.
  void validate(const std::string& source = "model") const;
};

// Visits every numeric field by its dotted YAML path ("ankle.stiffness", ...), the
// single list that serialization, --fit, diffs and the hash are built from.
void forEachField(BipedModel& m, const std::function<void(const std::string&, double&)>& fn);
void forEachField(const BipedModel& m,
                  const std::function<void(const std::string&, double)>& fn);
// The field at `path`, or nullptr when there is none.
double* findField(BipedModel& m, const std::string& path);
double fieldValue(const BipedModel& m, const std::string& path);  // throws on unknown path

// Paths of the numeric fields where a and b differ (relative tolerance 1e-12).
std::vector<std::string> differingFields(const BipedModel& a, const BipedModel& b);

// Stable 64-bit hash (FNV-1a) of the canonical YAML text of the model.
uint64_t modelHash(const BipedModel& m);
std::string modelHashHex(const BipedModel& m);

}  // namespace biped
