#pragma once
// The output layer of `biped train` (learn/trainer.h): per seed DIR/policy.qtable,
// DIR/progress.csv (one row per block of episodes) and DIR/checks.csv (the greedy
// checks), and for the run DIR/config.yaml (the fully resolved config, seed and
// uncertainty included), DIR/summary.json and the lines train prints. CSVs start with
// their header row; what they come from is in summary.json.
#include <memory>
#include <string>
#include <vector>

#include "biped/io/json.h"
#include "biped/learn/train_seeds.h"
#include "biped/learn/trainer.h"

namespace biped::report {

// What a run's summary records beyond the trainers themselves.
struct TrainRunInfo {
  std::string model;        // model file
  std::string model_hash;
  std::string uncertainty;  // identify.json the plants were drawn from ("" none)
  std::vector<long> seeds;
  int threads = 1;
  double wall_time_s = 0.0;
};

// policy.qtable, progress.csv, checks.csv (when there were checks) of one trainer.
void writeTrainerFiles(const learn::Trainer& t, const std::string& dir);

// summary.json of a run whose kept seed is trainers[best].
io::Json trainSummaryJson(const std::vector<std::unique_ptr<learn::Trainer>>& trainers, size_t best,
                          const TrainRunInfo& info);

// Everything of a run: each seed's files in seed_dirs[i] (and, with several seeds, the
// kept one's also in `out`), then out/config.yaml and out/summary.json.
void writeTrainRun(const std::string& out, const std::vector<std::string>& seed_dirs,
                   const std::vector<std::unique_ptr<learn::Trainer>>& trainers, size_t best,
                   const TrainRunInfo& info);

// The lines train prints about a finished run.
std::string trainSummaryText(const std::vector<std::unique_ptr<learn::Trainer>>& trainers, size_t best,
                             const TrainRunInfo& info, const std::string& out);

}  // namespace biped::report
