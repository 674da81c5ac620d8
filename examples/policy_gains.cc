// Is a Q-table a smooth feedback near upright? Reads a policy file's command around
// the upright state at one trunk mass, prints the finite-difference gains over three
// step sizes and the lag margin of the linear loop each gain closes on the model
// linearized there. A table that reads as one linear law gives the same gains at every
// step; a table whose values near upright are scattered does not. Beside them, LQR's
// gain (the benchmark's design, at the middle of the model's phase masses) and its margin.
//   policy_gains POLICY MODEL MASS_KG
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/learn/q_table.h"
#include "biped/learn/train_config.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/linearize.h"

using namespace biped;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: policy_gains POLICY MODEL MASS_KG\n");
    return 2;
  }
  const learn::Policy policy = learn::readPolicy(argv[1]);
  const BipedModel model = loadModel(argv[2]);
  const double mass = std::atof(argv[3]);
  // The command as the policy runs it (its training config's readout).
  const learn::TrainConfig config =
      learn::parseTrainConfig(policy.info.config_yaml, argv[1], {}, learn::TrainConfig{});
  auto command = [&](const State4& x) {
    learn::Features f;
    policy.table.grid().features(x, mass, 0.0, f);
    return policy.table.command(f, config.parabolic_readout)[0];
  };
  const LinearModel lin = designLinearization(model, mass);
  Eigen::Matrix<double, 2, 4> first = Eigen::Matrix<double, 2, 4>::Zero();
  double spread = 0.0;  // largest relative change of a gain between step sizes
  for (double h : {0.002, 0.005, 0.01}) {  // rad; 5 h in rad/s
    Eigen::Matrix<double, 2, 4> K = Eigen::Matrix<double, 2, 4>::Zero();
    for (int i = 0; i < 4; ++i) {
      State4 x = State4::Zero();
      x[i] = i < 2 ? h : 5.0 * h;
      const double up = command(x);
      x[i] = -x[i];
      K(0, i) = -(up - command(x)) / (2.0 * std::fabs(x[i]));  // tau = -K x
    }
    if (h == 0.002) first = K;
    for (int i = 0; i < 4; ++i)
      spread = std::max(spread, std::fabs(K(0, i) - first(0, i)) / std::max(1e-9, std::fabs(first(0, i))));
    std::printf("step %.3f rad: K = [%8.2f %8.2f %8.2f %8.2f], lag margin %.1f ms\n", h, K(0, 0), K(0, 1),
                K(0, 2), K(0, 3), 1e3 * lagMargin(lin, K, policy.info.dt));
  }
  const double lqr_mass =
      0.5 * (model.phase.trunk_mass_double_support + model.phase.trunk_mass_single_support);
  const Eigen::Matrix<double, 2, 4> K_lqr = LqrController::design(model, lqr_mass, policy.info.dt).gain();
  std::printf("LQR:             K = [%8.2f %8.2f %8.2f %8.2f], lag margin %.1f ms\n", K_lqr(0, 0),
              K_lqr(0, 1), K_lqr(0, 2), K_lqr(0, 3), 1e3 * lagMargin(lin, K_lqr, policy.info.dt));
  std::printf("one linear law: %s (gains within %.0f %% of each other)\n", spread < 0.05 ? "yes" : "no",
              100.0 * spread);
  return 0;
}
