// biped reproduce-paper: the paper's Q-learning configuration next to the project's
// working configuration and LQR, with the physical reason the paper's setting fails
// (learn/reproduce.h).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli/command.h"
#include "biped/io/atomic_file.h"
#include "biped/core/error.h"
#include "biped/io/format.h"
#include "biped/learn/reproduce.h"
#include "biped/report/paper_output.h"
#include "biped/model/model_yaml.h"

namespace biped::cli {
namespace {

struct Args {
  std::string model = dataFile("models/paper_biped.yaml");
  std::vector<std::string> sets;
  std::string config;
  std::string out;
  int seeds = 5;
  int working_seeds = 2;
  long seed = 1;
  long episodes = 14000;
  long working_episodes = 0;
  long eval_episodes = 200;
  long eval_seed = 1000;
  int threads = 2;
  bool quick = false;
};

void run(const Args& a, const std::string& command_line) {
  auto routed = routeSets(a.sets, {"config"}, "config");
  const std::vector<std::string>& model_sets = routed["model"];
  const std::vector<std::string>& config_sets = routed["config"];
  learn::ReproduceOptions o;
  o.model = loadModel(a.model, model_sets);
  o.model_label = a.model;
  o.working = learn::loadTrainConfig(a.config, config_sets);
  if (a.working_episodes > 0) o.working.episodes = a.working_episodes;
  o.paper.episodes = a.episodes;
  o.paper_seeds = a.seeds;
  o.working_seeds = a.working_seeds;
  o.first_seed = a.seed;
  o.eval_episodes = a.eval_episodes;
  o.eval_seed = a.eval_seed;
  o.threads = a.threads;
  if (a.quick) {
    // A few minutes on 2 cores: a shorter working training, fewer evaluation episodes.
    o.working.episodes = a.working_episodes > 0 ? a.working_episodes : 40;  // 40 sweeps
    o.working_seeds = 1;
    o.eval_episodes = std::min<long>(a.eval_episodes, 50);
  }
  if (o.paper_seeds < 1 || o.working_seeds < 1) throw InputError("--seeds and --working-seeds must be >= 1");
  if (o.eval_episodes < 1) throw InputError("--eval-episodes must be >= 1");
  o.command_line = command_line;
  const auto t0 = std::chrono::steady_clock::now();
  // Progress lines on a terminal only (logs and pipes stay clean).
  if (::isatty(STDERR_FILENO)) o.log = [t0](const std::string& s) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "[%6.1f s] %s\n", el, s.c_str());
  };
  const learn::PaperReproduction res = learn::reproducePaper(o);
  report::writePaperReproduction(a.out, res, o);
  const auto& rows = res.rows;
  std::printf("%-8s %5s %5s %6s %5s %8s %8s %8s %9s %9s\n", "config", "alpha", "gamma", "mass", "seeds",
              "success", "balance", "longest", "amp1", "amp2");
  for (const auto& r : rows)
    std::printf("%-8s %5s %5s %6.2f %5d %8.3f %8.2f %8ld %9s %9s\n", r.config.c_str(),
                io::formatGeneral(r.alpha, 3).c_str(), io::formatGeneral(r.gamma, 3).c_str(), r.trunk_mass,
                r.seeds, r.success_rate, r.mean_balance_time, r.longest_episode_steps,
                io::formatFixed(r.amplitude_theta1, 4).c_str(), io::formatFixed(r.amplitude_theta2, 4).c_str());
  std::printf("wrote %s{results.csv, results.md, README.md, fig_m*_theta*.svg, phase/, policies/}\n",
              io::joinPath(a.out, "").c_str());
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand(
      "reproduce-paper",
      "Train the paper's Q-learning configuration, the project's working one and LQR; "
      "write the comparison table, the physical reason the paper's setting fails, and phase portraits");
  cmd->add_option("--model", args->model, "Model YAML")->capture_default_str();
  cmd->add_option("--set", args->sets,
                  "Override a field, PATH=VALUE (repeatable): model fields by their model path, "
                  "working-config fields otherwise (or model.PATH / config.PATH)")
      ->take_last()
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--config", args->config, "Working training config (default: the built-in default)");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--seeds", args->seeds, "Seeds per paper configuration")->capture_default_str();
  cmd->add_option("--working-seeds", args->working_seeds, "Seeds of the working configuration")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "First training seed")->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "Training episodes of the paper configuration")
      ->capture_default_str();
  cmd->add_option("--working-episodes", args->working_episodes,
                  "Training episodes of the working configuration (default: its config)");
  cmd->add_option("--eval-episodes", args->eval_episodes, "Evaluation episodes per row and seed")
      ->capture_default_str();
  cmd->add_option("--eval-seed", args->eval_seed, "Evaluation seed")->capture_default_str();
  addThreadsOption(cmd, args->threads, "Worker threads");
  cmd->add_flag("--quick", args->quick,
                "A few minutes: working config 40000 episodes and 1 seed, 50 evaluation episodes");
  cmd->callback([args, cmd] {
    std::string line = "biped reproduce-paper";
    for (const auto* opt : cmd->get_options())
      if (opt->count() > 0 && opt->get_name() != "--help")
        for (const auto& v : opt->results()) line += " " + opt->get_name() + (v == "true" && opt->get_expected_min() == 0 ? std::string() : " " + v);
    run(*args, line);
  });
}

}  // namespace

BIPED_COMMAND("reproduce-paper", setup);

}  // namespace biped::cli
