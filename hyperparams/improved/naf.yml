# NAF presets of issue #17: the authors' entry (hyperparams/naf.yml) with the options beyond the paper that
# the choice on seeds 0-4 kept (docs/benchmark/IMPROVED.md). Problems without an entry here keep the
# authors' settings. Train with
#   python -m sb3_bnaf.train --algo naf --env sb3_bnaf/DubinsCar-v0 --conf-file hyperparams/improved/naf.yml
# The choice (rule in benchmarks/results/improved/seeds0-4.yml: the highest IQM of the final greedy return
# over seeds 0-4, if above the authors' settings'): docs/benchmark/screening/seeds0-4/SEEDS0-4_DUBINS.md.

# Dubins car: every 5th training episode without exploration noise (chosen first: seeds 0-4 (episode 1000)
# -0.398, -0.264, -0.279, -0.695, -0.383, IQM -0.353; learning_rate lin_1e-3: IQM -0.355; the authors' settings:
# -0.351, -0.483, -0.300, -0.588, -0.370, IQM -0.401; held out, seeds 5-9, it did not hold up: median -0.519,
# one seed stuck at -13.576), and since the second choice (benchmarks/results/improved/selection.yml, its rule
# fixed before the runs) the best network of those noise-free episodes deployed (keep_best_greedy=True):
# seeds 0-4 -0.243, -0.204, -0.201, -0.285, -0.285, IQM -0.244.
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

# Target problem: the same two options (benchmarks/results/improved/selection.yml, its rule fixed before the
# runs: the IQM over seeds 0-4 above the authors' -4.050). Seeds 0-4 (episode 1000): -1.119, -1.883, -3.088,
# -1.591, -0.339, IQM -1.531 (the authors' settings: -5.796, -3.274, -4.201, -1.382, -4.674). The target gap
# (0.5) is still far: median -1.591, gap 1.59.
# Since the second choice on this problem (benchmarks/results/improved/target_model_actions.yml, its rule fixed
# before the runs: the IQM over seeds 0-4 above -1.531), with it Bellman targets of one unplayed action per
# replayed state, stepped by the problem's model (model_actions: 1; model-based). Seeds 0-4: -0.251, -1.024,
# -2.669, -2.035, -0.440, IQM -1.166, median -1.024. Held out (seeds 5-9): -3.393, -1.567, -0.500, -3.071, -0.909,
# median -1.567 (gap 1.565), where the first choice had -0.787 on the same seeds: it did not hold up.
# `--hyperparams model_actions:0` gives the first choice back.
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
