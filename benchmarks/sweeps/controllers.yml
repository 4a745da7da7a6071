# The SECR's envelope under three controllers: the contact-closed wrap, the closed-loop grasp
# tuned per object at its nominal size, and the shipped PPO policy (trained at nominal sizes).
study: grasp
grid:
  controller: [contact_wrap, tuned, shipped]
  object: [cylinder, box]
  size_scale: [0.167, 0.25, 0.333, 0.5, 0.667, 1.0, 1.333, 1.667, 2.0, 2.5, 3.333]
fixed: {variant: secr}
seeds: 3
