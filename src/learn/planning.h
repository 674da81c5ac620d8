#pragma once
// Planning sweeps (learning.planning, train_config.h): the Q-learning update on
// transitions simulated on the training plant from every table row, for every action.
#include "biped/learn/q_table.h"
#include "biped/learn/randomize.h"
#include "biped/learn/rng.h"
#include "biped/learn/train_config.h"
#include "biped/control/episode.h"

namespace biped::learn {

// One sweep over every row of `table` in order: the row's state (its node or box
// centre, at a trunk mass drawn from `rng` within the row's mass bin and the training
// range), one control step of each action on `ep` with `draw` on top of `nominal`, then
// Q ← Q + α (r + γ max Q(x') − Q) (through x's features when sampled), or α (failure − Q)
// when the step fails. Averaged: every target read from the table before the sweep (over
// `planning.horizon` steps of the table's own command), and each row moved toward their
// mean weighted by how much each sample reads it, after the last row. Rows whose
// state is already outside the failure bounds take the failure reward. `rate_factors`:
// the reward's rate-cost factor per mass bin (one without a mass axis).
// `scratch` holds each row's episode spec (its storage reused).
void planningSweep(QTable& table, Episode& ep, const EpisodeSpec& nominal, EpisodeSpec& scratch,
                   const EpisodeDraw& draw, const TrainConfig& config, float alpha,
                   const std::vector<double>& rate_factors, Rng& rng);

}  // namespace biped::learn
