// Training throughput on the twin, in environment steps per second on one core: the
// default training config (eigen grid, 11 actions, random trunk mass) for 30000
// episodes on one thread, greedy checks off (they evaluate, they do not train), with
// the twin of before vern7 (RK4 at 2 ms) and with vern7 (one substep per 20 ms step
// where its tolerance allows). The twin's accuracy at each setting is BM_AnalyticStep's
// err_rad_10s (bench_plant.cc).
#include <benchmark/benchmark.h>

#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"

namespace {

using namespace biped;

void BM_TrainThroughput(benchmark::State& st, std::string integrator, double substep) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  learn::TrainConfig cfg = learn::TrainConfig::defaults();
  cfg.planning = learn::PlanningSpec{};  // episodes only: their throughput
  cfg.seed = 1;
  cfg.episodes = 30000;
  cfg.check.every = 0;
  cfg.check.keep_best = false;
  cfg.plant_options.integrator = integrator;
  cfg.plant_options.substep = substep;
  long steps = 0;
  for (auto _ : st) {
    learn::Trainer t(cfg, m);
    t.run(cfg.episodes);
    steps = t.envSteps();
  }
  st.counters["env_steps"] = static_cast<double>(steps);
  st.counters["env_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_TrainThroughput, rk4_2ms_today, std::string("rkm"), 0.002)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_TrainThroughput, vern7_1e-5, std::string("vern7"), 0.02)
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
