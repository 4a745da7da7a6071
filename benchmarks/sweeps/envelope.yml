# Grasp envelope: held fraction against object size, SECR and CCECR, cylinder and box.
# Cylinder radius 5-100 mm (nominal 30 mm), box 0.2-2x its nominal 100 x 60 x 50 mm; the
# contact-closed wrap (ContactWrapPolicy, not tuned per size); 3 seeds (position noise).
study: grasp
grid:
  variant: [secr, ccecr]
  object: [cylinder, box]
  size_scale: [0.167, 0.25, 0.333, 0.5, 0.667, 1.0, 1.333, 1.667, 2.0, 2.5, 3.333]
seeds: 3
