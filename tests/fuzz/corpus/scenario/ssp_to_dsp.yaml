# Single support -> double support: the other foot lands and takes over part of the
# body weight; the carried trunk mass goes 8.5 -> 4 kg over 0.5 s from t = 1 s.
name: ssp_to_dsp
description: "single -> double support, trunk mass 8.5 -> 4 kg over 0.5 s at t = 1 s"
duration: 5.0
initial: [0.03, -0.02, 0.0, 0.0]
phase:
  schedule: time
  start: single
  profile: smoothstep
  transitions:
    - {start: 1.0, duration: 0.5, to: double}
randomize:
  initial: [0.02, 0.02, 0.1, 0.1]
