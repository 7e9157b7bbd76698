# BNAF presets of issue #17: the authors' entry (hyperparams/bnaf.yml) with the options beyond the paper
# that the choice on seeds 0-4 kept (docs/benchmark/IMPROVED.md). Problems without an entry here keep the
# authors' settings. Train with
#   python -m sb3_bnaf.train --algo bnaf --env sb3_bnaf/VanDerPol-v0 --conf-file hyperparams/improved/bnaf.yml
# The choice (rule in benchmarks/results/improved/seeds0-4.yml: the highest IQM of the final greedy return
# over seeds 0-4, if above the authors' settings'): docs/benchmark/screening/seeds0-4/SEEDS0-4.md.

# Van der Pol: the centre penalty 0.01. Seeds 0-4 (episode 1000): -0.148, -0.185, -0.137, -0.160, -0.148,
# IQM -0.152 (the authors' settings: -0.283, -0.110, -0.152, -0.122, -0.395, IQM -0.186).
# It did not hold up on the held-out seeds 5-9 (docs/benchmark/improved/HELDOUT.md): -0.630, -0.096, -0.117,
# -0.357, -7.884 (median -0.357), where the authors' settings gave -0.078, -0.119, -0.110, -0.456, -0.304
# (median -0.119). Replaced by the second choice (benchmarks/results/improved/selection.yml, its rule fixed
# before the runs): every 5th training episode without noise, played by a frozen copy of the acting network,
# and the best such copy deployed (keep_best_greedy=True), without the centre penalty. Seeds 0-4: -0.140, -0.083,
# -0.087, -0.118, -0.094, IQM -0.100 (against the centre penalty's -0.152 and the authors' -0.186).
# Third choice (benchmarks/results/improved/smoothness.yml, its rule fixed before the runs): with it, the
# penalty 0.01 on the centre's step between consecutive states (centre_smoothness, against the chattering).
# Seeds 0-4: -0.072, -0.137, -0.067, -0.065, -0.158, IQM -0.092; the greedy control's TV median 1.35 (before
# 2.15; the optimal control's 0.513).
# Fourth choice (benchmarks/results/improved/vdp_model_actions.yml, its rule fixed before the runs): with it,
# Bellman targets of one unplayed action per replayed state, drawn from U and stepped by the problem's model
# (model_actions: 1; model-based: it reads f, g, q, r, sigma and the integrator, more than RB/GB-BNAF do).
# Seeds 0-4: -0.042, -0.047, -0.057, -0.793 (stuck on a constant control), -0.163, IQM -0.089 (the third
# choice's -0.092), median TV 1.21. `--hyperparams model_actions:0` gives the third choice back. Held out (seeds
# 5-9): -2.401, -0.083, -0.049, -0.837, -0.062, median -0.0830 (gap 0.0495, the target 0.05), IQM -0.327: two of
# the five seeds stuck (docs/benchmark/IMPROVED.md).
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
  policy_kwargs: "dict(net_arch=[256, 128], keep_best_greedy=True)"
  noise_greedy_every: 5
  centre_smoothness: 0.01
  model_actions: 1
