# BNAF presets of issue #17: the authors' entry (hyperparams/bnaf.yml) with the options beyond the paper
# that the choices on seeds 0-4 kept. Problems without an entry here keep the authors' settings. Train with
#   python -m sb3_bnaf.train --algo bnaf --env sb3_bnaf/VanDerPol-v0 --conf-file hyperparams/improved/bnaf.yml
# Each choice, its rule, its seeds 0-4 and held-out numbers, and the --hyperparams that give it back from this file:
# docs/benchmark/IMPROVED.md, "The presets, one choice at a time".

# Van der Pol, the fourth choice (benchmarks/results/improved/vdp_model_actions.yml): the best quiet episode's
# network deployed (keep_best_greedy with noise_greedy_every 5), the centre's smoothness at 0.01, Bellman targets of
# one unplayed action per replayed state stepped by the problem's model (model_actions: 1; model-based). Held out
# (seeds 5-9): median -0.0830 (gap 0.0495, target 0.05), IQM -0.327 (two of five seeds stuck), TV 2.00 x the
# optimal.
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
