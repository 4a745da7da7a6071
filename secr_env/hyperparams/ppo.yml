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
# Grasp (trained with env kwargs {"observation": "object"}, see GraspEnv): the wrap chosen in
# the first 2 s pays off in the hold phase 3-5 s later, hence the longer horizon (gamma 0.995,
# 1024-step rollouts). These settings were chosen on the earlier ideal-servo physics, where
# per-step noise of std 0.03 lost every wrap; they are kept until PPO is re-tuned on the
# two-pole servo (docs/grasp-physics.md). Exploration is state-dependent (gSDE) with the noise
# matrix drawn once per rollout (sde_sample_freq -1): each episode explores a smooth perturbed
# profile. gSDE's action noise is exp(log_std) times the norm of the 128 latent features:
# log_std -2 gave std 0.58, which drops every grasp; -5 gives about 0.03. Rewards stay
# unnormalised so that a scripted warm start (--pretrain-scripted) can fit the value function
# to its returns; the small learning rate keeps the warm start.
SECR-Grasp-v0:
  n_timesteps: 2000000
  n_steps: 1024
  gamma: 0.995
  learning_rate: 1.0e-4
  use_sde: true
  sde_sample_freq: -1
  normalize: {norm_obs: true, norm_reward: false}
  policy_kwargs:
    net_arch: {pi: [128, 128], vf: [128, 128]}
    activation_fn: Tanh
    log_std_init: -5.0
    ortho_init: false
CCECR-Grasp-v0:
  n_timesteps: 3000000
