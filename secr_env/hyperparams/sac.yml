# SAC hyper-parameters for secr-env in rl-baselines3-zoo's format; see ppo.yml.
default: &default
  policy: MlpPolicy
  n_timesteps: 500000
  n_envs: 1
  normalize: false
  learning_rate: 3.0e-4
  buffer_size: 1000000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  monitor_kwargs: "dict(info_keywords=('is_success',))"
  policy_kwargs: "dict(net_arch=[256, 256])"

SECR-Bend-v0: *default
CCECR-Bend-v0: *default
SECR-Contract-v0: *default
CCECR-Contract-v0: *default
# Grasp: observations span N (contact force) to mm, so they are normalised (not the reward).
# On 2 CPU cores the default update (256x256 nets, batch 256, one update per step) runs at
# ~30 steps/s; 128x128 nets, batch 128 and an update every 2nd step run ~5x faster.
SECR-Grasp-v0: &secr_grasp
  <<: *default
  n_timesteps: 1000000
  buffer_size: 500000
  learning_starts: 10000
  batch_size: 128
  train_freq: 2
  gradient_steps: 1
  normalize: {norm_obs: true, norm_reward: false}
  policy_kwargs: "dict(net_arch=[128, 128])"
CCECR-Grasp-v0: &ccecr_grasp
  <<: *default
  n_timesteps: 1000000
# The fast planar model: the same settings as the full model's ids.
SECRPlanar-Bend-v0: *default
CCECRPlanar-Bend-v0: *default
SECRPlanar-Grasp-v0: *secr_grasp
CCECRPlanar-Grasp-v0: *ccecr_grasp
