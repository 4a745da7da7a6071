# Sensitivity: the contact-closed wrap of every object at nominal size under domain
# randomisation of the robot (modulus, damping, friction, servo lags, tendon stiffness and
# damping) and the object mass, 10 seeds per robot and object.
study: grasp
grid:
  variant: [secr, ccecr]
  object: [box, mouse, duster, cylinder]
fixed:
  domain_randomization: {stiffness: [0.8, 1.2], damping: [0.5, 2.0], friction: [0.7, 1.0], servo_time_constant: [0.8, 1.25], tendon_stiffness: [0.5, 1.5], tendon_damping: [0.5, 1.5], object_mass: [0.8, 1.2]}
seeds: 10
