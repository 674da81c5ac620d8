// Training throughput of several seeds on 1 and 2 threads (learn::trainSeeds): the
// ratio of the two items_per_second figures is the parallel speed-up.
#include <benchmark/benchmark.h>

#include "biped/learn/train_seeds.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"

namespace {

using namespace biped;

void BM_TrainSeeds(benchmark::State& st) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  learn::TrainConfig cfg = learn::TrainConfig::defaults();
  cfg.planning = learn::PlanningSpec{};  // episodes only: their throughput
  // A real workload (late episodes run the full 10 s): with a few thousand short
  // episodes the fixed costs and the uneven seeds hide the scaling.
  cfg.episodes = 30000;
  const std::vector<long> seeds = {1, 2};
  learn::MultiTrainOptions opt;
  opt.threads = static_cast<int>(st.range(0));
  long steps = 0;
  for (auto _ : st) {
    auto trainers = learn::trainSeeds(cfg, m, seeds, opt);
    for (auto& t : trainers) steps += t->envSteps();
  }
  st.SetItemsProcessed(steps);  // environment steps per second
  st.SetLabel(std::to_string(st.range(0)) + " thread(s), 2 seeds x 30000 episodes");
}
BENCHMARK(BM_TrainSeeds)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
