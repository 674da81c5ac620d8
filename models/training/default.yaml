# The project's default training config (docs/learn.md). `biped train` without --config
# uses exactly these values (a test keeps this file and the built-in defaults equal).
#   biped train --model models/paper_biped.yaml --seed 1 --out runs/default
#   biped train --model models/paper_biped.yaml --seed 1 --set learning.prior=lqr --out runs/from_lqr
plant: analytic              # train on the closed-form twin (about 50x cheaper than Simbody)
plant_options: {substep: 0.02}       # s, largest step of the twin (vern7: error-controlled, at least dt/substep substeps)
dt: 0                        # s; 0: the model's control_dt (0.02)
episodes: 50                 # each after one planning sweep (learning.planning)
max_steps: 500               # 10 s episodes; reaching the end is a truncation, not a failure
state:
  # Eigen coordinates: z = V^-1 x, the modes of the plant linearized at upright (at the
  # middle of the trunk-mass range, 6.25 kg; Coulomb friction left out, as LQR's design
  # model: its smoothed slope is no damping beyond 0.01 rad/s). mode1 is the knee
  # folding (pole ~36 1/s), mode2 the whole leg leaning (~5 1/s), mode3 and mode4 their
  # stable partners.
  # Fine near 0 on every mode: coarse stable-mode cells carry the failure value of the
  # outer nodes into upright's.
  coordinates: eigen
  mode1: {bins: 24, range: 0.1, ratio: 1.25}   # rad; geometric: fine near 0
  mode2: {bins: 24, range: 0.05, ratio: 1.25}
  mode3: {bins: 8, range: 0.06, ratio: 1.5}
  mode4: {bins: 8, range: 0.1, ratio: 1.5}
  mass: {bins: 3, min: 3.25, max: 9.25}        # kg, a trunk-mass axis (eigen coordinates per bin)
  interpolation: multilinear  # Q between the grid's nodes: smooth torque, small residual cycle
  previous_command: none
actions:
  # Fine levels near 0 set the residual cycle, the largest the region of attraction.
  ankle: [-10, -6, -4, -2.5, -1.5, -1, -0.75, -0.5, -0.35, -0.2, -0.1, -0.05, -0.025, 0, 0.025, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1, 1.5, 2.5, 4, 6, 10]
  knee: [0]                  # passive knee, as in the paper
  # The best level refined to the peak of the parabola through its value and its two
  # neighbours' (the values read between the levels); the sweeps back up that peak.
  readout: parabolic
learning:
  # The values are learned by the planning sweeps; the episodes' own updates are off
  # (on top of the sweeps they enlarge the residual cycle: docs/learn.md).
  alpha: {start: 0, end: 0, shape: constant, over: 1}
  epsilon: {start: 0.01, end: 0, shape: linear, over: 0.8}
  gamma: 0.99
  lambda: 0                  # one-step Q-learning, the paper's update
  q_init: 0
  prior: none                # learned from nothing; lqr: start from the discounted LQR of the reward's quadratic costs
  prior_gain: lag_margin     # with prior lqr: each mass bin's prior gain keeps the mid-mass design's linear lag margin at the bin's mass (its rate cost raised)
  # Planning sweeps on the twin: before every episode, for every row and action, a state
  # drawn in the row's cell, the action, then the table's own command for 9 more steps
  # (horizon 10) and the discounted value there; each row moves toward the mean of the
  # targets of the samples that read it (averaged: no value leaves the rewards' bounds).
  # actuation: each row's step and rollout under a lag and a delay drawn from randomize:
  # a plant without them rewards a stiffer feedback than the real loop tolerates.
  planning: {every: 1, sweeps: 1, alpha: {start: 0.5, end: 0.1, shape: linear, over: 1}, states: averaged, actuation: true, push: 0, horizon: 10}
reward: {failure: -1, step: 0, angle_cost: 0.01, rate_cost: 0.0001, torque_cost: 0.001, torque_rate_cost: 0}
failure: {theta1: 0.209, theta2: 0.1046}                       # rad, the paper's bounds
initial: {theta1: 0.05, theta2: 0.05, omega1: 0.05, omega2: 0.05}  # uniform in +-
trunk_mass: {random: true, min: 4, max: 8.5}                   # kg, new draw every episode
# The trunk-mass range, the mass axis and the check masses become the model's phase
# masses; the ankle levels scale with its torque limit (written for 10 N m) and the
# torque costs with its inverse square; each mode's range with how far the failure box
# reaches along it (written for 0.081 rad, the paper's), and the lag and delay ranges
# with its LQR's margins (written for the paper's), each left as written within 10 %.
adapt_to_model: true
check: {every: 20, episodes: 100, masses: [4, 8.5], keep_best: true, randomized: 100, amplitude_weight: 1, initial: true}
randomize:                   # the training plant only; the table's model stays --model
  push: {probability: 0.3, impulse: [0, 0.8], duration: 0.1, window: [0.5, 8]}   # N s, s: one random push in 30 % of episodes
  # s: about half the lag margin and a third of the delay margin of the paper's LQR
  # (10.6 and 8.7 ms at 6.25 kg); adapt_to_model scales both by the model's own.
  lag: [0, 0.005]
  delay: [0, 0.003]
estimator: {kind: kalman, sigma_theta: 0.002, sigma_omega: 0.05, sigma_torque: 2, sigma_push: 8, gate: 13.8}   # a Kalman filter in front of the table
progress_every: 20
checkpoint_every: 100
seed: 0                      # train --seed sets it
