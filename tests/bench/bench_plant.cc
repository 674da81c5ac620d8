// One control step (0.02 s, torque held) of each plant on the paper model, balanced
// by LQR near upright. Error against a tight reference is printed as a counter.
#include <benchmark/benchmark.h>

#include <cmath>

#include "biped/control/lqr.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/simbody_plant.h"

namespace {

using namespace biped;

BipedModel paper() { return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml"); }

// Max |θ| error over 10 s of LQR-balanced motion (a push-sized start) against Simbody
// at accuracy 1e-12.
double errorOver10s(Plant& p) {
  static const BipedModel m = paper();
  static LqrController lqr = LqrController::design(m, 6.25, 0.02);
  PlantOptions ref_opt;
  ref_opt.accuracy = 1e-12;
  SimbodyPlant ref(m, ref_opt);
  const State4 x0(0.1, -0.05, 0.5, -0.5);
  p.reset(0, x0);
  ref.reset(0, x0);
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    // Each plant in its own closed loop: the loop is stable, so differences measure
    // integration error rather than the open-loop instability.
    p.step(lqr.act({p.time(), p.state(), p.trunkMass()}), 0.02);
    ref.step(lqr.act({ref.time(), ref.state(), ref.trunkMass()}), 0.02);
    worst = std::max(worst, (p.state().head<2>() - ref.state().head<2>()).cwiseAbs().maxCoeff());
  }
  return worst;
}

void runSteps(benchmark::State& st, Plant& p) {
  const BipedModel m = paper();
  LqrController lqr = LqrController::design(m, 6.25, 0.02);
  p.reset(0, State4(0.05, -0.03, 0, 0));
  long k = 0;
  for (auto _ : st) {
    if (++k % 500 == 0) p.reset(0, State4(0.05, -0.03, 0, 0));
    const Torque2 tau = lqr.act({p.time(), p.state(), p.trunkMass()});
    p.step(tau, 0.02);
    benchmark::DoNotOptimize(p.state());
  }
  st.counters["err_rad_10s"] = errorOver10s(p);
  st.SetItemsProcessed(st.iterations());
}

void BM_AnalyticStep(benchmark::State& st) {
  PlantOptions o;
  o.substep = st.range(0) * 1e-4;
  AnalyticPlant p(paper(), o);
  runSteps(st, p);
  st.SetLabel("RK4 substep " + std::to_string(st.range(0) * 0.1) + " ms");
}
BENCHMARK(BM_AnalyticStep)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMicrosecond);

void BM_SimbodyStep(benchmark::State& st, std::string integrator, double accuracy, double fixed) {
  PlantOptions o;
  o.integrator = integrator;
  o.accuracy = accuracy;
  o.fixed_step = fixed;
  SimbodyPlant p(paper(), o);
  runSteps(st, p);
}
BENCHMARK_CAPTURE(BM_SimbodyStep, rkm_1e-6, std::string("rkm"), 1e-6, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, rkm_1e-5, std::string("rkm"), 1e-5, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, rkm_1e-4, std::string("rkm"), 1e-4, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimbodyStep, rkm_fixed_10ms, std::string("rkm"), 0.5, 0.01)->Unit(benchmark::kMicrosecond);

}  // namespace
