# The double -> single support transition measured through noisy sensors: encoder-like
# angle noise and differentiated-velocity noise, one fresh draw per control step.
name: noisy_sensors
description: "dsp -> ssp with sensor noise sigma 0.002 rad on angles, 0.05 rad/s on rates"
duration: 5.0
initial: [0.03, -0.02, 0.0, 0.0]
phase:
  schedule: time
  start: double
  transitions:
    - {start: 1.0, duration: 0.5, to: single}
sensor_noise:            # sigma of Gaussian noise on what the controller measures
  theta1: 0.002          # rad
  theta2: 0.002
  omega1: 0.05           # rad/s
  omega2: 0.05
randomize:
  initial: [0.02, 0.02, 0.1, 0.1]
