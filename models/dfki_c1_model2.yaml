# DFKI double pendulum C.1 with THEIR identified model_2.0 parameters
# (c1_model_2.0_parameters.yml: inertia and friction fitted), converted as in
# models/dfki_c1.yaml, for comparing their fit with ours by the same code.
# Their model_2.0 has m2 = 0.33693688400430855 kg at r2 = 0.4684380078598044 m with
# I2 = 0.0510352807011669 kg m^2 about the joint: I2 - m2 r2^2 < 0, which no rigid body
# has (and this schema refuses). Only these combinations enter the equations of motion
# (with l1 = r1 = 0.2 m fixed): m2 r2 (coupling and link-2 gravity), I2 - gr Ir (link-2
# inertia about the knee), m1 r1 + m2 l1 (link-1 gravity) and I1 + m2 l1^2 (link-1
# inertia about the ankle). So the trunk is written with com = 0.3 m (the link's end)
# and the mass, shank mass and inertias that keep all four exactly; the torques this
# model predicts are those of their model_2.0 (checked in tests/identify).
gravity: 9.81
control_dt: 0.002
shank:
  length: 0.2
  mass: 0.5694670328382526   # kg: m1 r1 + m2 l1 kept (their m1 = 0.7586436245588385)
  com: 0.2
  inertia: 0.011765881373649006   # kg m^2, I1 - m1 r1^2 with their I1 = 0.042111626356002546
trunk:
  length: 0.3
  mass: 0.5261134757248943   # kg: m2 r2 / 0.3
  com: 0.3                   # m
  inertia: 0.0033078356481572382  # kg m^2: I2 - gr Ir - (m2 r2) 0.3
ankle:
  stiffness: 0.0
  damping: 0.003690870343196907       # N m s/rad, b1
  coulomb: 0.27437397725474594        # N m, cf1 pi/2 (cf1 = 0.17467189894350432)
  coulomb_velocity: 0.015707963267948967
  armature: 0.0027034977040124313
  torque_limit: 10.0
knee:
  stiffness: 0.0
  damping: 0.0006450852127932183      # N m s/rad, b2
  coulomb: 0.17278756066126166        # N m, cf2 pi/2 (cf2 = 0.10999997753612206)
  coulomb_velocity: 0.015707963267948967
  armature: 0.002640625664384235
  torque_limit: 10.0
