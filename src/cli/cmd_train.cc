// biped train: tabular Q-learning of a balance policy on a plant (learn/trainer.h),
// written as DIR/policy.qtable with progress.csv, checks.csv, config.yaml and
// summary.json. --set overrides go to the model when their first key is a model
// section (gravity, control_dt, shank, trunk, ankle, knee, phase) or starts with
// "model.", and to the training config otherwise (or with "config.").
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "cli/command.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "biped/io/json.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"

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
};

bool isModelKey(const std::string& key) {
  static const char* keys[] = {"gravity", "control_dt", "shank", "trunk", "ankle", "knee", "phase"};
  for (const char* k : keys)
    if (key == k) return true;
  return false;
}

void splitSets(const std::vector<std::string>& sets, std::vector<std::string>& model,
               std::vector<std::string>& config) {
  for (const auto& s : sets) {
    if (s.rfind("model.", 0) == 0) model.push_back(s.substr(6));
    else if (s.rfind("config.", 0) == 0) config.push_back(s.substr(7));
    else if (isModelKey(s.substr(0, s.find_first_of(".=")))) model.push_back(s);
    else config.push_back(s);
  }
}

// CSVs start with their header row; seed, model and config are in summary.json and
// config.yaml beside them.
void writeOutputs(const learn::Trainer& t, const std::string& dir) {
  io::ensureDirectory(dir);
  learn::writePolicy(io::joinPath(dir, "policy.qtable"), t.policy());
  io::CsvWriter p(learn::progressColumns());
  for (const auto& r : t.progress())
    p.addRow({double(r.episode), r.steps, r.ret, r.epsilon, r.alpha, r.balance_time, double(r.env_steps)});
  p.write(io::joinPath(dir, "progress.csv"));
  if (!t.checks().empty()) {
    std::vector<std::string> cols = {"episode", "score"};
    const auto& masses = t.config().check.masses;
    if (masses.empty()) cols.push_back("success");
    for (double m : masses) cols.push_back("success_mass_" + io::formatDouble(m));
    io::CsvWriter c(cols);
    for (const auto& r : t.checks()) {
      std::vector<double> row = {double(r.episode), r.score};
      row.insert(row.end(), r.success.begin(), r.success.end());
      c.addRow(row);
    }
    c.write(io::joinPath(dir, "checks.csv"));
  }
}

long visitedCells(const learn::QTable& t, float init) {
  long n = 0;
  for (size_t c = 0; c < t.cells(); ++c) {
    const float* q = t.row(c);
    for (size_t a = 0; a < t.actionCount(); ++a)
      if (q[a] != init) { ++n; break; }
  }
  return n;
}

void run(const Args& a) {
  std::vector<std::string> model_sets, config_sets;
  splitSets(a.model.sets, model_sets, config_sets);
  const BipedModel model = loadModel(a.model.path, model_sets);
  learn::TrainConfig config = learn::loadTrainConfig(a.config, config_sets);
  config.seed = a.seed;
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

  // Progress bar on a terminal only.
  const bool tty = ::isatty(STDERR_FILENO);
  std::mutex mu;
  std::vector<long> done(seeds.size(), 0);
  const auto t0 = std::chrono::steady_clock::now();
  learn::MultiTrainOptions opt;
  opt.threads = threads;
  opt.resume = a.resume;
  opt.checkpoint_path = [&](size_t i) { return io::joinPath(seedDir(i), "checkpoint.qckpt"); };
  opt.on_progress = [&](size_t i, long episode) {
    if (!tty) return;
    std::lock_guard<std::mutex> lock(mu);
    done[i] = episode;
    long sum = 0;
    for (long d : done) sum += d;
    const double frac = double(sum) / (double(config.episodes) * seeds.size());
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int width = 30, fill = static_cast<int>(frac * width);
    std::fprintf(stderr, "\rtrain [%.*s%*s] %5.1f%%  %.0f s elapsed, ~%.0f s left ", fill,
                 "##############################", width - fill, "", 100 * frac, el,
                 frac > 0 ? el * (1 - frac) / frac : 0.0);
    std::fflush(stderr);
  };
  opt.stop_after = a.stop_after;
  auto trainers = learn::trainSeeds(config, model, seeds, opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (tty) std::fprintf(stderr, "\n");
  if (a.stop_after > 0 && !trainers[0]->done()) {
    std::printf("stopped after %ld of %ld episodes; checkpoint in %s; continue with --resume\n",
                trainers[0]->episode(), config.episodes, opt.checkpoint_path(0).c_str());
    return;
  }

  // Pick the seed with the best greedy check (ties: the lower seed).
  auto score = [](const learn::Trainer& t) {
    if (t.checks().empty()) return -1.0;
    return t.config().check.keep_best ? t.bestScore() : t.checks().back().score;
  };
  size_t best = 0;
  for (size_t i = 1; i < trainers.size(); ++i)
    if (score(*trainers[i]) > score(*trainers[best])) best = i;
  long total_steps = 0;
  for (size_t i = 0; i < trainers.size(); ++i) {
    total_steps += trainers[i]->envSteps();
    writeOutputs(*trainers[i], seedDir(i));
    if (a.seeds > 1 && i == best) writeOutputs(*trainers[i], a.out);
  }
  const learn::Trainer& t = *trainers[best];
  const learn::Policy policy = t.policy();
  learn::TrainConfig resolved = t.config();
  io::writeFileAtomic(io::joinPath(a.out, "config.yaml"),
                      learn::trainConfigToYaml(resolved, "biped train: fully resolved training config "
                                                         "(model " + a.model.path + ", hash " +
                                                         modelHashHex(model) + ")"));
  io::Json s = io::Json::object();
  s.set("seed", resolved.seed);
  s.set("seeds", io::Json::arrayOf(seeds));
  s.set("episodes", resolved.episodes);
  s.set("env_steps", t.envSteps());
  s.set("env_steps_all_seeds", total_steps);
  s.set("policy_episode", policy.info.episodes);
  s.set("policy_env_steps", policy.info.env_steps);
  s.set("wall_time_s", wall);
  s.set("threads", threads);
  s.set("steps_per_second", wall > 0 ? total_steps / wall : 0.0);
  s.set("plant", resolved.plant);
  s.set("dt", t.dt());
  s.set("grid", t.table().grid().shape());
  s.set("cells", static_cast<long>(t.table().cells()));
  s.set("actions", static_cast<long>(t.table().actionCount()));
  s.set("cells_visited", visitedCells(policy.table, static_cast<float>(resolved.q_init)));
  s.set("longest_episode_steps", t.longestEpisode());
  if (!t.progress().empty()) {
    s.set("last_block_mean_steps", t.progress().back().steps);
    s.set("last_block_mean_return", t.progress().back().ret);
  }
  if (!t.checks().empty()) {
    s.set("best_check_episode", t.bestEpisode());
    s.set("best_check_score", t.bestScore());
    io::Json per = io::Json::object();
    const auto& masses = resolved.check.masses;
    const learn::CheckRow* chosen = &t.checks().back();
    for (const auto& c : t.checks())
      if (c.episode == t.bestEpisode()) chosen = &c;
    for (size_t m = 0; m < chosen->success.size(); ++m)
      per.set(masses.empty() ? "model" : io::formatDouble(masses[m]), chosen->success[m]);
    s.set("check_success_by_mass", per);
    io::Json all = io::Json::array();
    for (const auto& tr : trainers) all.push(score(*tr));
    s.set("best_check_score_by_seed", all);
  }
  s.set("model", a.model.path);
  s.set("model_hash", modelHashHex(model));
  io::writeFileAtomic(io::joinPath(a.out, "summary.json"), s.dump() + "\n");

  std::printf("trained %ld episodes (%ld environment steps, %s plant, %s grid, %zu actions) in %.1f s",
              resolved.episodes, total_steps, resolved.plant.c_str(), t.table().grid().shape().c_str(),
              t.table().actionCount(), wall);
  if (a.seeds > 1) std::printf(" over %d seeds on %d threads; kept seed %ld", a.seeds, threads, resolved.seed);
  std::printf("\n");
  if (!t.checks().empty()) {
    std::printf("greedy check on the %s plant (best at episode %ld):", resolved.plant.c_str(), t.bestEpisode());
    const learn::CheckRow* chosen = &t.checks().back();
    for (const auto& c : t.checks())
      if (c.episode == t.bestEpisode()) chosen = &c;
    for (size_t m = 0; m < chosen->success.size(); ++m)
      std::printf(" %s kg %.2f", resolved.check.masses.empty() ? "model" : io::formatDouble(resolved.check.masses[m]).c_str(),
                  chosen->success[m]);
    std::printf("\n");
  }
  std::printf("wrote %s/{policy.qtable, progress.csv, config.yaml, summary.json}\n", a.out.c_str());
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
