#pragma once
// The trunk mass the stance leg carries as a function of time and posture. Both
// plants evaluate it between control steps (never inside one), so the Simbody plant
// and its closed-form twin see the same mass sequence.
#include <vector>

#include "biped/model/biped_model.h"

namespace biped {

// A mass ramp: from `from` to `to` kg over [start, start + duration] s.
struct MassRamp {
  double start = 0.0;
  double duration = 0.0;
  double from = 0.0;
  double to = 0.0;
};

class MassSchedule {
 public:
  // From the model's `phase` section (constant, time or state schedule).
  static MassSchedule fromModel(const BipedModel& m);
  static MassSchedule constant(double mass);
  static MassSchedule ramps(double initial, std::vector<MassRamp> ramps, RampProfile profile);
  // Lever rule: the stance foot at x = 0 and the other foot at x = −step_length share
  // the body weight by the body's horizontal position x_b = l1 sin θ1 + c2 sin θ2. The
  // stance share σ = clamp(1 + x_b / step_length, 0, 1); σ = ½ (body midway) is double
  // support, σ = 1 (body over the stance foot) single support, and the carried mass
  // goes m_dsp → m_ssp along the profile as σ goes ½ → 1.
  static MassSchedule stateShare(double m_dsp, double m_ssp, double step_length,
                                 double shank_length, double trunk_com, RampProfile profile);

  double massAt(double t_s, double theta1, double theta2) const;
  bool isConstant() const { return kind_ == ScheduleKind::kConstant; }
  ScheduleKind kind() const { return kind_; }

  // 0 → 0, 1 → 1 along the profile (smoothstep and minimum-jerk have zero slope
  // at both ends, so the mass rate is continuous).
  static double blend(RampProfile p, double s);

 private:
  ScheduleKind kind_ = ScheduleKind::kConstant;
  RampProfile profile_ = RampProfile::kSmoothstep;
  double initial_ = 0.0;
  std::vector<MassRamp> ramps_;
  double m_dsp_ = 0.0, m_ssp_ = 0.0, step_length_ = 0.3, l1_ = 0.2, c2_ = 0.2;
};

}  // namespace biped
