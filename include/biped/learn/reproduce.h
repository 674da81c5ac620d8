#pragma once
// biped reproduce-paper: the paper's configuration (162 boxes, ±10 N m, dt 0.02 s,
// 14000 episodes, three (α, γ) pairs, trunk mass 4 and 8.5 kg, several seeds), the
// project's working configuration and LQR, trained and evaluated the same way; the
// result holds one table, the physical reason the paper's setting fails
// (learn/paper_analysis.h), the policies, and each row's best run for the phase
// portraits θ̇1 vs θ1 and θ̇2 vs θ2 (the paper's Fig. 4 and 5). report/paper_output.h
// writes it.
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "biped/control/trajectory.h"
#include "biped/learn/paper_analysis.h"
#include "biped/learn/q_table.h"
#include "biped/learn/train_config.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

struct ReproduceOptions {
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
  PlantKind eval_plant = PlantKind::kSimbody;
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

// Everything the reproduction found, for the output layer (report/paper_output.h) to
// write: the table, every trained policy, each row's best evaluation run, and the
// physics of the paper's setting computed from the model.
struct PaperReproduction {
  struct Run {
    std::string slug;   // file-name stem, e.g. "paper_a0.5_g0.85_m8.5"
    std::string label;  // e.g. "paper (alpha 0.5, gamma 0.85), 8.5 kg"
    Trajectory trajectory;
  };
  struct SideBySide {  // the paper's Fig. 4/5 at one mass: paper (0.5, 0.85), working, LQR
    double trunk_mass = 0.0;
    std::vector<Run> runs;
  };
  std::vector<ReproduceRow> rows;
  std::vector<std::pair<std::string, Policy>> policies;  // file stem → trained policy
  std::vector<Run> best_runs;                            // one per row, in row order
  std::vector<SideBySide> side_by_side;                  // one per mass
  std::vector<PaperAnalysis> analyses;                   // per mass, on the evaluation plant
  std::vector<PaperAnalysis> quick_analyses;             // per mass, twin, shallow search
  double dt = 0.0;                                       // s, control period
  double wall_s = 0.0;                                   // s, the whole reproduction
};

PaperReproduction reproducePaper(const ReproduceOptions& options);

}  // namespace biped::learn
