# The paper's three (alpha, gamma) pairs (§IV) on its own configuration (162 boxes,
# ±10 N m, 14000 episodes) at single-support trunk mass, 5 seeds each, evaluated with
# 200 episodes of 10 s on the Simbody plant.
#   build/biped sweep models/sweeps/paper_alpha_gamma.yaml --out out/sweep_paper
model: models/paper_biped.yaml
config: models/training/paper.yaml
configs:
  - {name: a0.4-g0.8,  set: {learning.alpha.start: 0.4, learning.alpha.end: 0.4, learning.gamma: 0.8}}
  - {name: a0.5-g0.85, set: {learning.alpha.start: 0.5, learning.alpha.end: 0.5, learning.gamma: 0.85}}
  - {name: a0.6-g0.9,  set: {learning.alpha.start: 0.6, learning.alpha.end: 0.6, learning.gamma: 0.9}}
seeds: 5
evaluate:
  episodes: 200
  seed: 1000
  plant: simbody
  duration: 10
  trunk_masses: [8.5]
threads: 2
