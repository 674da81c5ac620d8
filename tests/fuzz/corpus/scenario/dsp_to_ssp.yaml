# Double support -> single support: the stance leg takes up the body weight, the
# carried trunk mass going 4 -> 8.5 kg over 0.5 s (smoothstep) from t = 1 s, then
# holds single support. The masses are the model's phase masses.
name: dsp_to_ssp
description: "double -> single support, trunk mass 4 -> 8.5 kg over 0.5 s at t = 1 s"
duration: 5.0              # s
initial: [0.03, -0.02, 0.0, 0.0]   # theta1, theta2 (rad), omega1, omega2 (rad/s)
phase:
  schedule: time
  start: double
  profile: smoothstep
  transitions:
    - {start: 1.0, duration: 0.5, to: single}
randomize:                 # --runs N: uniform around the values above
  initial: [0.02, 0.02, 0.1, 0.1]   # +- half-widths
  push_time: 0.0
