# Payload: the heaviest object each robot holds, per object (nominal size), as the object's
# mass grows from 1x to 512x nominal; the contact-closed wrap; 2 seeds.
study: grasp
grid:
  variant: [secr, ccecr]
  object: [box, cylinder, duster, mouse]
  mass_scale: [1, 2, 4, 8, 16, 32, 64, 128, 256, 512]
seeds: 2
