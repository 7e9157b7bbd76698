# TD3 (Fujimoto et al. 2018), a peer of the BNAF family (issue #17): the DDPG baseline's settings
# (hyperparams/ddpg.yml: the authors' budget, network, discount and decaying Ornstein-Uhlenbeck noise),
# with TD3's own twin critics, delayed actor updates and target-policy smoothing at SB3's defaults
# (policy_delay 2, target_policy_noise 0.2, target_noise_clip 0.5).

# Van der Pol: 110 steps per episode, n_timesteps = 1000 episodes.
sb3_bnaf/VanDerPol-v0:
  n_timesteps: 110000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  batch_size: 128
  tau: 0.01
  gamma: 1.0
  learning_starts: 128
  train_freq: 1
  gradient_steps: 1
  noise_type: 'decaying-ornstein-uhlenbeck'
  noise_std: 0.3
  noise_decay_episodes: 1000
  policy_kwargs: "dict(net_arch=[256, 128])"

# Pendulum: 50 steps per episode, n_timesteps = 1000 episodes.
sb3_bnaf/Pendulum-v0:
  n_timesteps: 50000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  batch_size: 128
  tau: 0.01
  gamma: 1.0
  learning_starts: 128
  train_freq: 1
  gradient_steps: 1
  noise_type: 'decaying-ornstein-uhlenbeck'
  noise_std: 0.3
  noise_decay_episodes: 1000
  policy_kwargs: "dict(net_arch=[256, 128])"

# Dubins car: 63 steps per episode, n_timesteps = 1000 episodes.
sb3_bnaf/DubinsCar-v0:
  n_timesteps: 63000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  batch_size: 128
  tau: 0.01
  gamma: 1.0
  learning_starts: 128
  train_freq: 1
  gradient_steps: 1
  noise_type: 'decaying-ornstein-uhlenbeck'
  noise_std: 0.3
  noise_decay_episodes: 1000
  policy_kwargs: "dict(net_arch=[256, 128])"

# Target problem: 100 steps per episode, n_timesteps = 1000 episodes.
sb3_bnaf/TargetProblem-v0:
  n_timesteps: 100000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  batch_size: 128
  tau: 0.01
  gamma: 1.0
  learning_starts: 128
  train_freq: 1
  gradient_steps: 1
  noise_type: 'decaying-ornstein-uhlenbeck'
  noise_std: 0.3
  noise_decay_episodes: 1000
  policy_kwargs: "dict(net_arch=[256, 128])"
