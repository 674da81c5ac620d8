// Training throughput of several seeds on 1 and 2 threads (learn::trainSeeds): the
// ratio of the two items_per_second figures is the parallel speed-up.
#include <benchmark/benchmark.h>

#include "learn/trainer.h"
#include "model/model_yaml.h"

namespace {

using namespace biped;

void BM_TrainSeeds(benchmark::State& st) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  learn::TrainConfig cfg = learn::TrainConfig::defaults();
  cfg.episodes = 3000;
  cfg.check.every = 0;
  const std::vector<long> seeds = {1, 2, 3, 4};
  learn::MultiTrainOptions opt;
  opt.threads = static_cast<int>(st.range(0));
  long steps = 0;
  for (auto _ : st) {
    auto trainers = learn::trainSeeds(cfg, m, seeds, opt);
    for (auto& t : trainers) steps += t->envSteps();
  }
  st.SetItemsProcessed(steps);  // environment steps per second
  st.SetLabel(std::to_string(st.range(0)) + " thread(s), 4 seeds x 3000 episodes");
}
BENCHMARK(BM_TrainSeeds)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
