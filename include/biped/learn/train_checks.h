#pragma once
// Checks of a training run against its model that do not refuse it: the settings that
// train but teach little (each one a warning line for the caller to show).
#include <string>
#include <vector>

#include "biped/learn/train_config.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

// The warnings of training `config` (adaptToModel resolved) on `model`, one line each
// without a prefix, in a fixed order: identification values that differ from the
// model's (randomize.uncertainty), delay x lag ranges the model's LQR cannot balance
// (randomize.delay, randomize.lag), and mass bins whose lag-margin prior falls back to
// the mid-mass design (learning.prior_gain).
std::vector<std::string> trainingWarnings(const TrainConfig& config, const BipedModel& model);

}  // namespace biped::learn
