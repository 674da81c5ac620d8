// Identification cost on the log: 30 s at 200 Hz from models/paper_biped.yaml
// with k = 2.5, c = 0.15, c_knee = 0.03, noise 0.002 rad (the default chirp
// excitation), fitting those three parameters. The equation-error target is ≤ 100 ms
// for the whole fit from the CSV text: parse, differentiate, fit, covariance (the
// residual tests after it, a state-only output-error run, are measured apart).
#include <benchmark/benchmark.h>

#include "biped/identify/identify.h"
#include "biped/identify/recorder.h"
#include "biped/io/csv.h"
#include "biped/model/model_yaml.h"

namespace {

using namespace biped;
using namespace biped::identify;

BipedModel prior() { return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml"); }

// The log as `biped record` writes it (CSV text), made once.
const std::string& logText() {
  static const std::string text = [] {
    const BipedModel truth = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml",
                                       {"ankle.stiffness=2.5", "ankle.damping=0.15", "knee.damping=0.03"});
    RecordOptions o;
    o.duration_s = 30;
    o.rate_hz = 200;
    o.noise = 0.002;
    o.seed = 1;
    o.lqr_mass = 6.25;
    const RecordResult r = record(truth, o);
    io::CsvWriter w(trajectoryColumns());
    for (const auto& s : r.measured.samples)
      w.addRow({s.t, s.x[0], s.x[1], s.x[2], s.x[3], s.tau[0], s.tau[1], s.trunk_mass});
    return w.str();
  }();
  return text;
}

void fit(benchmark::State& st, FitMethod method, bool validate = true) {
  const BipedModel m = prior();
  IdentifyOptions o;
  o.fit = {Target::kAnkleStiffness, Target::kAnkleDamping, Target::kKneeDamping};
  o.method = method;
  o.validate_model = validate;
  const std::string& text = logText();
  IdentifyResult last;
  for (auto _ : st) {
    std::vector<PreparedLog> logs = {prepareLog(parseMotionLog(text, "bench.csv"), m, o.differentiator)};
    last = biped::identify::identify(m, logs, o);
    benchmark::DoNotOptimize(last.estimates.data());
  }
  const auto& e = last.estimates;
  st.counters["ankle_k"] = e[0].value;
  st.counters["ankle_c"] = e[1].value;
  st.counters["knee_c"] = e[2].value;
  st.counters["rows"] = 6001;
}

void BM_EquationErrorFit30s200Hz(benchmark::State& st) { fit(st, FitMethod::kEquation, false); }
BENCHMARK(BM_EquationErrorFit30s200Hz)->Unit(benchmark::kMillisecond);

// The same with the residual tests after it (segment states fitted for the fixed model).
void BM_EquationErrorFitAndValidation30s200Hz(benchmark::State& st) { fit(st, FitMethod::kEquation, true); }
BENCHMARK(BM_EquationErrorFitAndValidation30s200Hz)->Unit(benchmark::kMillisecond)->Iterations(3);

// Multiple shooting (0.1 s segments, continuity, one re-weighting), started at the
// prior, and the residual tests: the default --method both adds the equation-error fit
// above in front and a second output-error start from it.
void BM_OutputErrorFit30s200Hz(benchmark::State& st) { fit(st, FitMethod::kOutput); }
BENCHMARK(BM_OutputErrorFit30s200Hz)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_BothMethods30s200Hz(benchmark::State& st) { fit(st, FitMethod::kBoth); }
BENCHMARK(BM_BothMethods30s200Hz)->Unit(benchmark::kMillisecond)->Iterations(3);

// The differentiator alone (local quartic over ±50 ms at every row, outlier passes).
void BM_DifferentiateLog30s200Hz(benchmark::State& st) {
  const BipedModel m = prior();
  const MotionLog log = parseMotionLog(logText(), "bench.csv");
  for (auto _ : st) {
    PreparedLog p = prepareLog(log, m, {});
    benchmark::DoNotOptimize(p.smooth.alpha[0].data());
  }
}
BENCHMARK(BM_DifferentiateLog30s200Hz)->Unit(benchmark::kMillisecond);

}  // namespace
