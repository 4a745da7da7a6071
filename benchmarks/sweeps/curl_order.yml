# Curl order against k: which joint closes first as the bending servo pulls (SECR preset with
# k swept; both stiffness laws).
study: curl
grid:
  robot.stiffness_law: [uniform, material]
  robot.k: [0.80, 0.85, 0.87, 0.90, 0.95, 1.00]
seeds: 1
