# DDPG baseline of the authors' runs: actor (tanh output) and critic on (s, u), each 256-128.
# The authors' public settings (see docs/ZOO.md): 1000 episodes, Adam lr 1e-3, batch 128,
# tau 0.01, gamma 1 (finite horizon: the last step terminates), one gradient step per env step
# from the moment the buffer holds one batch, 256-128 ReLU networks, and Ornstein-Uhlenbeck noise
# (sigma 0.3, theta 0.15) whose factor falls linearly from 1 to 0.01 over the 1000 episodes.
# noise_type 'decaying-ornstein-uhlenbeck' is added by sb3_bnaf.zoo (keys: noise_std,
# noise_decay_episodes or noise_decay_fraction, optionally noise_theta and noise_final_factor).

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

# gymnasium's classic tasks (not the paper's; after the Zoo's td3/ddpg settings for them).
# Pendulum-v1: 200 steps per episode (truncated, so gamma < 1), solved at about -150 to -200.
Pendulum-v1:
  n_timesteps: 20000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  buffer_size: 200000
  batch_size: 128
  tau: 0.01
  gamma: 0.98
  learning_starts: 1000
  train_freq: 1
  gradient_steps: 1
  noise_type: 'normal'
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[400, 300])"

# MountainCarContinuous-v0: sparse reward (+100 at the flag), needs strong temporally correlated
# exploration to find the flag at all: Ornstein-Uhlenbeck with sigma 0.5, as for the Zoo's DDPG.
MountainCarContinuous-v0:
  n_timesteps: 300000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  batch_size: 256
  tau: 0.01
  gamma: 0.99
  learning_starts: 1000
  train_freq: 1
  gradient_steps: 1
  noise_type: 'ornstein-uhlenbeck'
  noise_std: 0.5
  policy_kwargs: "dict(net_arch=[400, 300])"
