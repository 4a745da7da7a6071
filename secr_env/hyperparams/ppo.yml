# PPO hyper-parameters for secr-env, in rl-baselines3-zoo's format: keyed by env id, each entry
# complete (the anchors and '<<' merge keys below share the common settings), 'default' for an
# id without an entry. The same file drives `secr-env train` and `python -m rl_zoo3.train
# --conf-file secr_env.hyperparams.ppo` (docs/ecosystem.md). 'lin_<x>' is a linear schedule
# from x to 0; policy_kwargs is a Python literal (the zoo evaluates it, secr-env parses it).
default: &default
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
  monitor_kwargs: "dict(info_keywords=('is_success',))"
  policy_kwargs: "dict(net_arch=dict(pi=[256, 256], vf=[256, 256]), activation_fn=nn.Tanh,
    log_std_init=-0.5)"

SECR-Bend-v0: *default
CCECR-Bend-v0: *default
SECR-Contract-v0: *default
CCECR-Contract-v0: *default
# Grasp, from scratch (the full observation, no warm start): the wrap chosen in the first 2 s
# pays off in the hold phase 3-5 s later, hence the longer horizon (gamma 0.995, 1024-step
# rollouts). Plain Gaussian exploration with log_std -2 (action std 0.14 per step): on the
# two-pole servo a wrap survives per-step noise of that size, and the servo's 2 Hz low-pass
# turns it into smooth horn motion. Rewards stay unnormalised. Results: docs/grasp-physics.md.
SECR-Grasp-v0: &secr_grasp
  <<: *default
  n_timesteps: 1000000
  n_envs: 1
  n_steps: 1024
  gamma: 0.995
  learning_rate: 3.0e-4
  normalize: {norm_obs: true, norm_reward: false}
  policy_kwargs: "dict(net_arch=dict(pi=[128, 128], vf=[128, 128]), activation_fn=nn.Tanh,
    log_std_init=-2.0, ortho_init=False)"
# CCECR: the SECR's grasp settings with wider exploration (log_std -1, action std 0.37): the
# CCECR's grasps command 60-100 % of the bending travel (the SECR's 20-30 %), and with log_std
# -2 PPO found no CCECR grasp in 100-200k steps; with -1 it learns the fast model in 25-75k
# steps, and the full model's seed 1 holds every object (0.94-1.00 on validation seeds) at
# 350k; the shipped CCECR policy continued it at learning rate 3e-5 (docs/training.md).
CCECR-Grasp-v0: &ccecr_grasp
  <<: *secr_grasp
  policy_kwargs: "dict(net_arch=dict(pi=[128, 128], vf=[128, 128]), activation_fn=nn.Tanh,
    log_std_init=-1.0, ortho_init=False)"
# The fast planar model: the same settings as the full model's ids.
SECRPlanar-Bend-v0: *default
CCECRPlanar-Bend-v0: *default
SECRPlanar-Grasp-v0: *secr_grasp
CCECRPlanar-Grasp-v0: *ccecr_grasp
