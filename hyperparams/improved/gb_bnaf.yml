# GB-BNAF presets of issue #17: the authors' entry (hyperparams/gb_bnaf.yml) with the options beyond the paper
# that the choices on seeds 0-4 kept. Problems without an entry here keep the authors' settings. Train with
#   python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/Pendulum-v0 --conf-file hyperparams/improved/gb_bnaf.yml
# Each choice, its rule, its seeds 0-4 and held-out numbers, and the --hyperparams that give it back from this file:
# docs/benchmark/IMPROVED.md, "The presets, one choice at a time".

# Pendulum, the eighth choice (benchmarks/results/improved/pendulum_round21.yml): the seventh preset with the model's
# selection (model_selection_every 10: every 10 steps the acting network plays a greedy episode of the problem's
# simulator and is deployed if its return is the best so far; training is the seventh's); seeds 0-4: IQM -0.1097 (the
# seventh's -0.1321), median TV 35.3 (2.97 x the optimal); held out (seeds 5-9): median -0.1248 (gap 0.093, target
# 0.10: met), IQM -0.1255, TV 2.24 x the optimal. Model-based. The seventh: this file with
# --hyperparams model_selection_every:0.
# Pendulum, the seventh choice (benchmarks/results/improved/pendulum_round19.yml): the sixth preset with two updates
# per environment step (gradient_steps 2); seeds 0-4: IQM -0.1321 (the sixth's -0.1390), median TV 29.4 (2.47 x the
# optimal); held out (seeds 5-9): median -0.1514 (gap 0.119, target 0.10; the sixth's -0.1375, gap 0.105), IQM
# -0.1502, TV 2.57 x the optimal. The sixth (pendulum_round16.yml; this file with --hyperparams gradient_steps:1
# model_selection_every:0):
# the best quiet episode's network deployed (keep_best_greedy with noise_greedy_every 5), the HJB residual at weight
# 0.3, the centre's smoothness at 1e-3 (it reaches V through create_graph), Tanh layers, and the centre penalty 1e-4
# from the run's middle (centre_penalty_start 0.5).
sb3_bnaf/Pendulum-v0:
  n_timesteps: 50000
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  batch_size: 128
  tau: 0.01
  gamma: 1.0
  learning_starts: 128
  train_freq: 1
  gradient_steps: 2
  noise_type: 'decaying-ornstein-uhlenbeck'
  noise_std: 0.3
  noise_decay_episodes: 1000
  policy_kwargs: "dict(net_arch=[256, 128], keep_best_greedy=True, create_graph=True, activation_fn=nn.Tanh)"
  noise_greedy_every: 5
  hjb_weight: 0.3
  centre_smoothness: !!float 1e-3
  centre_penalty: !!float 1e-4
  centre_penalty_start: 0.5
  model_selection_every: 10
