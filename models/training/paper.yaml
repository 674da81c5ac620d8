# The paper's configuration (§III): the 162 boxes of its Table 1, two
# actions +-10 N m, dt 0.02 s, 14000 episodes, reward -1 on failure and 0 otherwise.
# The paper's (alpha, gamma) pairs: (0.4, 0.8), (0.5, 0.85), (0.6, 0.9); it gives no
# exploration rate (epsilon 0.1 here) and no episode length (10 s here). It cannot
# balance (docs/paper.md, biped reproduce-paper): every episode ends within 2 steps.
#   biped train --model models/paper_biped.yaml --config models/training/paper.yaml --seed 1 --out runs/paper
plant: analytic
dt: 0
episodes: 14000
max_steps: 500
state:
  coordinates: angles
  theta1: {edges: [-0.21, -0.11, 0, 0.11, 0.21]}   # 6 boxes
  theta2: {edges: [-0.104, 0.104]}                 # 3
  omega1: {edges: [-2.09, 2.09]}                   # 3
  omega2: {edges: [-1.05, 1.05]}                   # 3
  mass: none                                       # one table for every trunk mass
  interpolation: none                              # one box per decision
actions:
  ankle: [-10, 10]
  knee: [0]
  readout: greedy          # the paper's levels, as they are
learning:
  alpha: {start: 0.5, end: 0.5, shape: constant, over: 1}
  epsilon: {start: 0.1, end: 0.1, shape: constant, over: 1}
  gamma: 0.85
  lambda: 0
  q_init: 0
  prior: none
  prior_gain: per_bin        # (no mass axis and no prior: no effect)
  planning: {every: 0}       # the paper's update on its own experience only
reward: {failure: -1, step: 0, angle_cost: 0, rate_cost: 0, torque_cost: 0}
failure: {theta1: 0.209, theta2: 0.1046}
initial: {theta1: 0.05, theta2: 0.05, omega1: 0.05, omega2: 0.05}
trunk_mass: {random: false}
adapt_to_model: false        # the paper's values as they stand
check: {every: 0, keep_best: false, amplitude_weight: 0, initial: false, randomized: 0}
randomize: {push: {probability: 0, impulse: [0, 0], window: [0.5, 4]}, delay: [0, 0], lag: [0, 0]}   # the nominal plant only
estimator: {kind: none, sigma_torque: 0.5, sigma_push: 0, gate: 0}                           # the table sees the plant's state
