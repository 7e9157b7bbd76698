# GB-BNAF presets of issue #17: the authors' entry (hyperparams/gb_bnaf.yml) with the options beyond the paper
# that the choice on seeds 0-4 kept (docs/benchmark/IMPROVED.md). Problems without an entry here keep the
# authors' settings. Train with
#   python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/Pendulum-v0 --conf-file hyperparams/improved/gb_bnaf.yml

# Pendulum: every 5th training episode without exploration noise, and the best network of those noise-free
# episodes deployed (keep_best_greedy=True). Chosen by the rule of benchmarks/results/improved/selection.yml,
# fixed before the runs (the IQM over seeds 0-4 above the authors' -0.642): seeds 0-4 (episode 1000) -0.228,
# -0.220, -0.220, -0.219, -0.253, IQM -0.223 (the authors' settings: -0.693, -0.652, -0.580, -1.951, -0.394).
# The target gap (0.10) is not reached (median -0.220, gap 0.19), and the deployed controls chatter (total
# variation 44-76, the optimal control's 11.9). Held out (seeds 5-9): -0.264, -0.194, -0.210, -0.225, -0.227,
# median -0.225 (gap 0.193).
# Second choice (benchmarks/results/improved/pendulum_control_cost.yml, its rule fixed before the runs): with it,
# the HJB residual of the problem's own f, g, q, r beside the Bellman loss at weight 0.1 (hjb_weight; it reads the
# model, as GB-BNAF's r and g already are). Seeds 0-4: -0.192, -0.207, -0.208, -0.254, -0.207, IQM -0.207 (the
# first choice's -0.223); the controls still chatter (TV 62-95). `--hyperparams hjb_weight:0.0` gives the first
# choice back. Held out (seeds 5-9): -0.228, -0.197, -0.229, -0.234, -0.203, median -0.228 (gap 0.196; the first
# choice -0.225 on the same seeds): it did not hold up.
# Third choice (benchmarks/results/improved/pendulum_interior.yml, its rule fixed before the runs): with it, the
# centre's step between consecutive states penalised at weight 1e-4 (centre_smoothness; GB-BNAF's centre
# 1/2 r^-1 g^T grad_x V reaches V's weights only with create_graph=True). Seeds 0-1: -0.173, -0.178 (the second
# choice -0.192, -0.207); weight 0.01 failed (-2.279), 1e-5 did not pass (-0.207, -0.198). Seeds 0-4: -0.173,
# -0.178, -0.185, -0.186, -0.258, IQM -0.183 (the second choice's -0.207), TV median 64.2. Held out
# (seeds 5-9): -0.161, -0.229, -0.208, -0.534, -0.400, median -0.2295 (gap 0.197; the second choice -0.228 on the
# same seeds), TV median 45.9 (3.85 x the optimal; the second choice 6.0 x): less saturated, not better on the
# return. `--hyperparams centre_smoothness:0.0 "policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True)"`
# gives the second back.
# Fourth choice (benchmarks/results/improved/pendulum_csm1e-3.yml; its screen rule, on the return, fixed before the
# runs, failed; its second rule, on the chattering target, was written after the screen and before seeds 2-4): the
# smoothness weight 1e-3 instead of 1e-4. Seeds 0-4: -0.2017, -0.1726, -0.1826, -0.1770, -1.2433 (TV 33.8, 30.0,
# 56.4, 49.9, 24.4), IQM -0.187 (the third choice's -0.183), median TV 33.8 (at most 35.8, 3 x the optimal 11.92;
# the third choice's 64.2). Held out (seeds 5-9): -0.2045, -0.1834, -0.1847, -0.2912, -0.1960, median -0.1960
# (gap 0.164; the third choice -0.2295 on the same seeds), TV median 45.4 (3.81 x the optimal: the chattering
# target not met). `--hyperparams centre_smoothness:0.0001` gives the third back.
# Fifth choice (benchmarks/results/improved/pendulum_activation.yml, its rule fixed before the runs): with it, Tanh
# layers instead of the paper's ReLU (activation_fn; a continuous grad_x V, so a centre 1/2 r^-1 g^T grad_x V without
# jumps between ReLU's linear regions). Seeds 0-1: -0.1528, -0.1043 (the fourth choice -0.2017, -0.1726); seeds 0-3
# -0.1528, -0.1043, -0.1597, -0.1656 (TV 48.9, 37.2, 33.4, 26.9) put its IQM over seeds 0-4 at -0.159 or above
# whatever seed 4 gives (the fourth choice's -0.187); seed 4 -0.1535, IQM over seeds 0-4 -0.1553, median TV 37.2.
# Held out (seeds 5-9): -0.1667, -0.1303, -0.1504, -0.1574, -0.1364, median -0.1504 (gap 0.118; the fourth choice
# -0.1960 on the same seeds, worse on every seed), TV median 44.0 (3.70 x the optimal: the chattering target not met).
# `--hyperparams "policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True,create_graph=True)"` gives the fourth
# back.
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
  policy_kwargs: "dict(net_arch=[256, 128], keep_best_greedy=True, create_graph=True, activation_fn=nn.Tanh)"
  noise_greedy_every: 5
  hjb_weight: 0.1
  centre_smoothness: !!float 1e-3
