# The SECR's grasp against the material law's bridge taper (RobotParams.bridge_thickness_exponent:
# 0 one thickness, 1/3 the uniform law's stiffness, 1 scaled copies, the default), each nominal
# object, the contact-closed wrap with and without its push limit and re-pull; 5 seeds.
study: grasp
grid:
  robot.bridge_thickness_exponent: [0.0, 0.3333333333333333, 0.5, 0.6667, 0.8333, 1.0]
  object: [box, mouse, duster, cylinder]
  policy.push_limit_n: [null, 0.6]
  policy.repull: [0.0, 0.2]
fixed: {variant: secr, robot.stiffness_law: material}
seeds: 5
