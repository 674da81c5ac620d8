#include "biped/learn/reproduce.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "biped/control/lqr.h"
#include "biped/io/csv.h"
#include "biped/io/format.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/paper_analysis.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/train_seeds.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"

namespace biped::learn {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(double v, int digits = 3) { return io::formatFixed(v, digits); }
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
  std::unique_ptr<Controller> ctl =
      r.tables.empty() ? r.lqr->clone() : std::make_unique<QPolicyController>(r.tables[s]);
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

// One reproduction in progress: its options, control period, output and rows so far.
struct Reproduction {
  const ReproduceOptions& o;
  double dt;
  PaperReproduction& out;
  std::vector<std::unique_ptr<RowRuns>> runs;
  void log(const std::string& s) const {
    if (o.log) o.log(s);
  }
  std::vector<long> seedsOf(int n) const {
    std::vector<long> s;
    for (int i = 0; i < n; ++i) s.push_back(o.first_seed + i);
    return s;
  }
};

void evaluateTables(RowRuns& r) {
  for (const auto& t : r.tables)
    r.evals.push_back(evaluateController(
        r.model, QPolicyController(t), r.spec));
  summarize(r);
}

// 1. The paper's configuration: one training per (alpha, gamma, mass, seed).
void paperRows(Reproduction& x) {
  const ReproduceOptions& o = x.o;
  for (const auto& [alpha, gamma] : o.alpha_gamma) {
    for (double mass : o.masses) {
      auto r = std::make_unique<RowRuns>();
      r->row.config = "paper";
      r->row.alpha = alpha;
      r->row.gamma = gamma;
      r->row.trunk_mass = mass;
      r->model = atMass(o.model, mass);
      r->spec = evalSpec(o, x.dt, mass);
      TrainConfig c = o.paper;
      c.alpha = {alpha, alpha, ScheduleShape::kConstant, 1.0};
      c.gamma = gamma;
      c.random_mass = false;
      const auto t0 = Clock::now();
      MultiTrainOptions mt;
      mt.threads = o.threads;
      auto trainers = trainSeeds(c, r->model, x.seedsOf(o.paper_seeds), mt);
      r->row.train_wall_s = since(t0);
      for (auto& t : trainers) {
        r->row.longest_episode_steps = std::max(r->row.longest_episode_steps, t->longestEpisode());
        r->row.train_env_steps += t->envSteps();
        Policy p = t->policy();
        r->tables.push_back(std::make_shared<const QTable>(p.table));
        x.out.policies.push_back({slug(r->row) + "_seed" + std::to_string(t->config().seed), std::move(p)});
      }
      evaluateTables(*r);
      x.log("paper alpha " + g(alpha) + " gamma " + g(gamma) + " mass " + g(mass) + " kg: " +
            std::to_string(o.paper_seeds) + " seeds x " + std::to_string(c.episodes) +
            " episodes, longest training episode " + std::to_string(r->row.longest_episode_steps) +
            " steps, success " + fmt(r->row.success_rate, 3));
      x.runs.push_back(std::move(r));
    }
  }
}

// 2. The working configuration: trained once per seed (random trunk mass), evaluated
//    at every mass.
void workingRows(Reproduction& x) {
  const ReproduceOptions& o = x.o;
  const auto t0 = Clock::now();
  MultiTrainOptions mt;
  mt.threads = o.threads;
  x.log("working config: training " + std::to_string(o.working_seeds) + " seed(s) x " +
        std::to_string(o.working.episodes) + " episodes on the " + plantKindName(o.working.plant) + " plant ...");
  auto trainers = trainSeeds(o.working, o.model, x.seedsOf(o.working_seeds), mt);
  const double wall = since(t0);
  long steps = 0, longest = 0;
  std::vector<std::shared_ptr<const QTable>> tables;
  for (auto& t : trainers) {
    steps += t->envSteps();
    longest = std::max(longest, t->longestEpisode());
    Policy p = t->policy();
    tables.push_back(std::make_shared<const QTable>(p.table));
    x.out.policies.push_back({"working_seed" + std::to_string(t->config().seed), std::move(p)});
  }
  x.log("working config: trained in " + fmt(wall, 1) + " s (" + std::to_string(steps) + " environment steps)");
  for (double mass : o.masses) {
    auto r = std::make_unique<RowRuns>();
    r->row.config = "working";
    r->row.trunk_mass = mass;
    r->row.longest_episode_steps = longest;
    r->row.train_env_steps = steps;
    r->row.train_wall_s = wall;
    r->model = atMass(o.model, mass);
    r->spec = evalSpec(o, x.dt, mass);
    r->tables = tables;
    evaluateTables(*r);
    x.log("working config at " + g(mass) + " kg: success " + fmt(r->row.success_rate, 3));
    x.runs.push_back(std::move(r));
  }
}

// 3. LQR, designed once at the middle of the phase masses.
void lqrRows(Reproduction& x) {
  const ReproduceOptions& o = x.o;
  for (double mass : o.masses) {
    auto r = std::make_unique<RowRuns>();
    r->row.config = "lqr";
    r->row.trunk_mass = mass;
    r->model = atMass(o.model, mass);
    r->spec = evalSpec(o, x.dt, mass);
    const double design = 0.5 * (o.model.phase.trunk_mass_double_support + o.model.phase.trunk_mass_single_support);
    auto lqr = std::make_unique<LqrController>(LqrController::design(o.model, design, x.dt));
    r->evals.push_back(evaluateController(r->model, *lqr, r->spec));
    r->lqr = std::move(lqr);
    summarize(*r);
    r->row.longest_episode_steps = r->row.longest_eval_steps;
    x.log("lqr at " + g(mass) + " kg: success " + fmt(r->row.success_rate, 3));
    x.runs.push_back(std::move(r));
  }
}

// Phase portraits: every row's best run, and the paper's Fig. 4/5 side by side.
void portraits(Reproduction& x) {
  PaperReproduction& out = x.out;
  const auto& runs = x.runs;
  for (const auto& r : runs) out.best_runs.push_back({slug(r->row), label(r->row), bestRun(*r)});
  for (double mass : x.o.masses) {
    PaperReproduction::SideBySide side;
    side.trunk_mass = mass;
    for (size_t i = 0; i < runs.size(); ++i) {
      const auto& r = runs[i];
      if (r->row.trunk_mass != mass) continue;
      const bool show = r->row.config != "paper" ||
                        (std::fabs(r->row.alpha - 0.5) < 1e-9 && std::fabs(r->row.gamma - 0.85) < 1e-9);
      if (show) side.runs.push_back(out.best_runs[i]);
    }
    out.side_by_side.push_back(std::move(side));
  }
}

}  // namespace

PaperReproduction reproducePaper(const ReproduceOptions& o) {
  PaperReproduction out;
  const double dt = o.paper.dt > 0 ? o.paper.dt : o.model.control_dt;
  out.dt = dt;
  const auto t_all = Clock::now();
  Reproduction x{o, dt, out, {}};
  paperRows(x);
  workingRows(x);
  lqrRows(x);
  for (const auto& r : x.runs) out.rows.push_back(r->row);
  portraits(x);

  // The physics of the failure, computed from the model: on the evaluation plant,
  // and a quick search on the twin for the summary sentence.
  const FailureBounds bounds = o.paper.failure;
  const std::vector<double> levels = o.paper.ankle_levels;
  for (double mass : o.masses) {
    out.analyses.push_back(analysePaperSetting(atMass(o.model, mass), mass, dt, levels, bounds, o.eval_plant));
    out.quick_analyses.push_back(
        analysePaperSetting(atMass(o.model, mass), mass, dt, levels, bounds, PlantKind::kAnalytic, 12, 20));
  }
  out.wall_s = since(t_all);
  return out;
}

}  // namespace biped::learn
