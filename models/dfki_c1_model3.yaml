# DFKI double pendulum C.1 with THEIR model_3.0 parameters (c1_model_3.0_parameters.yml),
# converted as in models/dfki_c1.yaml, for comparing their fits with ours by the same code.
# Their model_3.0 has I2 = 0.01 kg m^2 about the knee with m2 = 0.22041458616752638 kg at
# r2 = 0.3267491550003389 m: I2 - gr Ir - m2 r2^2 < 0, which no rigid body has (and this
# schema refuses). Only m2 r2, I2 - gr Ir, m1 r1 + m2 l1 and I1 + m2 l1^2 enter the
# equations of motion (l1 = r1 = 0.2 m), so the trunk is written with com = 0.1 m and
# the masses and inertias that keep all four exactly (tests/identify/dfki_test.cc).
gravity: 9.81
control_dt: 0.002
shank:
  length: 0.2
  mass: 0.3748072673155581   # kg: m1 r1 + m2 l1 kept (their m1 = 0.874595478947918)
  com: 0.2
  inertia: 0.0007275144457730906   # kg m^2: I1 + m2 l1^2 kept (their I1 = 0.03571133360368982)
trunk:
  length: 0.3
  mass: 0.7202027977998863   # kg: m2 r2 / 0.1
  com: 0.1                   # m
  inertia: 0.0024899517111126902  # kg m^2: I2 - gr Ir - (m2 r2) 0.1
ankle:
  stiffness: 0.0
  damping: 0.049378979942464735       # N m s/rad, b1
  coulomb: 0.05207119940261229        # N m, cf1 pi/2 (cf1 = 0.03314955511059797)
  coulomb_velocity: 0.015707963267948967
  armature: 0.002207478894700538      # kg m^2, (gr^2 + gr + 1) Ir (Ir = 5.1336718481407864e-05)
  torque_limit: 10.0
knee:
  stiffness: 0.0
  damping: 0.020040916031588852       # N m s/rad, b2
  coulomb: 0.055309899246217945       # N m, cf2 pi/2 (cf2 = 0.03521137546780113)
  coulomb_velocity: 0.015707963267948967
  armature: 0.00215614217621913       # kg m^2, (gr^2 + gr) Ir
  torque_limit: 10.0
