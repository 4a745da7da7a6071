# The printed robot's stiffness law on the SECR, 20 held-out seeds per cell: the contact-closed
# wrap (ContactWrapPolicy) on the cylinder and the box at half, two thirds and all of their
# nominal size (docs/grasp-physics.md, "The printed robot's stiffness law").
study: grasp
grid:
  object: [cylinder, box]
  size_scale: [0.5, 0.667, 1.0]
fixed: {variant: secr, robot.stiffness_law: material}
seeds: [1000, 1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013, 1014, 1015, 1016, 1017, 1018, 1019]
