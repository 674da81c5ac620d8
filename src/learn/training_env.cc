// The training episode's plant (learn/training_env.h).
#include "learn/training_env.h"

#include "biped/model/mass_schedule.h"

namespace biped::learn {

TrainingEnv::TrainingEnv(const BipedModel& nominal, std::string plant_kind, PlantOptions options, double dt)
    : nominal_(nominal), kind_(std::move(plant_kind)), options_(std::move(options)), dt_(dt) {
  plant_ = makePlant(kind_, nominal_, options_);
  plant_is_nominal_ = true;
}

void TrainingEnv::begin(const EpisodeDraw& draw, double told_mass, const State4& x0, const Rng& noise) {
  // Rebuild the plant only when the episode's model differs from the one it has.
  if (draw.model_varied || !plant_is_nominal_) {
    plant_ = makePlant(kind_, draw.model_varied ? draw.plant_model : nominal_, options_);
    plant_is_nominal_ = !draw.model_varied;
  }
  sensor_sigma_ = draw.sensor_sigma;
  torque_sigma_ = draw.torque_sigma;
  push_ = draw.push;
  push_start_ = draw.push_time;
  push_end_ = draw.push_time + draw.push_duration;
  push_force_ = draw.push_force;
  told_constant_ = told_mass;
  if (told_mass > 0) {
    plant_->setSchedule(MassSchedule::constant(told_mass * draw.trunk_scale));
  } else {
    told_schedule_ = MassSchedule::fromModel(nominal_);
    BipedModel scaled = draw.model_varied ? draw.plant_model : nominal_;
    scaled.trunk.mass *= draw.trunk_scale;
    scaled.phase.trunk_mass_double_support *= draw.trunk_scale;
    scaled.phase.trunk_mass_single_support *= draw.trunk_scale;
    plant_->setSchedule(MassSchedule::fromModel(scaled));
  }
  plant_->setBodyForce(0.0);
  plant_->reset(0.0, x0);
  // A new actuator only when its parameters change (its construction allocates).
  if (draw.delay != params_.delay[0] || draw.lag != params_.lag) {
    params_.delay = {draw.delay, draw.delay};
    params_.lag = draw.lag;
    act_ = Actuator(params_);
  }
  act_.reset();
  actuated_ = params_.any();
  noise_ = noise;
}

State4 TrainingEnv::measure() {
  State4 y = plant_->state();
  for (int i = 0; i < 4; ++i)
    if (sensor_sigma_[i] > 0) y[i] += sensor_sigma_[i] * noise_.normal();
  return y;
}

Torque2 TrainingEnv::step(const Torque2& command) {
  const double t = plant_->time();
  const Torque2 u = plant_->clampTorque(command);
  Torque2 noise = Torque2::Zero();
  if (torque_sigma_ > 0) noise[0] = torque_sigma_ * noise_.normal();
  if (!actuated_ && !push_) return plant_->step(u + noise, dt_);  // the common case
  act_.command(t, u);
  cuts_.clear();
  if (push_)
    for (double e : {push_start_, push_end_})
      if (e > t && e < t + dt_) cuts_.push_back(e);
  step_noise_ = noise;
  // Captures one pointer only, so the std::function holds it without allocating.
  const Torque2 applied = act_.advance(*plant_, dt_, cuts_, [this](double a, double b) {
    const double mid = 0.5 * (a + b);
    plant_->setBodyForce(push_ && mid >= push_start_ && mid < push_end_ ? push_force_ : 0.0);
    return step_noise_;
  });
  plant_->setBodyForce(0.0);
  return applied;
}

}  // namespace biped::learn
