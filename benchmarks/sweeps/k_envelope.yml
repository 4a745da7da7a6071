# The envelope against k: cylinder radius 7.5-60 mm on the SECR preset with k from 0.80 to 1.00
# (disk count and base radius fixed), the contact-closed wrap, 2 seeds.
study: grasp
grid:
  robot.k: [0.80, 0.85, 0.87, 0.90, 0.95, 1.00]
  size_scale: [0.25, 0.5, 1.0, 1.5, 2.0]
fixed: {object: cylinder, variant: secr}
seeds: 2
