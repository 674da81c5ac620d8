#pragma once
// Several seeds of one training run, each its own Trainer, on a pool of threads, with
// checkpoints to resume from; and the choice of the best of them by its checks.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "biped/learn/trainer.h"

namespace biped::learn {

// Trains `seeds` (one Trainer each) on up to `threads` threads. `checkpoint_path(i)`
// names seed i's checkpoint file (empty: none); with `resume` an existing checkpoint
// is continued. `on_progress(i, episode)` is called from the worker threads.
struct MultiTrainOptions {
  int threads = 1;
  bool resume = false;
  std::function<std::string(size_t)> checkpoint_path;
  std::function<void(size_t, long)> on_progress;
  // > 0: stop every seed after this many episodes (checkpoint written), as an
  // interrupted run would; the caller then writes no outputs.
  long stop_after = 0;
};
std::vector<std::unique_ptr<Trainer>> trainSeeds(const TrainConfig& config, const BipedModel& model,
                                                 const std::vector<long>& seeds,
                                                 const MultiTrainOptions& options);

// The greedy-check score a trainer's written policy has (-1 without checks), and the
// index of the trainer with the best one (ties: the first).
double checkScore(const Trainer& t);
size_t bestTrainer(const std::vector<std::unique_ptr<Trainer>>& trainers);

}  // namespace biped::learn
