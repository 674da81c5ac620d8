#include "biped/learn/reproduce.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "biped/control/lqr.h"
#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/paper_analysis.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"
#include "biped/report/svg_plot.h"

namespace biped::learn {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(double v, int digits = 3) {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
std::string g(double v) { return io::formatDouble(v); }

BipedModel atMass(const BipedModel& m, double mass) {
  BipedModel c = m;
  c.trunk.mass = mass;
  c.phase.schedule = ScheduleKind::kConstant;
  c.phase.transitions.clear();
  return c;
}

// The outcome of one row: every seed's evaluation and training numbers.
struct RowRuns {
  ReproduceRow row;
  std::vector<EvalResult> evals;
  std::vector<std::shared_ptr<const QTable>> tables;  // empty for LQR
  std::unique_ptr<Controller> lqr;
  EvalSpec spec;
  BipedModel model;
};

EvalSpec evalSpec(const ReproduceOptions& o, double dt, double mass) {
  EvalSpec s;
  s.episodes = o.eval_episodes;
  s.seed = static_cast<uint64_t>(o.eval_seed);
  s.duration = o.eval_duration;
  s.dt = dt;
  s.plant = o.eval_plant;
  s.trunk_mass = mass;
  s.threads = o.threads;
  return s;
}

void summarize(RowRuns& r) {
  ReproduceRow& row = r.row;
  row.seeds = static_cast<int>(r.evals.size());
  double succ = 0, time = 0, a1 = 0, a2 = 0;
  long with_amp = 0;
  for (const auto& e : r.evals) {
    succ += e.success_rate;
    time += e.mean_balance_time;
    row.longest_eval_steps = std::max(row.longest_eval_steps, e.longest_steps);
    if (e.successes > 0) {
      a1 += e.amplitude_theta1 * e.successes;
      a2 += e.amplitude_theta2 * e.successes;
      with_amp += e.successes;
    }
  }
  row.success_rate = succ / r.evals.size();
  row.mean_balance_time = time / r.evals.size();
  row.amplitude_theta1 = with_amp ? a1 / with_amp : NAN;
  row.amplitude_theta2 = with_amp ? a2 / with_amp : NAN;
}

size_t bestSeed(const RowRuns& r) {
  size_t best = 0;
  for (size_t i = 1; i < r.evals.size(); ++i) {
    const auto& a = r.evals[i];
    const auto& b = r.evals[best];
    if (a.success_rate > b.success_rate ||
        (a.success_rate == b.success_rate && a.mean_balance_time > b.mean_balance_time))
      best = i;
  }
  return best;
}

Trajectory bestRun(const RowRuns& r) {
  const size_t s = bestSeed(r);
  std::unique_ptr<Controller> ctl;
  if (r.tables.empty()) ctl = std::make_unique<LqrController>(*dynamic_cast<const LqrController*>(r.lqr.get()));
  else ctl = std::make_unique<QPolicyController>(r.tables[s]);
  return evaluationEpisode(r.model, *ctl, r.spec, r.evals[s].best_episode);
}

std::string slug(const ReproduceRow& r) {
  std::string s = r.config;
  if (std::isfinite(r.alpha)) s += "_a" + g(r.alpha) + "_g" + g(r.gamma);
  return s + "_m" + g(r.trunk_mass);
}

std::string label(const ReproduceRow& r) {
  std::string s = r.config;
  if (std::isfinite(r.alpha)) s += " (alpha " + g(r.alpha) + ", gamma " + g(r.gamma) + ")";
  return s + ", " + g(r.trunk_mass) + " kg";
}

void phasePlots(const std::string& dir, const std::string& name, const std::string& title,
                const std::vector<std::pair<std::string, Trajectory>>& runs, const FailureBounds& b) {
  report::SvgPlot p1("Phase portrait theta1 (paper Fig. 4): " + title, "theta1 [rad]", "omega1 [rad/s]");
  report::SvgPlot p2("Phase portrait theta2 (paper Fig. 5): " + title, "theta2 [rad]", "omega2 [rad/s]");
  for (const auto& [lab, tr] : runs) {
    report::Series s1, s2;
    s1.label = s2.label = lab;
    s1.x = tr.column(1);
    s1.y = tr.column(3);
    s2.x = tr.column(2);
    s2.y = tr.column(4);
    if (tr.samples.size() < 10) s1.markers = s2.markers = true;
    p1.add(s1);
    p2.add(s2);
  }
  p1.vline(-b.theta1, "bound").vline(b.theta1);
  p2.vline(-b.theta2, "bound").vline(b.theta2);
  p1.write(io::joinPath(dir, name + "_theta1.svg"));
  p2.write(io::joinPath(dir, name + "_theta2.svg"));
}

std::string resultsCsv(const std::vector<ReproduceRow>& rows) {
  std::ostringstream o;
  o << "config,alpha,gamma,trunk_mass,seeds,success_rate,mean_balance_time,longest_episode_steps,"
       "amplitude_theta1,amplitude_theta2,longest_eval_steps,train_env_steps,train_wall_s\n";
  for (const auto& r : rows) {
    o << r.config << "," << (std::isfinite(r.alpha) ? g(r.alpha) : "") << ","
      << (std::isfinite(r.gamma) ? g(r.gamma) : "") << "," << g(r.trunk_mass) << "," << r.seeds << ","
      << g(r.success_rate) << "," << g(r.mean_balance_time) << "," << r.longest_episode_steps << ","
      << (std::isfinite(r.amplitude_theta1) ? g(r.amplitude_theta1) : "") << ","
      << (std::isfinite(r.amplitude_theta2) ? g(r.amplitude_theta2) : "") << "," << r.longest_eval_steps
      << "," << r.train_env_steps << "," << fmt(r.train_wall_s, 2) << "\n";
  }
  return o.str();
}

std::string resultsMd(const std::vector<ReproduceRow>& rows) {
  std::ostringstream o;
  o << "| config | alpha | gamma | trunk mass [kg] | seeds | success rate | mean balance time [s] | "
       "longest training episode [steps] | amplitude theta1 [rad] | amplitude theta2 [rad] |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    o << "| " << r.config << " | " << (std::isfinite(r.alpha) ? g(r.alpha) : "-") << " | "
      << (std::isfinite(r.gamma) ? g(r.gamma) : "-") << " | " << g(r.trunk_mass) << " | " << r.seeds
      << " | " << fmt(r.success_rate, 3) << " | " << fmt(r.mean_balance_time, 2) << " | "
      << (r.config == "lqr" ? "- (eval " + std::to_string(r.longest_eval_steps) + ")"
                            : std::to_string(r.longest_episode_steps))
      << " | " << (std::isfinite(r.amplitude_theta1) ? fmt(r.amplitude_theta1, 4) : "-") << " | "
      << (std::isfinite(r.amplitude_theta2) ? fmt(r.amplitude_theta2, 4) : "-") << " |\n";
  }
  return o.str();
}

std::string stateText(const State4& x) {
  char b[160];
  std::snprintf(b, sizeof b, "theta1 %+.4f rad, theta2 %+.4f rad, omega1 %+.2f rad/s, omega2 %+.2f rad/s",
                x[0], x[1], x[2], x[3]);
  return b;
}

}  // namespace

std::vector<ReproduceRow> reproducePaper(const ReproduceOptions& o) {
  auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  io::ensureDirectory(o.out);
  const std::string pol_dir = io::joinPath(o.out, "policies");
  const std::string fig_dir = io::joinPath(o.out, "phase");
  io::ensureDirectory(pol_dir);
  io::ensureDirectory(fig_dir);
  const double dt = o.paper.dt > 0 ? o.paper.dt : o.model.control_dt;
  std::vector<std::unique_ptr<RowRuns>> runs;
  const auto t_all = Clock::now();

  auto seedsOf = [&](int n) {
    std::vector<long> s;
    for (int i = 0; i < n; ++i) s.push_back(o.first_seed + i);
    return s;
  };
  auto evaluateTables = [&](RowRuns& r) {
    for (const auto& t : r.tables)
      r.evals.push_back(evaluateController(
          r.model, QPolicyController(t), r.spec));
    summarize(r);
  };

  // 1. The paper's configuration: one training per (alpha, gamma, mass, seed).
  for (const auto& [alpha, gamma] : o.alpha_gamma) {
    for (double mass : o.masses) {
      auto r = std::make_unique<RowRuns>();
      r->row.config = "paper";
      r->row.alpha = alpha;
      r->row.gamma = gamma;
      r->row.trunk_mass = mass;
      r->model = atMass(o.model, mass);
      r->spec = evalSpec(o, dt, mass);
      TrainConfig c = o.paper;
      c.alpha = {alpha, alpha, "constant", 1.0};
      c.gamma = gamma;
      c.random_mass = false;
      const auto t0 = Clock::now();
      MultiTrainOptions mt;
      mt.threads = o.threads;
      auto trainers = trainSeeds(c, r->model, seedsOf(o.paper_seeds), mt);
      r->row.train_wall_s = since(t0);
      for (auto& t : trainers) {
        r->row.longest_episode_steps = std::max(r->row.longest_episode_steps, t->longestEpisode());
        r->row.train_env_steps += t->envSteps();
        Policy p = t->policy();
        writePolicy(io::joinPath(pol_dir, slug(r->row) + "_seed" + std::to_string(t->config().seed) + ".qtable"), p);
        r->tables.push_back(std::make_shared<const QTable>(std::move(p.table)));
      }
      evaluateTables(*r);
      log("paper alpha " + g(alpha) + " gamma " + g(gamma) + " mass " + g(mass) + " kg: " +
          std::to_string(o.paper_seeds) + " seeds x " + std::to_string(c.episodes) +
          " episodes, longest training episode " + std::to_string(r->row.longest_episode_steps) +
          " steps, success " + fmt(r->row.success_rate, 3));
      runs.push_back(std::move(r));
    }
  }

  // 2. The working configuration: trained once per seed (random trunk mass), evaluated
  //    at every mass.
  {
    const auto t0 = Clock::now();
    MultiTrainOptions mt;
    mt.threads = o.threads;
    log("working config: training " + std::to_string(o.working_seeds) + " seed(s) x " +
        std::to_string(o.working.episodes) + " episodes on the " + o.working.plant + " plant ...");
    auto trainers = trainSeeds(o.working, o.model, seedsOf(o.working_seeds), mt);
    const double wall = since(t0);
    long steps = 0, longest = 0;
    std::vector<std::shared_ptr<const QTable>> tables;
    for (auto& t : trainers) {
      steps += t->envSteps();
      longest = std::max(longest, t->longestEpisode());
      Policy p = t->policy();
      writePolicy(io::joinPath(pol_dir, "working_seed" + std::to_string(t->config().seed) + ".qtable"), p);
      tables.push_back(std::make_shared<const QTable>(std::move(p.table)));
    }
    log("working config: trained in " + fmt(wall, 1) + " s (" + std::to_string(steps) + " environment steps)");
    for (double mass : o.masses) {
      auto r = std::make_unique<RowRuns>();
      r->row.config = "working";
      r->row.trunk_mass = mass;
      r->row.longest_episode_steps = longest;
      r->row.train_env_steps = steps;
      r->row.train_wall_s = wall;
      r->model = atMass(o.model, mass);
      r->spec = evalSpec(o, dt, mass);
      r->tables = tables;
      evaluateTables(*r);
      log("working config at " + g(mass) + " kg: success " + fmt(r->row.success_rate, 3));
      runs.push_back(std::move(r));
    }
  }

  // 3. LQR, designed once at the middle of the phase masses.
  for (double mass : o.masses) {
    auto r = std::make_unique<RowRuns>();
    r->row.config = "lqr";
    r->row.trunk_mass = mass;
    r->model = atMass(o.model, mass);
    r->spec = evalSpec(o, dt, mass);
    const double design = 0.5 * (o.model.phase.trunk_mass_double_support + o.model.phase.trunk_mass_single_support);
    auto lqr = std::make_unique<LqrController>(LqrController::design(o.model, design, dt));
    r->evals.push_back(evaluateController(r->model, *lqr, r->spec));
    r->lqr = std::move(lqr);
    summarize(*r);
    r->row.longest_episode_steps = r->row.longest_eval_steps;
    log("lqr at " + g(mass) + " kg: success " + fmt(r->row.success_rate, 3));
    runs.push_back(std::move(r));
  }

  std::vector<ReproduceRow> rows;
  for (const auto& r : runs) rows.push_back(r->row);
  io::writeFileAtomic(io::joinPath(o.out, "results.csv"), resultsCsv(rows));
  io::writeFileAtomic(io::joinPath(o.out, "results.md"), resultsMd(rows));

  // Phase portraits: every row's best run, and the paper's Fig. 4/5 side by side.
  const FailureBounds bounds = o.paper.failure;
  std::vector<std::string> fig_names;
  for (const auto& r : runs) {
    const Trajectory tr = bestRun(*r);
    phasePlots(fig_dir, slug(r->row), label(r->row) + ", best run",
               {{label(r->row) + " (" + std::to_string(tr.samples.size() - 1) + " steps)", tr}}, bounds);
    fig_names.push_back(slug(r->row));
  }
  for (double mass : o.masses) {
    std::vector<std::pair<std::string, Trajectory>> side;
    for (const auto& r : runs) {
      if (r->row.trunk_mass != mass) continue;
      const bool show = r->row.config != "paper" ||
                        (std::fabs(r->row.alpha - 0.5) < 1e-9 && std::fabs(r->row.gamma - 0.85) < 1e-9);
      if (show) side.push_back({label(r->row), bestRun(*r)});
    }
    phasePlots(o.out, "fig_m" + g(mass), "best runs at " + g(mass) + " kg", side, bounds);
  }

  // README with the physics of the failure, computed from the model.
  std::ostringstream md;
  md << "# The paper reproduced: Q-learning balance of the biped's stance leg\n\n";
  md << "Generated by `" << (o.command_line.empty() ? "biped reproduce-paper" : o.command_line) << "` in "
     << fmt(since(t_all), 0) << " s. Model `" << o.model_label << "` (hash " << modelHashHex(o.model)
     << "), control period " << g(dt) << " s. Every row is evaluated on the **" << o.eval_plant
     << "** plant: " << o.eval_episodes << " episodes of " << g(o.eval_duration)
     << " s from random initial states, each component uniform in +-0.05 (rad, rad/s), evaluation seed "
     << o.eval_seed << " (its random streams are apart from every training seed's). Success = inside the "
        "paper's bounds |theta1| <= " << g(bounds.theta1) << " rad, |theta2| <= " << g(bounds.theta2)
     << " rad for the whole episode. Success rate and balance time are means over the seeds; the "
        "amplitude is half the peak-to-peak range of the angle over the last half of each successful "
        "episode (control/metrics.h limitCycleAmplitude), mean over the successful episodes. "
        "\"Longest training episode\" is the longest episode any seed had while learning (LQR: in "
        "evaluation).\n\n";
  md << resultsMd(rows) << "\n";
  md << "- **paper**: the paper's configuration: the 162 boxes of its Table 1 on (theta1, theta1 rate, "
        "theta2, theta2 rate), actions +-10 N m, dt 0.02 s, " << o.paper.episodes
     << " episodes per seed, reward -1 on failure and 0 otherwise, epsilon-greedy with epsilon "
     << g(o.paper.epsilon.start) << " (the paper gives none), constant alpha, trained on the "
     << o.paper.plant << " plant at a fixed trunk mass.\n";
  md << "- **working**: the project's default training config (`models/training/default.yaml`): "
     << "eigen coordinates of the linearized plant, " << [&] {
          std::string s;
          for (int i = 0; i < 4; ++i) s += (i ? "x" : "") + std::to_string(o.working.axes[i].bins > 0 ? o.working.axes[i].bins : (int)o.working.axes[i].edges.size() + 1);
          return s;
        }() << " boxes, " << o.working.ankle_levels.size() << " torque levels, one table trained with a random "
        "trunk mass per episode in [" << g(o.working.mass_min) << ", " << g(o.working.mass_max) << "] kg and "
        "evaluated at each mass; " << o.working_seeds << " seed(s) x " << o.working.episodes << " episodes.\n";
  md << "- **lqr**: discrete LQR on the zero-order-hold linearization, designed once at the middle of the "
        "phase masses, torque saturated at +-10 N m.\n\n";

  md << "## Why the paper's setting cannot balance (computed from the model)\n\n";
  const std::vector<double> levels = o.paper.ankle_levels;
  for (double mass : o.masses) {
    const PaperAnalysis a = analysePaperSetting(atMass(o.model, mass), mass, dt, levels, bounds, o.eval_plant);
    md << "**Trunk mass " << g(mass) << " kg** (" << o.eval_plant << " plant, linearized at upright):\n\n";
    md << "- Unstable poles:";
    for (double p : a.unstable_poles) md << " " << fmt(p, 1);
    md << " 1/s. The fastest grows x" << fmt(a.growth_per_step, 2) << " per " << g(dt)
       << " s control step; its mode shape is theta2/theta1 = " << fmt(a.fast_mode_ratio, 2)
       << ": the knee folding.\n";
    md << "- At upright the ankle torque accelerates theta1 by " << fmt(a.accel_per_torque[0], 1)
       << " and theta2 by " << fmt(a.accel_per_torque[1], 1)
       << " rad/s^2 per N m: with a passive knee it acts on the 0.5 kg knee mass (1/(m1 l1^2) = 50), not on "
          "the trunk.\n";
    for (size_t i = 0; i < levels.size(); ++i)
      md << "- One " << g(dt) << " s step of " << g(levels[i]) << " N m from rest ends at " << stateText(a.one_step[i])
         << ".\n";
    md << "- After the first step of " << g(levels.back()) << " N m, the best second torque (" << g(a.two_step_best_level)
       << " N m) still leaves |theta2| = " << fmt(a.two_step_min_theta2, 3) << " rad at the end of the second step; "
          "the bound is " << g(bounds.theta2) << " rad.\n";
    md << "- Exhaustive search over every sequence of {";
    for (size_t i = 0; i < levels.size(); ++i) md << (i ? ", " : "") << g(levels[i]);
    md << "} N m (" << a.sequences << " sequences): the longest survives " << a.longest_from_upright
       << " steps from upright and at most " << a.longest_from_random << " steps from " << a.random_starts
       << " random starts |x| <= 0.05" << (a.depth_limited ? " (search depth limited)" : "")
       << " (the step that leaves the bounds counted).\n\n";
  }
  long worst = 0;
  std::string growth;
  for (double mass : o.masses) {
    const PaperAnalysis a = analysePaperSetting(atMass(o.model, mass), mass, dt, levels, bounds, "analytic", 12, 20);
    worst = std::max({worst, a.longest_from_upright, a.longest_from_random});
    growth += (growth.empty() ? "x" : " and x") + fmt(a.growth_per_step, 1) + " at " + g(mass) + " kg";
  }
  md << "So the smallest action the paper allows is already too large for one control period. With a "
        "passive knee the ankle torque folds the knee: one step of +-10 N m moves theta1 and theta2 by "
        "about 0.095 rad in opposite directions, with rates of about 8 rad/s, so theta2 ends next to its "
        "0.1046 rad bound and still moving away; no torque in the next period can stop it before it "
        "crosses (left alone the fold grows " << growth << " per step). Every episode "
        "therefore ends within " << worst << " steps whatever the learner does; the Q-table can only "
        "learn that every box fails, and its greedy policy balances 0 % of the episodes. The limit cycle "
        "the paper reports is not reproducible with the model it describes.\n\n";
  md << "What does balance the same plant: torque levels that include 0 and small values next to the "
        "large ones, and a state discretization that resolves the two unstable modes (the **working** "
        "rows: the eigen coordinates of the linearized plant). LQR, continuous in its torque, is the "
        "reference.\n\n";
  md << "## Phase portraits (paper Fig. 4 and 5)\n\n";
  for (double mass : o.masses)
    md << "- " << g(mass) << " kg, paper (0.5, 0.85) / working / LQR side by side: [theta1](fig_m" << g(mass)
       << "_theta1.svg), [theta2](fig_m" << g(mass) << "_theta2.svg)\n";
  md << "- Every row's best run: `phase/<row>_theta1.svg` and `phase/<row>_theta2.svg` (";
  for (size_t i = 0; i < fig_names.size(); ++i) md << (i ? ", " : "") << fig_names[i];
  md << ").\n- Policies: `policies/*.qtable` (run them with `biped simulate --controller FILE`).\n";
  io::writeFileAtomic(io::joinPath(o.out, "README.md"), md.str());
  return rows;
}

}  // namespace biped::learn
