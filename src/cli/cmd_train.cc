// biped train: tabular Q-learning of a balance policy on a plant (learn/trainer.h),
// written by the output layer (report/train_output.h) as DIR/policy.qtable with
// progress.csv, checks.csv, config.yaml and summary.json: parse, train, write.
// --set overrides go to the model when their first key is a model section (gravity,
// control_dt, shank, trunk, ankle, knee, phase) or starts with "model.", and to the
// training config otherwise (or with "config.").

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "cli/command.h"
#include "cli/progress.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/io/json.h"
#include "biped/learn/randomize.h"
#include "biped/learn/train_seeds.h"
#include "biped/learn/train_checks.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"
#include "biped/report/train_output.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  std::string config;
  long seed = 1;
  int seeds = 1;
  int threads = 0;
  std::string out;
  bool resume = false;
  long stop_after = 0;
  std::string uncertainty;
  double uncertainty_scale = 1.0;
};

// The training config of the run: the file or the default with --set, adapted to the
// model, the seed and --uncertainty applied; its warnings on stderr.
learn::TrainConfig runConfig(const Args& a, const BipedModel& model, const std::vector<std::string>& sets) {
  learn::TrainConfig config = learn::adaptToModel(learn::loadTrainConfig(a.config, sets), model);
  config.seed = a.seed;
  if (!(a.uncertainty_scale >= 0) || !std::isfinite(a.uncertainty_scale))
    throw InputError("--uncertainty-scale must be a finite number >= 0");
  if (!a.uncertainty.empty())
    config.randomize.uncertainty = learn::readUncertainty(a.uncertainty, model, a.uncertainty_scale);
  for (const std::string& w : learn::trainingWarnings(config, model))
    std::fprintf(stderr, "biped: warning: %s\n", w.c_str());
  return config;
}

// Trains every seed (learn::trainSeeds), with a progress bar over all of them on a terminal.
std::vector<std::unique_ptr<learn::Trainer>> trainWithProgress(const learn::TrainConfig& config,
                                                               const BipedModel& model,
                                                               const std::vector<long>& seeds,
                                                               learn::MultiTrainOptions& opt) {
  ProgressBar bar("train", config.episodes * static_cast<long>(seeds.size()));
  std::mutex mu;
  std::vector<long> done(seeds.size(), 0);
  opt.on_progress = [&](size_t i, long episode) {
    if (!bar.active()) return;
    long sum = 0;
    {
      std::lock_guard<std::mutex> lock(mu);
      done[i] = episode;
      for (long d : done) sum += d;
    }
    bar.update(sum);
  };
  auto trainers = learn::trainSeeds(config, model, seeds, opt);
  opt.on_progress = nullptr;  // it refers to this function's bar
  bar.finish();
  return trainers;
}

void run(const Args& a) {
  // "config.x=v" and bare training-config paths go to the config, model paths to the model.
  auto routed = routeSets(a.model.sets, {"config"}, "config");
  const BipedModel model = loadModel(a.model.path, routed["model"]);
  const learn::TrainConfig config = runConfig(a, model, routed["config"]);
  if (a.seeds < 1) throw InputError("--seeds must be >= 1");
  if (a.seed < 0) throw InputError("--seed must be >= 0");
  std::vector<long> seeds;
  for (int i = 0; i < a.seeds; ++i) seeds.push_back(a.seed + i);
  const int threads = a.threads > 0 ? a.threads : std::min(a.seeds, 2);

  io::ensureDirectory(a.out);
  auto seedDir = [&](size_t i) {
    return a.seeds == 1 ? a.out : io::joinPath(a.out, "seed_" + std::to_string(seeds[i]));
  };
  for (size_t i = 0; i < seeds.size(); ++i) io::ensureDirectory(seedDir(i));

  const auto t0 = std::chrono::steady_clock::now();
  learn::MultiTrainOptions opt;
  opt.threads = threads;
  opt.resume = a.resume;
  opt.checkpoint_path = [&](size_t i) { return io::joinPath(seedDir(i), "checkpoint.qckpt"); };
  opt.stop_after = a.stop_after;
  auto trainers = trainWithProgress(config, model, seeds, opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.stop_after > 0 && !trainers[0]->done()) {
    std::printf("stopped after %ld of %ld episodes; checkpoint in %s; continue with --resume\n",
                trainers[0]->episode(), config.episodes, opt.checkpoint_path(0).c_str());
    return;
  }

  const size_t best = learn::bestTrainer(trainers);
  report::TrainRunInfo info;
  info.model = a.model.path;
  info.model_hash = modelHashHex(model);
  info.uncertainty = a.uncertainty;
  info.seeds = seeds;
  info.threads = threads;
  info.wall_time_s = wall;
  std::vector<std::string> dirs;
  for (size_t i = 0; i < seeds.size(); ++i) dirs.push_back(seedDir(i));
  report::writeTrainRun(a.out, dirs, trainers, best, info);
  std::printf("%s", report::trainSummaryText(trainers, best, info, a.out).c_str());
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand("train", "Train a tabular Q-learning balance policy");
  addModelOptions(cmd, args->model);
  cmd->get_option("--set")->description(
      "Override one field, PATH=VALUE (repeatable): model fields by their model path "
      "(trunk.mass=4, ankle.damping=0.01, or model.PATH), training-config fields otherwise "
      "(learning.gamma=0.9, episodes=2000, or config.PATH)");
  cmd->add_option("--config", args->config,
                  "Training config YAML (default: the built-in default = models/training/default.yaml)");
  cmd->add_option("--seed", args->seed, "Random seed (same seed, same bytes)")->capture_default_str();
  cmd->add_option("--seeds", args->seeds,
                  "Train seeds SEED..SEED+K-1 and keep the one with the best greedy check")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads (default: min(seeds, 2))");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--uncertainty", args->uncertainty,
                  "identify.json of biped identify: train on plants drawn per episode from its fitted "
                  "values and covariance (clipped at physical bounds); the controller's model stays --model");
  cmd->add_option("--uncertainty-scale", args->uncertainty_scale,
                  "Scale K of the identification's standard errors (draws from N(value, K^2 cov))")
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume,
                "Continue from DIR's checkpoint (same config, seed and model): same bytes as an "
                "uninterrupted run");
  cmd->add_option("--stop-after", args->stop_after,
                  "Stop after N episodes leaving only the checkpoint, as an interrupted run would "
                  "(for testing --resume)");
  cmd->callback([args] { run(*args); });
}

}  // namespace

BIPED_COMMAND("train", setup);

}  // namespace biped::cli
