# BNAF settings found by Optuna through the Zoo integration. They are not the authors' settings:
# those are in hyperparams/bnaf.yml, and the paper benchmark uses them. Train with
#   python -m sb3_bnaf.train --algo bnaf --env sb3_bnaf/Pendulum-v0 --conf-file hyperparams/tuned/bnaf.yml
# The study (80 trials of the full 1000 episodes, TPE sampler, median pruner, 10 evaluations of one
# greedy episode each; two such workers at once, sampler seeds 0 and 1, then 2 and 3 after a pause):
#   python -m sb3_bnaf.train --algo bnaf --env sb3_bnaf/Pendulum-v0 -optimize --n-trials 100 --max-total-trials 80 \
#       -n 50000 --n-evaluations 10 --eval-episodes 1 --num-threads 1 --sampler tpe --pruner median --no-optim-plots \
#       --storage hyperparams/tuned/studies/bnaf_pendulum.log --study-name bnaf_pendulum --seed 0 -f logs/optuna \
#       --hyperparams torch_compile:True
# The entry below was written by
#   python benchmarks/tuned_file.py --storage hyperparams/tuned/studies/bnaf_pendulum.log \
#       --study-name bnaf_pendulum --algo bnaf --env sb3_bnaf/Pendulum-v0 --episodes 1000
# Checked at 1000 episodes on seeds 0-4 (docs/benchmark/TUNING.md §4E, benchmarks/results/tuning/bnaf_trial68.csv):
# final greedy returns -2.871, -1.015, -2.646, -1.818, -0.575 (median -1.818; medians of the last 10
# evaluations -3.550, -3.764, -2.816, -2.285, -0.909). The authors' settings gave a median of -3.252
# (last-10 -2.922). Better at the end on 4 of 5 seeds, about equal over the last 10 evaluations,
# and still 1.79 from J* = -0.0329: DDPG's median with the authors' settings is -0.183.
# sb3_bnaf/Pendulum-v0: trial 68 of the Optuna study 'bnaf_pendulum', value -0.361978 (the
# greedy return at the trial's end; 23 of 80 trials completed).
sb3_bnaf/Pendulum-v0:
  n_timesteps: 50000
  policy: MlpPolicy
  learning_rate: 0.0002046796167310798
  batch_size: 256
  tau: 0.013922696542371165
  gamma: 1.0
  learning_starts: 256
  train_freq: 1
  gradient_steps: 1
  noise_type: decaying-ornstein-uhlenbeck
  noise_std: 0.3209471129173292
  policy_kwargs: dict(net_arch=[64, 32, 16], squash='clip')
  noise_decay_fraction: 0.31208771245286043

