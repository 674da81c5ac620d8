# The double -> single support transition on a robot that differs from the model the
# controller was designed on (what an imperfect identification leaves): a 20 % heavier
# shank, the body mass sitting 10 % further from the knee, three times the ankle
# damping and five times the ankle spring. Only the plant changes; the controller and
# the trunk mass it is told keep the nominal model.
name: model_mismatch
description: "dsp -> ssp on a mismatched plant: shank mass x1.2, trunk com x1.1, ankle damping x3, ankle stiffness x5"
duration: 5.0
initial: [0.03, -0.02, 0.0, 0.0]
phase:
  schedule: time
  start: double
  transitions:
    - {start: 1.0, duration: 0.5, to: single}
mismatch:                # applied to the plant's model only: scale (x) or value (=)
  - {field: shank.mass, scale: 1.2}
  - {field: trunk.com, scale: 1.1}
  - {field: ankle.damping, scale: 3.0}
  - {field: ankle.stiffness, scale: 5.0}
randomize:
  initial: [0.02, 0.02, 0.1, 0.1]
