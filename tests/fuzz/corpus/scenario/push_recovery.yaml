# Push recovery in single support (8.5 kg carried): two shoves on the body, forward
# and back, then a 40 ms ankle torque disturbance (e.g. a bump of the foot).
name: push_recovery
description: "single support; body pushes of +0.4 and -0.4 N s, then a 1 N m ankle torque pulse"
duration: 6.0
initial: [0.0, 0.0, 0.0, 0.0]
phase:
  schedule: constant     # the model's single-support mass
pushes:
  - {time: 1.0, duration: 0.1, impulse: 0.4}      # N s at the trunk's centre of mass, +x
  - {time: 2.5, duration: 0.1, impulse: -0.4}
  - {time: 4.0, duration: 0.04, torque: [1.0, 0.0]}   # N m added to the motor command
randomize:
  initial: [0.02, 0.02, 0.1, 0.1]
  push_time: 0.3         # +- s on every push
