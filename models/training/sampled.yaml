# The one-step sampled sweep on a 40 x 40 x 4 x 4 grid from the LQR prior (docs/learn.md,
# its ablation rows): the rest is the default config. Its values run away (upright worth
# about 10^5 where no return exceeds 0; biped train warns), so it is kept for comparison.
#   biped train --model models/paper_biped.yaml --config models/training/sampled.yaml --seed 1 --out runs/sampled
episodes: 400
state:
  mode1: {bins: 40, range: 0.1, ratio: 1.12}
  mode2: {bins: 40, range: 0.05, ratio: 1.12}
  mode3: {bins: 4, range: 0.06, ratio: 1}
  mode4: {bins: 4, range: 0.1, ratio: 1}
learning:
  prior: lqr
  planning: {states: sampled, horizon: 1, actuation: false}
# Measured with the nominal actuator in training and the smaller torque cost.
reward: {torque_cost: 0.0001}
randomize: {delay: [0, 0], lag: [0, 0]}
