# The SECR's grasp envelope under the printed robot's stiffness law against the uniform law:
# cylinder radius 7.5-40 mm and box 0.25-1.33x its nominal 100 x 60 x 50 mm, at the objects'
# nominal poses; the contact-closed wrap (ContactWrapPolicy, which finds its own level); 3 seeds.
study: grasp
grid:
  robot.stiffness_law: [uniform, material]
  object: [cylinder, box]
  size_scale: [0.25, 0.333, 0.5, 0.667, 0.833, 1.0, 1.333]
fixed: {variant: secr}
seeds: 3
