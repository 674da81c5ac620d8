# Walking: the stance leg alternates double and single support for six steps. Each
# step: 0.3 s weight acceptance (4 -> 8.5 kg), 0.5 s single support, 0.3 s hand-over
# (8.5 -> 4 kg), 0.2 s double support; 1.3 s per step.
name: walking_cycle
description: "six steps of alternating double/single support, 0.3 s transitions, 1.3 s per step"
duration: 8.5
initial: [0.03, -0.02, 0.0, 0.0]
phase:
  schedule: time
  start: double
  profile: minimum_jerk
  transitions:
    - {start: 0.5, duration: 0.3, to: single}
    - {start: 1.3, duration: 0.3, to: double}
    - {start: 1.8, duration: 0.3, to: single}
    - {start: 2.6, duration: 0.3, to: double}
    - {start: 3.1, duration: 0.3, to: single}
    - {start: 3.9, duration: 0.3, to: double}
    - {start: 4.4, duration: 0.3, to: single}
    - {start: 5.2, duration: 0.3, to: double}
    - {start: 5.7, duration: 0.3, to: single}
    - {start: 6.5, duration: 0.3, to: double}
    - {start: 7.0, duration: 0.3, to: single}
    - {start: 7.8, duration: 0.3, to: double}
randomize:
  initial: [0.02, 0.02, 0.1, 0.1]
