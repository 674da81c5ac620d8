#include "biped/model/mass_schedule.h"

#include <algorithm>
#include <cmath>

namespace biped {

double MassSchedule::blend(RampProfile p, double s) {
  s = std::clamp(s, 0.0, 1.0);
  switch (p) {
    case RampProfile::kLinear: return s;
    case RampProfile::kSmoothstep: return s * s * (3.0 - 2.0 * s);
    case RampProfile::kMinimumJerk: return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
  }
  return s;
}

MassSchedule MassSchedule::constant(double mass) {
  MassSchedule s;
  s.kind_ = ScheduleKind::kConstant;
  s.initial_ = mass;
  return s;
}

MassSchedule MassSchedule::ramps(double initial, std::vector<MassRamp> ramps, RampProfile profile) {
  MassSchedule s;
  s.kind_ = ScheduleKind::kTime;
  s.initial_ = initial;
  s.ramps_ = std::move(ramps);
  s.profile_ = profile;
  std::sort(s.ramps_.begin(), s.ramps_.end(),
            [](const MassRamp& a, const MassRamp& b) { return a.start < b.start; });
  return s;
}

MassSchedule MassSchedule::stateShare(double m_dsp, double m_ssp, double step_length,
                                      double shank_length, double trunk_com, RampProfile profile) {
  MassSchedule s;
  s.kind_ = ScheduleKind::kState;
  s.m_dsp_ = m_dsp;
  s.m_ssp_ = m_ssp;
  s.step_length_ = step_length;
  s.l1_ = shank_length;
  s.c2_ = trunk_com;
  s.profile_ = profile;
  s.initial_ = m_ssp;
  return s;
}

MassSchedule MassSchedule::fromModel(const BipedModel& m) {
  const PhaseParams& p = m.phase;
  switch (p.schedule) {
    case ScheduleKind::kConstant: return constant(m.trunk.mass);
    case ScheduleKind::kState:
      return stateShare(p.trunk_mass_double_support, p.trunk_mass_single_support, p.step_length,
                        m.shank.length, m.trunk.com, p.profile);
    case ScheduleKind::kTime: {
      // Each ramp starts from the mass the leg carries when it begins (so even a
      // sequence that does not alternate, built in code, never makes the mass jump).
      std::vector<PhaseTransition> ts = p.transitions;
      std::sort(ts.begin(), ts.end(), [](auto& a, auto& b) { return a.start < b.start; });
      std::vector<MassRamp> rs;
      double held = m.initialTrunkMass();
      for (auto& t : ts) {
        MassRamp r;
        r.start = t.start;
        r.duration = t.duration;
        r.from = held;
        r.to = t.to_single ? p.trunk_mass_single_support : p.trunk_mass_double_support;
        held = r.to;
        rs.push_back(r);
      }
      return ramps(m.initialTrunkMass(), rs, p.profile);
    }
  }
  return constant(m.trunk.mass);
}

double MassSchedule::massAt(double t, double theta1, double theta2) const {
  switch (kind_) {
    case ScheduleKind::kConstant: return initial_;
    case ScheduleKind::kTime: {
      double mass = initial_;
      for (const auto& r : ramps_) {
        if (t < r.start) break;
        if (r.duration <= 0 || t >= r.start + r.duration) {
          mass = r.to;
        } else {
          mass = r.from + (r.to - r.from) * blend(profile_, (t - r.start) / r.duration);
          break;
        }
      }
      return mass;
    }
    case ScheduleKind::kState: {
      const double x_b = l1_ * std::sin(theta1) + c2_ * std::sin(theta2);
      const double share = std::clamp(1.0 + x_b / step_length_, 0.0, 1.0);
      return m_dsp_ + (m_ssp_ - m_dsp_) * blend(profile_, 2.0 * share - 1.0);
    }
  }
  return initial_;
}

}  // namespace biped
