# The SECR on the printed robot's stiffness law: does a squeeze once the wrap closes, or a
# tighter closing angle, hold the nominal objects? The contact-closed wrap, design seeds 200-203.
study: grasp
grid:
  object: [box, mouse, duster, cylinder]
  policy.squeeze: [0.0, 0.15, 0.3]
  policy.wrap_rad: [1.0, 1.5]
fixed: {variant: secr, robot.stiffness_law: material}
seeds: [200, 201, 202, 203]
