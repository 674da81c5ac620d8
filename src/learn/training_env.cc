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
  draw_ = draw;
  plant_->setSchedule(MassSchedule::constant(told_mass * draw.trunk_scale));
  plant_->setBodyForce(0.0);
  plant_->reset(0.0, x0);
  ActuationParams ap;
  ap.delay = {draw.delay, draw.delay};
  ap.lag = draw.lag;
  act_ = Actuator(ap);
  act_.reset();
  actuated_ = ap.any();
  noise_ = noise;
}

State4 TrainingEnv::measure() {
  State4 y = plant_->state();
  for (int i = 0; i < 4; ++i)
    if (draw_.sensor_sigma[i] > 0) y[i] += draw_.sensor_sigma[i] * noise_.normal();
  return y;
}

Torque2 TrainingEnv::step(const Torque2& command) {
  const double t = plant_->time();
  const Torque2 u = plant_->clampTorque(command);
  Torque2 noise = Torque2::Zero();
  if (draw_.torque_sigma > 0) noise[0] = draw_.torque_sigma * noise_.normal();
  if (!actuated_ && !draw_.push) return plant_->step(u + noise, dt_);  // the common case
  act_.command(t, u);
  cuts_.clear();
  const double p0 = draw_.push_time, p1 = draw_.push_time + draw_.push_duration;
  if (draw_.push)
    for (double e : {p0, p1})
      if (e > t && e < t + dt_) cuts_.push_back(e);
  const Torque2 applied = act_.advance(*plant_, dt_, cuts_, [&](double a, double b) {
    const double mid = 0.5 * (a + b);
    plant_->setBodyForce(draw_.push && mid >= p0 && mid < p1 ? draw_.push_force : 0.0);
    return noise;
  });
  plant_->setBodyForce(0.0);
  return applied;
}

}  // namespace biped::learn
