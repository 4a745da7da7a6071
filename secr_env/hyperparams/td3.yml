# TD3 hyper-parameters for secr-env in rl-baselines3-zoo's format; see ppo.yml.
# 'noise_type: normal' with 'noise_std' adds Gaussian action noise (as in the zoo).
default: &default
  policy: MlpPolicy
  n_timesteps: 500000
  n_envs: 1
  normalize: false
  learning_rate: 1.0e-3
  buffer_size: 1000000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1
  monitor_kwargs: "dict(info_keywords=('is_success',))"
  policy_kwargs: "dict(net_arch=[400, 300])"

SECR-Bend-v0: *default
CCECR-Bend-v0: *default
SECR-Contract-v0: *default
CCECR-Contract-v0: *default
SECR-Grasp-v0: &secr_grasp
  <<: *default
  n_timesteps: 1000000
CCECR-Grasp-v0: &ccecr_grasp
  <<: *default
  n_timesteps: 1000000
# The fast planar model: the same settings as the full model's ids.
SECRPlanar-Bend-v0: *default
CCECRPlanar-Bend-v0: *default
SECRPlanar-Grasp-v0: *secr_grasp
CCECRPlanar-Grasp-v0: *ccecr_grasp
