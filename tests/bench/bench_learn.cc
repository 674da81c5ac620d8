// The learner's inner costs: one Q-learning update (two cell lookups in eigen
// coordinates, a max over the actions, the update), and training episodes on the
// closed-form twin (the environment step dominates). Counters: environment steps per
// episode and microseconds per environment step.
#include <benchmark/benchmark.h>

#include <chrono>

#include "biped/learn/rng.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"

namespace {

using namespace biped;

BipedModel paper() { return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml"); }

void BM_QLearningUpdate(benchmark::State& st) {
  learn::TrainConfig cfg = learn::TrainConfig::defaults();
  cfg.episodes = 1;
  cfg.planning = learn::PlanningSpec{};  // the table's layout only
  learn::Trainer t(cfg, paper());
  learn::QTable q = t.table();  // the default grid and actions
  std::vector<State4> xs(1024);
  learn::Rng rng(5);
  for (auto& x : xs)
    for (int k = 0; k < 4; ++k) x[k] = rng.uniform(-0.05, 0.05);
  const size_t na = q.actionCount();
  size_t i = 0;
  for (auto _ : st) {
    const State4& x = xs[i & 1023];
    const State4& y = xs[(i + 1) & 1023];
    const size_t s = q.grid().cell(x, 6.0), s2 = q.grid().cell(y, 6.0);
    const size_t a = i % na;
    float& v = q.row(s)[a];
    v += 0.1f * (-0.001f + 0.95f * q.maxValue(s2) - v);
    benchmark::DoNotOptimize(v);
    ++i;
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(q.grid().shape() + " cells x " + std::to_string(na) + " actions");
}
BENCHMARK(BM_QLearningUpdate);

// One training episode, after `warm` episodes so the table (and the episode length) is
// past its first failures. arg 0: the paper's config (episodes end within 2 steps);
// arg 1: the default config.
void BM_TrainingEpisode(benchmark::State& st) {
  const bool paper_cfg = st.range(0) == 0;
  learn::TrainConfig cfg = paper_cfg ? learn::TrainConfig::paper() : learn::TrainConfig::defaults();
  cfg.episodes = 1000000;
  cfg.planning = learn::PlanningSpec{};  // the episode's own cost (planning sweeps: BM_PlanningSweep)
  cfg.check.every = 0;
  cfg.check.keep_best = false;
  cfg.progress_every = 1000000;
  learn::Trainer t(cfg, paper());
  t.run(paper_cfg ? 1000 : 30000);
  const long steps0 = t.envSteps();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) benchmark::DoNotOptimize(t.step());
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long steps = t.envSteps() - steps0;
  st.counters["steps_per_episode"] = static_cast<double>(steps) / st.iterations();
  st.counters["us_per_env_step"] = steps > 0 ? 1e6 * sec / steps : 0.0;
  st.SetLabel(paper_cfg ? "paper config" : "default config after 30000 episodes");
}
BENCHMARK(BM_TrainingEpisode)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The whole default training run (`biped train --model models/paper_biped.yaml --seed 1`
// with the default config, planning sweeps and greedy checks included, no files): the
// "training the default config <= 10 minutes wall on this 2-core machine" row. One
// iteration (minutes).
//   build/biped_bench --benchmark_filter=BM_TrainDefaultConfig
void BM_TrainDefaultConfig(benchmark::State& st) {
  learn::TrainConfig cfg = learn::TrainConfig::defaults();
  cfg.seed = 1;
  const BipedModel model = paper();
  long env_steps = 0;
  for (auto _ : st) {
    learn::Trainer t(cfg, model);
    t.run(cfg.episodes);
    env_steps = t.envSteps();
    benchmark::DoNotOptimize(t.table());
  }
  st.counters["episodes"] = static_cast<double>(cfg.episodes);
  st.counters["env_steps"] = static_cast<double>(env_steps);
  st.SetLabel("default config, seed 1");
}
BENCHMARK(BM_TrainDefaultConfig)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// One planning sweep of the default config's table (every row of the 24x24x8x8 x3 table,
// each of the 27 actions), from no prior: 0 the one-step sampled update, 1 the same with
// the quadratic read (up to 81 rows per state instead of 16), 2 the one-step averaged
// update, 3 averaged over 10 steps per backup, 4 the default (3 with a lag and a delay
// drawn for every row: each step cut where the delayed command switches).
void BM_PlanningSweep(benchmark::State& st) {
  learn::TrainConfig cfg = learn::TrainConfig::defaults();
  cfg.seed = 1;
  cfg.prior = learn::Prior::kNone;
  cfg.check.every = 0;
  cfg.check.keep_best = false;
  cfg.episodes = 1000000;
  cfg.planning.every = 1;
  cfg.max_steps = 1;  // the episodes between the sweeps as short as they go
  const long variant = st.range(0);
  cfg.planning.states = variant >= 2 ? learn::PlanningStates::kAveraged : learn::PlanningStates::kSampled;
  cfg.planning.horizon = variant >= 3 ? 10 : 1;
  if (variant == 1) cfg.interpolation = learn::Interpolation::kQuadratic;
  cfg.planning.actuation = variant == 4;
  learn::Trainer t(cfg, paper());
  for (auto _ : st) benchmark::DoNotOptimize(t.step());
  const double updates = static_cast<double>(t.table().cells() * t.table().actionCount());
  st.counters["updates_per_s"] = benchmark::Counter(updates * st.iterations(), benchmark::Counter::kIsRate);
  const char* kind[] = {", sampled", ", sampled, quadratic read", ", averaged", ", averaged, 10 steps",
                        ", averaged, 10 steps, lag and delay (the default)"};
  st.SetLabel(t.table().grid().shape() + " x " + std::to_string(t.table().actionCount()) + " actions" + kind[variant]);
}
BENCHMARK(BM_PlanningSweep)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

}  // namespace
