# PPO hyper-parameters, keyed by env id (rl-baselines3-zoo style). ``default`` applies to every
# id; an id's entry is merged over it. Keys other than policy / n_timesteps / n_envs / normalize
# go to the PPO constructor. ``lin_<x>`` for a learning rate is a linear schedule from x to 0.
default:
  policy: MlpPolicy
  n_timesteps: 1000000
  n_envs: 8
  normalize: true
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [256, 256], vf: [256, 256]}
    activation_fn: Tanh
    log_std_init: -0.5

SECR-Bend-v0: {}
CCECR-Bend-v0: {}
SECR-Contract-v0: {}
CCECR-Contract-v0: {}
# Grasp, from scratch (the full observation, no warm start): the wrap chosen in the first 2 s
# pays off in the hold phase 3-5 s later, hence the longer horizon (gamma 0.995, 1024-step
# rollouts). Plain Gaussian exploration with log_std -2 (action std 0.14 per step): on the
# two-pole servo a wrap survives per-step noise of that size, and the servo's 2 Hz low-pass
# turns it into smooth horn motion. Rewards stay unnormalised. Results: docs/grasp-physics.md.
SECR-Grasp-v0: &secr_grasp
  n_timesteps: 1000000
  n_envs: 1
  n_steps: 1024
  gamma: 0.995
  learning_rate: 3.0e-4
  normalize: {norm_obs: true, norm_reward: false}
  policy_kwargs:
    net_arch: {pi: [128, 128], vf: [128, 128]}
    activation_fn: Tanh
    log_std_init: -2.0
    ortho_init: false
# CCECR: the defaults. From scratch with the SECR's exploration and network (log_std -2,
# 128x128) but these defaults' gamma 0.99 and 512-step rollouts, PPO found no CCECR grasp in
# 200k steps (seed 0); the SECR's horizon is the next thing to try.
CCECR-Grasp-v0: &ccecr_grasp
  n_timesteps: 3000000
# The fast planar model: the same settings as the full model's ids.
SECRPlanar-Bend-v0: {}
CCECRPlanar-Bend-v0: {}
SECRPlanar-Grasp-v0: *secr_grasp
CCECRPlanar-Grasp-v0: *ccecr_grasp
