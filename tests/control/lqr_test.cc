#include "biped/control/lqr.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "biped/control/trajectory.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/plant.h"

namespace biped {
namespace {

BipedModel paperModel(std::vector<std::string> sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

bool balanced(const Trajectory& t) {
  for (auto& s : t.samples)
    if (std::fabs(s.x[0]) > 0.209 || std::fabs(s.x[1]) > 0.1046) return false;
  return true;
}

TEST(Lqr, ClosedLoopIsStableOnTheLinearModel) {
  BipedModel m = paperModel();
  auto p = makePlant(PlantKind::kAnalytic, m);
  p->reset(0, State4::Zero());
  const DiscreteModel d = discretizeZoh(linearize(*p), 0.02);
  const bool act[2] = {true, false};
  const auto K = solveDlqr(d, LqrWeights{}, act);
  EXPECT_EQ(K.row(1).norm(), 0.0);  // passive knee gets no gain
  const Eigen::Matrix4d Acl = d.Ad - d.Bd * K;
  Eigen::EigenSolver<Eigen::Matrix4d> es(Acl);
  for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(es.eigenvalues()[i]), 1.0);
}

TEST(Lqr, BalancesFromRandomStartsAt4And8p5kg) {
  const BipedModel base = paperModel();
  LqrController lqr = LqrController::design(base, 6.25, 0.02);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (double mass : {4.0, 8.5}) {
    for (PlantKind kind : {PlantKind::kAnalytic, PlantKind::kSimbody}) {
      auto p = makePlant(kind, paperModel({"trunk.mass=" + std::to_string(mass)}));
      const int runs = kind == PlantKind::kAnalytic ? 50 : 8;
      int ok = 0;
      for (int r = 0; r < runs; ++r) {
        const State4 x0(u(rng), u(rng), u(rng), u(rng));
        ok += balanced(rollout(*p, lqr, x0, 10.0, 0.02));
      }
      EXPECT_EQ(ok, runs) << plantKindName(kind) << " at " << mass << " kg";
    }
  }
}

TEST(Lqr, SingleDesignSurvivesTheWholeRamp) {
  BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped_ramp.yaml");
  LqrController lqr = LqrController::design(m, 6.25, 0.02);
  auto p = makePlant(PlantKind::kSimbody, m);
  Trajectory t = rollout(*p, lqr, State4(0.03, -0.02, 0, 0), 8.0, 0.02);
  EXPECT_TRUE(balanced(t));
  EXPECT_DOUBLE_EQ(t.samples[100].trunk_mass, 8.5);
  EXPECT_DOUBLE_EQ(t.samples.back().trunk_mass, 4.0);
  // Residual motion at the end is tiny: it settles, no limit cycle.
  EXPECT_LT(std::fabs(t.samples.back().x[0]), 1e-3);
}

}  // namespace
}  // namespace biped
