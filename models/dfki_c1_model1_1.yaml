# DFKI double pendulum C.1 with THEIR model_1.1 parameters (c1_model_1.1_parameters.yml:
# model_1.0's links with no friction and no motor rotors), converted as in
# models/dfki_c1.yaml, for comparing their fits with ours by the same code.
gravity: 9.81
control_dt: 0.002
shank:
  length: 0.2
  mass: 0.5234602302310271
  com: 0.2
  inertia: 0.010948790382272026   # kg m^2, I1 - m1 r1^2
trunk:
  length: 0.3
  mass: 0.6255677234174437
  com: 0.25569305436052964
  inertia: 0.009970894693799519   # kg m^2, I2 - m2 r2^2 (Ir = 0)
ankle:
  stiffness: 0.0
  damping: 0.0
  coulomb: 0.0
  coulomb_velocity: 0.015707963267948967
  armature: 0.0
  torque_limit: 10.0
knee:
  stiffness: 0.0
  damping: 0.0
  coulomb: 0.0
  coulomb_velocity: 0.015707963267948967
  armature: 0.0
  torque_limit: 10.0
