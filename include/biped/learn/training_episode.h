#pragma once
// What one training episode's draw (learn/randomize.h) means as an episode of the
// engine (control/episode.h), so the trainer, its greedy checks and its planning
// sweeps meet the disturbances exactly as `biped scenario` and `biped robustness` do.
#include "biped/control/episode.h"
#include "biped/learn/randomize.h"

namespace biped::learn {

// The nominal episode of a training run: `model` on `plant_kind`, control period dt,
// failure bounds `bounds`, nothing drawn.
EpisodeSpec nominalTrainingEpisode(const BipedModel& model, PlantKind plant_kind,
                                   const PlantOptions& options, double dt_s, const FailureBounds& bounds);

// Writes into `out` the episode of `draw` on top of `nominal`: the drawn robot (or the
// nominal one), told `told_kg` kg throughout and carrying told_kg × draw.trunk_scale
// (told_kg <= 0: told the nominal model's phase schedule, carrying the robot's with its
// phase masses scaled by draw.trunk_scale), the draw's sensor and torque noise, delay,
// lag and push. Reuses out's storage, so a warm `out` does not allocate.
void drawnTrainingEpisode(const EpisodeSpec& nominal, const EpisodeDraw& draw, double told_kg, EpisodeSpec& out);

}  // namespace biped::learn
