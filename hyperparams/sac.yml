# SAC (Haarnoja et al. 2018), a peer of the BNAF family (issue #17): the DDPG baseline's budget,
# network, discount, learning rate, batch, tau and training frequency (hyperparams/ddpg.yml), and
# SAC's own exploration: a stochastic policy whose entropy coefficient is tuned automatically
# (ent_coef 'auto', SB3's target entropy -m). No action noise is added.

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
  ent_coef: 'auto'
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
  ent_coef: 'auto'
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
  ent_coef: 'auto'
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
  ent_coef: 'auto'
  policy_kwargs: "dict(net_arch=[256, 128])"
