// Bookkeeping of evaluation episodes: every row's trunk mass comes from the schedule
// (the last row too), and an episode that the simulation cannot continue ends without
// a non-finite row.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/control/lqr.h"
#include "biped/core/error.h"
#include "biped/learn/evaluator.h"
#include "biped/model/model_yaml.h"

namespace biped::learn {
namespace {

BipedModel rampModel() {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml",
                   {"phase.schedule=time", "phase.transitions=[{start: 0.2, duration: 0.5, to: single}]"});
}

TEST(EvaluationEpisode, EveryRowCarriesTheScheduleMassTheLastIncluded) {
  const BipedModel m = rampModel();
  EvalSpec s;
  s.episodes = 1;
  s.duration = 0.5;  // ends inside the ramp
  s.plant = PlantKind::kAnalytic;
  LqrController lqr = LqrController::design(m, 6.25, 0.02);
  const Trajectory t = evaluationEpisode(m, lqr, s, 0);
  const MassSchedule sched = MassSchedule::fromModel(m);
  ASSERT_EQ(t.samples.size(), 26u);
  for (const auto& row : t.samples)
    EXPECT_DOUBLE_EQ(row.trunk_mass, sched.massAt(row.t, row.x[0], row.x[1])) << row.t;
}

// NaN torque from the third step on.
class Broken final : public Controller {
 public:
  Torque2 act(const Observation&) override { return Torque2(k_++ < 2 ? 0.0 : NAN, 0.0); }
  void reset() override { k_ = 0; }
  std::string name() const override { return "broken"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Broken>(); }

 private:
  int k_ = 0;
};

TEST(EvaluationEpisode, ASimulationFailureLeavesNoNonFiniteRow) {
  const BipedModel m = rampModel();
  EvalSpec s;
  s.episodes = 1;
  s.duration = 1.0;
  s.plant = PlantKind::kAnalytic;
  Broken ctl;
  const Trajectory t = evaluationEpisode(m, ctl, s, 0);
  ASSERT_EQ(t.samples.size(), 3u);
  for (const auto& row : t.samples) EXPECT_TRUE(row.x.allFinite());
  const EvalResult r = evaluateController(m, ctl, s);
  EXPECT_EQ(r.successes, 0);
  EXPECT_EQ(r.outcomes[0].steps, 3);
}

TEST(EvalSpec, ValidateNamesTheFieldAtFault) {
  EvalSpec s;
  EXPECT_NO_THROW(s.validate());
  auto error = [](EvalSpec x) {
    try {
      x.validate();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  s.episodes = 0;
  EXPECT_NE(error(s).find("episodes"), std::string::npos);
  s = {};
  s.duration = 0.01;  // less than one 0.02 s step
  EXPECT_NE(error(s).find("duration"), std::string::npos);
  s = {};
  s.initial[2] = -0.1;
  EXPECT_NE(error(s).find("initial"), std::string::npos);
  s = {};
  s.plant_options.substep = 0;
  EXPECT_NE(error(s).find("substep"), std::string::npos);
}

}  // namespace
}  // namespace biped::learn
