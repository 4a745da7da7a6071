# The SECR's grasp envelope (as envelope.yml, uniform law) under the contact wrap with and
# without its push limit (ContactWrapPolicy push_limit_n: none or 0.6 N) and its re-pull after
# the release (repull: 0 or 0.2); 3 seeds.
study: grasp
grid:
  object: [cylinder, box]
  size_scale: [0.167, 0.25, 0.333, 0.5, 0.667, 1.0, 1.333, 1.667, 2.0, 2.5, 3.333]
  policy.push_limit_n: [null, 0.6]
  policy.repull: [0.0, 0.2]
fixed: {variant: secr}
seeds: 3
