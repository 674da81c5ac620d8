#pragma once
// The random streams of training and evaluation: the project's deterministic Rng
// (io/random.h) and the purposes learn/ draws for.
#include "biped/core/random.h"

namespace biped::learn {

using biped::Rng;

// Purposes of the random streams (keep the numbers stable: they fix the bytes).
enum RngPurpose : uint64_t {
  kTrainEpisode = 1,   // initial state, trunk mass, exploration of one training episode
  kEvalEpisode = 2,    // initial state of one evaluation episode
  kGreedyCheck = 3,    // initial states of the periodic greedy checks during training
  kRandomizeDraw = 4,  // the randomized plant, noise levels, delay, lag, push of one training episode
  kRandomizeNoise = 5, // per-step sensor and torque noise of one training episode
  kCheckDraw = 6,      // the randomized plants of the greedy checks (validation, apart from training)
  kCheckNoise = 7,     // their per-step noise
  kPlanning = 8,       // the trunk masses of one planning sweep
};

}  // namespace biped::learn
