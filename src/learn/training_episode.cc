// A training draw as an episode (learn/training_episode.h).
#include "biped/learn/training_episode.h"

namespace biped::learn {

EpisodeSpec nominalTrainingEpisode(const BipedModel& model, PlantKind plant_kind,
                                   const PlantOptions& options, double dt_s, const FailureBounds& bounds) {
  EpisodeSpec s = EpisodeSpec::of(model, plant_kind, options);
  s.dt_s = dt_s;
  s.bounds = bounds;
  return s;
}

void drawnTrainingEpisode(const EpisodeSpec& nominal, const EpisodeDraw& draw, double told_kg, EpisodeSpec& out) {
  out.model = draw.model_varied ? draw.plant_model : nominal.model;
  out.plant_kind = nominal.plant_kind;
  out.plant_options = nominal.plant_options;
  out.dt_s = nominal.dt_s;
  out.bounds = nominal.bounds;
  if (told_kg > 0) {
    out.told = MassSchedule::constant(told_kg);
    out.carried = MassSchedule::constant(told_kg * draw.trunk_scale);
  } else {
    out.told = MassSchedule::fromModel(nominal.model);
    // The carried schedule: the robot's phases with the masses scaled (the robot's own
    // masses restored after, as the plant is built from them).
    BipedModel& m = out.model;
    const double trunk = m.trunk.mass, dsp = m.phase.trunk_mass_double_support,
                 ssp = m.phase.trunk_mass_single_support;
    m.trunk.mass *= draw.trunk_scale;
    m.phase.trunk_mass_double_support *= draw.trunk_scale;
    m.phase.trunk_mass_single_support *= draw.trunk_scale;
    out.carried = MassSchedule::fromModel(m);
    m.trunk.mass = trunk;
    m.phase.trunk_mass_double_support = dsp;
    m.phase.trunk_mass_single_support = ssp;
  }
  Disturbances& d = out.disturbances;
  d.sensor_sigma = draw.sensor_sigma;
  d.quantization_rad = 0.0;
  d.torque_noise_Nm = draw.torque_sigma;
  d.actuation.delay = {draw.delay, draw.delay};
  d.actuation.lag = draw.lag;
  d.pushes.clear();
  if (draw.push) {
    PushEvent p;
    p.start_s = draw.push_time;
    p.end_s = draw.push_time + draw.push_duration;
    p.force_N = draw.push_force;
    d.pushes.push_back(p);
  }
}

}  // namespace biped::learn
