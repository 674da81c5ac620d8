// Cost of one scenario run (dsp_to_ssp, 5 s at 50 Hz, LQR) on each plant, of the
// same run under the disturbances that cut control steps (pushes, fractional delay,
// lag), and of a 100-run batch on 1 and 2 threads.
#include <benchmark/benchmark.h>

#include "biped/control/lqr.h"
#include "biped/model/model_yaml.h"
#include "biped/scenario/runner.h"
#include "biped/scenario/scenario_spec.h"

namespace {

using namespace biped;

const BipedModel& model() {
  static const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  return m;
}

scenario::ScenarioSpec spec(std::vector<std::string> sets = {}) {
  return scenario::loadScenario(std::string(BIPED_SOURCE_DIR) + "/models/scenarios/dsp_to_ssp.yaml", sets);
}

void BM_ScenarioRun(benchmark::State& st, std::string plant, std::vector<std::string> sets) {
  const auto s = spec(sets);
  LqrController lqr = LqrController::design(model(), 6.25, 0.02);
  scenario::RunOptions opt;
  opt.plant_kind = plantKindFrom(plant);
  long survived = 0, runs = 0;
  for (auto _ : st) {
    auto r = scenario::runScenario(s, model(), model(), lqr, static_cast<uint64_t>(runs), false, opt);
    survived += r.metrics.survived;
    ++runs;
    benchmark::DoNotOptimize(r);
  }
  st.counters["survived"] = static_cast<double>(survived) / runs;
  st.counters["steps_per_s"] = benchmark::Counter(250.0 * runs, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_ScenarioRun, simbody, std::string("simbody"), std::vector<std::string>{})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScenarioRun, analytic, std::string("analytic"), std::vector<std::string>{})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScenarioRun, simbody_push_delay_lag, std::string("simbody"),
                  std::vector<std::string>{"pushes=[{time: 2.013, duration: 0.1, impulse: 0.3}]",
                                           "actuation={delay: 0.005, lag: 0.005}"})
    ->Unit(benchmark::kMillisecond);

void BM_ScenarioBatch100(benchmark::State& st) {
  const auto s = spec();
  const int threads = static_cast<int>(st.range(0));
  const LqrController lqr = LqrController::design(model(), 6.25, 0.02);
  for (auto _ : st) {
    auto r = scenario::runBatch(s, model(), model(), lqr, 100, 1, threads);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ScenarioBatch100)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
