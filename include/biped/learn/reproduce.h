#pragma once
// biped reproduce-paper: the paper's configuration (162 boxes, ±10 N m, dt 0.02 s,
// 14000 episodes, three (α, γ) pairs, trunk mass 4 and 8.5 kg, several seeds), the
// project's working configuration and LQR, trained and evaluated the same way and
// written as one table (results.csv, results.md), a README.md with the physical
// reason the paper's setting fails (learn/paper_analysis.h), policies, and phase
// portraits θ̇1 vs θ1 and θ̇2 vs θ2 (the paper's Fig. 4 and 5) of each row's best run.
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "biped/learn/train_config.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

struct ReproduceOptions {
  std::string out;
  BipedModel model;
  std::string model_label;  // for the README (path)
  TrainConfig paper = TrainConfig::paper();
  TrainConfig working = TrainConfig::defaults();
  std::vector<std::pair<double, double>> alpha_gamma = {{0.4, 0.8}, {0.5, 0.85}, {0.6, 0.9}};
  std::vector<double> masses = {4.0, 8.5};
  int paper_seeds = 5;
  int working_seeds = 2;
  long first_seed = 1;
  long eval_episodes = 200;
  long eval_seed = 1000;  // apart from every training seed's streams
  double eval_duration = 10.0;
  std::string eval_plant = "simbody";
  int threads = 2;
  std::string command_line;  // recorded in the README
  std::function<void(const std::string&)> log;  // progress lines (stderr)
};

struct ReproduceRow {
  std::string config;
  double alpha = NAN, gamma = NAN;
  double trunk_mass = 0.0;
  int seeds = 0;
  double success_rate = 0.0;       // mean over seeds
  double mean_balance_time = 0.0;  // mean over seeds, s
  long longest_episode_steps = 0;  // longest training episode over the seeds (LQR: evaluation)
  long longest_eval_steps = 0;
  double amplitude_theta1 = NAN, amplitude_theta2 = NAN;  // mean over successful episodes
  long train_env_steps = 0;        // all seeds
  double train_wall_s = 0.0;
};

std::vector<ReproduceRow> reproducePaper(const ReproduceOptions& options);

}  // namespace biped::learn
