# The default recipe with a nominal actuator in training: no lag or delay drawn in the
# sweeps and episodes, the smaller torque cost and 60 sweeps (docs/learn.md: the rows
# measured on it, and the ablation of what the lag, the delay and the torque cost buy).
#   biped train --model models/paper_biped.yaml --config models/training/nominal_actuator.yaml --seed 1 --out runs/nominal
episodes: 60
learning:
  planning: {actuation: false}
reward: {torque_cost: 0.0001}
randomize: {delay: [0, 0], lag: [0, 0]}
