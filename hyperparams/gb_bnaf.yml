# GB-BNAF (section 5.3): mu~ = 1/2 r^-1 g^T grad_x V, one network V (only the sb3_bnaf/ problems).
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

# gymnasium's Pendulum-v1 (not the paper's; the settings of bnaf.yml's entry), which is control-affine:
# theta'' = 3 g / (2 l) sin(theta) + 3 / (m l^2) u = 15 sin(theta) + 3 u (g = 10, m = l = 1), stepped by
# semi-implicit Euler with dt = 0.05, u in [-2, 2]. The reward -(theta^2 + 0.1 theta'^2 + 0.001 u^2) per
# step is -(q + r u^2) dt with r = 0.001 / 0.05 = 0.02. The observation is (cos theta, sin theta, theta')
# without the time, and u moves only theta': g = (0, 0, 3) in observation coordinates. So P = r dt
# = 0.001 (RB-BNAF), and mu~ = 1/2 r^-1 g^T grad V = 75 dV/dtheta' (GB-BNAF).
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
  policy_kwargs: "dict(net_arch=[256, 128], control_cost=0.02, control_matrix=[[0.0], [0.0], [3.0]], dt_k=0.05, time_in_observation=False)"
