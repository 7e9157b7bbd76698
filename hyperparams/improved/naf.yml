# NAF presets of issue #17: the authors' entry (hyperparams/naf.yml) with the options beyond the paper
# that the choices on seeds 0-4 kept. Problems without an entry here keep the authors' settings. Train with
#   python -m sb3_bnaf.train --algo naf --env sb3_bnaf/DubinsCar-v0 --conf-file hyperparams/improved/naf.yml
# Each choice, its rule, its seeds 0-4 and held-out numbers, and the --hyperparams that give it back from this file:
# docs/benchmark/IMPROVED.md, "The presets, one choice at a time".

# Dubins car, the second choice (benchmarks/results/improved/selection.yml): the best quiet episode's network
# deployed (keep_best_greedy with noise_greedy_every 5). Held out (seeds 5-9): median -0.241 (gap 0.088, target
# 0.20).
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
  policy_kwargs: "dict(net_arch=[256, 128], keep_best_greedy=True)"
  noise_greedy_every: 5

# Target problem, the fourth choice (benchmarks/results/improved/target_round17.yml): the same selection, Bellman
# targets of one unplayed action per replayed state (model_actions: 1) and 5-step targets (n_steps: 5). Seeds 0-4:
# -0.0411, -0.0417, -0.2455, -0.2600, -0.0162 (IQM -0.1094, median -0.0417; the choice was decided before seeds 3-4
# ended). Held out (seeds 5-9): -2.0289, -0.2439, -0.0258, -0.4396, -0.2025, median -0.2439 (gap 0.242, target 0.50:
# met), IQM -0.295. The third choice (`--hyperparams n_steps:3`) had median -1.102 there, the first (`--hyperparams
# model_actions:0 n_steps:1`) -0.787.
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
  policy_kwargs: "dict(net_arch=[256, 128], keep_best_greedy=True)"
  noise_greedy_every: 5
  model_actions: 1
  n_steps: 5
