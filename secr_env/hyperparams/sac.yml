# SAC hyper-parameters, keyed by env id (rl-baselines3-zoo style); see ppo.yml.
default:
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
  policy_kwargs:
    net_arch: [256, 256]

SECR-Bend-v0: {}
CCECR-Bend-v0: {}
SECR-Contract-v0: {}
CCECR-Contract-v0: {}
SECR-Grasp-v0:
  n_timesteps: 1000000
CCECR-Grasp-v0:
  n_timesteps: 1000000
